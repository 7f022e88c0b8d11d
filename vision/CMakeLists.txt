# Feature point extraction (paper section 3): V channel, Harris, SUSAN, FAST, baselines.
file(GLOB MVRP_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(mvrp_vision ${MVRP_VISION_SOURCES})
target_include_directories(mvrp_vision PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(mvrp_vision PUBLIC ${OpenCV_LIBS} mvrp_util PRIVATE Eigen3::Eigen mvrp_warnings)
