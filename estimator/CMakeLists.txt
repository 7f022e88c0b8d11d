# The MVRP method (paper section 4): imaging model, matching, gross errors, LM pose.
file(GLOB MVRP_ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(mvrp_estimator ${MVRP_ESTIMATOR_SOURCES})
target_include_directories(mvrp_estimator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mvrp_estimator PUBLIC Eigen3::Eigen PRIVATE mvrp_util Ceres::ceres ${OpenCV_LIBS} mvrp_warnings)
target_include_directories(mvrp_estimator PRIVATE ${OpenCV_INCLUDE_DIRS})
