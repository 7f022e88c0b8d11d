# The reports: frames.csv and the summaries, sweep directories, labels, overlays, compare.
file(GLOB MVRP_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(mvrp_report ${MVRP_REPORT_SOURCES})
target_compile_definitions(mvrp_report PRIVATE MVRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MVRP_VERSION="${PROJECT_VERSION}")
# The git commit, refreshed at every build (not only at configure time) for scene.json.
set(MVRP_GENERATED ${PROJECT_BINARY_DIR}/generated)
add_custom_target(mvrp_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
                          -DOUT=${MVRP_GENERATED}/mvrp_git_commit.h
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
                  BYPRODUCTS ${MVRP_GENERATED}/mvrp_git_commit.h VERBATIM)
add_dependencies(mvrp_report mvrp_git_commit)
target_include_directories(mvrp_report PRIVATE ${MVRP_GENERATED})
target_link_libraries(mvrp_report PUBLIC mvrp_pipeline PRIVATE mvrp_warnings)
