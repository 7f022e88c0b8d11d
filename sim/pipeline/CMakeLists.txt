# The pipeline: frame sources (rendered, recorded, given points), the detector chains, scoring
# against the truth, and the sweep loop that drives them.
find_package(OpenCV REQUIRED COMPONENTS videoio)
file(GLOB MVRP_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(mvrp_pipeline ${MVRP_PIPELINE_SOURCES})
target_link_libraries(mvrp_pipeline PUBLIC mvrp_scene PRIVATE yaml-cpp opencv_videoio mvrp_warnings)
