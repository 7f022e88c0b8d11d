# The programs: `mvrp` (app/main.cc holds the command table and is the only file that includes
# CLI11, ~10 s per translation unit; one file per command beside it) and the live viewer.
file(GLOB MVRP_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_library(mvrp_commands STATIC ${MVRP_COMMAND_SOURCES} commands.cc)
target_link_libraries(mvrp_commands PUBLIC mvrp_report PRIVATE mvrp_warnings)
add_executable(mvrp main.cc)
target_link_libraries(mvrp PRIVATE mvrp_commands CLI11::CLI11 mvrp_warnings)

add_subdirectory(viewer)
add_dependencies(mvrp mvrp-view)
