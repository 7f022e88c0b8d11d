# One gtest executable per module folder (tests mirror sources); *_gl_test.cc need a GL context
# (OSMesa, llvmpipe) and run in CI like the others.
find_package(GTest REQUIRED)
include(GoogleTest)

function(mvrp_test_suite module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(mvrp_${module}_tests ${sources})
  target_link_libraries(mvrp_${module}_tests PRIVATE ${ARGN} GTest::gtest_main GTest::gmock mvrp_warnings)
  target_compile_definitions(mvrp_${module}_tests PRIVATE MVRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             MVRP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(mvrp_${module}_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "MVRP_EXE=$<TARGET_FILE:mvrp>")
endfunction()

mvrp_test_suite(estimator mvrp_estimator Ceres::ceres ${OpenCV_LIBS})
mvrp_test_suite(vision mvrp_vision)
mvrp_test_suite(render mvrp_render mvrp_sim)
mvrp_test_suite(sim mvrp_sim)
mvrp_test_suite(regression mvrp_sim)

if(MVRP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  if(NOT bench_sources)
    return()
  endif()
  add_executable(mvrp_bench ${bench_sources})
  target_link_libraries(mvrp_bench PRIVATE mvrp_sim Ceres::ceres benchmark::benchmark mvrp_warnings)
  target_compile_definitions(mvrp_bench PRIVATE MVRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The Python tools (Monte Carlo driver, plots), with Debian's python3 that has matplotlib.
add_test(NAME PythonTools COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/scripts_test.py
                                  $<TARGET_FILE:mvrp>)

# Campaigns through GNU parallel and a real single-node SLURM cluster the test starts (as root).
add_test(NAME Campaign COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/campaign_test.py
                               $<TARGET_FILE:mvrp>)

# Issue 10's promises through the real command line (signals, --force, disk full, drivers).
add_test(NAME CliRobustness COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sim/cli_robustness_test.py
                                   $<TARGET_FILE:mvrp>)
set_tests_properties(CliRobustness PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Issue 14: labels, external points, compare, recorded frames, each against the sweep.
add_test(NAME BringYourOwn COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sim/byo_test.py
                                  $<TARGET_FILE:mvrp>)
set_tests_properties(BringYourOwn PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Issue 15: assets/make_tanker.py is deterministic, the committed assets are its output, the
# detailed one is a valid glb under 4 MB with decodable textures and the plain one's hull.
add_test(NAME TankerAsset COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/assets/make_tanker_test.py)
set_tests_properties(TankerAsset PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# `import mvrp` (sim/python), with pytest, when pybind11 was found.
if(TARGET mvrp_python)
  add_test(NAME PythonBindings COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                                       ${CMAKE_CURRENT_SOURCE_DIR}/sim/python)
  set_tests_properties(PythonBindings PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:mvrp_python>;MVRP_EXE=$<TARGET_FILE:mvrp>;MPLBACKEND=Agg")
endif()

# The code follows .clang-format (the Debian clang-format that install-deps.sh installs).
find_program(MVRP_CLANG_FORMAT NAMES clang-format)
if(MVRP_CLANG_FORMAT)
  file(GLOB_RECURSE MVRP_FORMATTED CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/estimator/*.h ${PROJECT_SOURCE_DIR}/estimator/*.cc
       ${PROJECT_SOURCE_DIR}/vision/*.h ${PROJECT_SOURCE_DIR}/vision/*.cc
       ${PROJECT_SOURCE_DIR}/render/*.h ${PROJECT_SOURCE_DIR}/render/*.cc
       ${PROJECT_SOURCE_DIR}/sim/*.h ${PROJECT_SOURCE_DIR}/sim/*.cc
       ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/tests/*.cc)
  add_test(NAME ClangFormat COMMAND ${MVRP_CLANG_FORMAT} --dry-run --Werror ${MVRP_FORMATTED})
endif()
