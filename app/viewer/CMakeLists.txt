# The live viewer (`mvrp view` execs it): the only target that links GLFW, which opens libGL at
# run time; the windowed GL context (glfw_context.cc) lives here, so the headless binaries never
# link GLFW.
find_package(glfw3 REQUIRED)
add_executable(mvrp-view view_main.cc viewer.cc glfw_context.cc)
target_link_libraries(mvrp-view PRIVATE mvrp_report glfw CLI11::CLI11 mvrp_warnings)
# Beside mvrp, where `mvrp view` looks for it.
set_target_properties(mvrp-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
