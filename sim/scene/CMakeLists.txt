# The scene model: scene files (YAML) and their JSON, trajectory, boom, truth, calibration files,
# and the scene renderer (a scene's frames through render/).
add_library(mvrp_scene scene.cc boom.cc truth.cc calibration.cc scene_renderer.cc frame_cost.cc)
target_include_directories(mvrp_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mvrp_scene PRIVATE MVRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mvrp_scene PUBLIC mvrp_estimator mvrp_vision mvrp_render mvrp_util
                      PRIVATE yaml-cpp mvrp_warnings)
