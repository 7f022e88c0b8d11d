# The harness: scene files, trajectory, truth, the sweep loop, outputs, the CLI.
file(GLOB MVRP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM MVRP_SIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/view_main.cc ${CMAKE_CURRENT_SOURCE_DIR}/viewer.cc)
add_library(mvrp_sim ${MVRP_SIM_SOURCES})
target_include_directories(mvrp_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mvrp_sim PRIVATE MVRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MVRP_VERSION="${PROJECT_VERSION}")

# The git commit, refreshed at every build (not only at configure time) for scene.json.
set(MVRP_GENERATED ${PROJECT_BINARY_DIR}/generated)
add_custom_target(mvrp_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
                          -DOUT=${MVRP_GENERATED}/mvrp_git_commit.h
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
                  BYPRODUCTS ${MVRP_GENERATED}/mvrp_git_commit.h VERBATIM)
add_dependencies(mvrp_sim mvrp_git_commit)
target_include_directories(mvrp_sim PRIVATE ${MVRP_GENERATED})
# videoio: `mvrp run --video` (sim/recorded.cc).
find_package(OpenCV REQUIRED COMPONENTS videoio)
target_link_libraries(mvrp_sim PUBLIC mvrp_estimator mvrp_vision mvrp_render
                      PRIVATE yaml-cpp opencv_videoio mvrp_warnings)

# CLI11 is included by main.cc and view_main.cc alone (it costs ~10 s per translation unit).
add_executable(mvrp main.cc)
target_link_libraries(mvrp PRIVATE mvrp_sim CLI11::CLI11 mvrp_warnings)

# The live viewer (`mvrp view` execs it): the only target that links GLFW, which opens libGL at
# run time; the windowed GL context (render/glfw_context.cc) is compiled in here alone.
find_package(glfw3 REQUIRED)
add_executable(mvrp-view view_main.cc viewer.cc ${PROJECT_SOURCE_DIR}/render/glfw_context.cc)
target_link_libraries(mvrp-view PRIVATE mvrp_sim glfw CLI11::CLI11 mvrp_warnings)
add_dependencies(mvrp mvrp-view)

# `import mvrp` (pybind11), when pybind11 is installed.
add_subdirectory(python)
