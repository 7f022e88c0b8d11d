# Tests mirror the libraries: one gtest executable per library folder, named mvrp_<module>_tests,
# its tests prefixed "<module>." (estimator.MvrpEstimator.Foo, scene.SceneFiles.Bar). Files named
# *_gl_test.cc need a GL context (OSMesa, llvmpipe) and go into a second executable,
# mvrp_<module>_gl_tests. Every test carries ctest labels (docs/testing.md):
#   unit    in-process tests of one library, no GL
#   gl      in-process tests that draw with OSMesa/llvmpipe
#   cli     the mvrp executable through its command line (scripts/tests in Python)
#   python  the Python tools, the bindings, the asset generator
#   slow    whole sweeps, campaigns, signals: minutes, not seconds
# The quick tier (`scripts/test.sh --quick`, the inner loop) is every test not labelled slow:
# `ctest -LE slow`.
find_package(GTest REQUIRED)
include(GoogleTest)

# mvrp_test_suite(MODULE DIR [SLOW] LIBS ...): DIR's *_test.cc (label unit, or slow) and its
# *_gl_test.cc (label gl, or slow). (gtest_discover_tests passes one label per test: a list
# would not survive into the generated set_tests_properties.)
function(mvrp_test_suite module dir)
  cmake_parse_arguments(T "SLOW" "" "LIBS" ${ARGN})
  file(GLOB all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  file(GLOB gl CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_gl_test.cc)
  set(plain ${all})
  if(gl)
    list(REMOVE_ITEM plain ${gl})
  endif()
  foreach(kind plain gl)
    if(NOT ${kind})
      continue()
    endif()
    set(target mvrp_${module}_tests)
    set(label unit)
    if(kind STREQUAL "gl")
      set(target mvrp_${module}_gl_tests)
      set(label gl)
    endif()
    if(T_SLOW)
      set(label slow)
    endif()
    add_executable(${target} ${${kind}})
    target_link_libraries(${target} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock mvrp_warnings)
    target_compile_definitions(${target} PRIVATE MVRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               MVRP_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${target} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TEST_PREFIX "${module}."
                         DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${label} ENVIRONMENT "MVRP_EXE=$<TARGET_FILE:mvrp>")
  endforeach()
endfunction()

mvrp_test_suite(util util LIBS mvrp_util)
mvrp_test_suite(estimator estimator LIBS mvrp_estimator Ceres::ceres ${OpenCV_LIBS})
mvrp_test_suite(vision vision LIBS mvrp_vision)
mvrp_test_suite(render render LIBS mvrp_render mvrp_scene glm::glm)
mvrp_test_suite(scene sim/scene LIBS mvrp_scene mvrp_report)
mvrp_test_suite(pipeline sim/pipeline LIBS mvrp_pipeline mvrp_report)
mvrp_test_suite(report sim/report LIBS mvrp_report)
mvrp_test_suite(app app LIBS mvrp_report)
mvrp_test_suite(regression regression SLOW LIBS mvrp_report)

if(MVRP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  if(NOT bench_sources)
    return()
  endif()
  add_executable(mvrp_bench ${bench_sources})
  target_link_libraries(mvrp_bench PRIVATE mvrp_report Ceres::ceres benchmark::benchmark mvrp_warnings)
  target_compile_definitions(mvrp_bench PRIVATE MVRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# mvrp_script_test(NAME LABELS SCRIPT [ARGS...]): a Python test driving the built tools.
function(mvrp_script_test name labels script)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} LABELS "${labels}")
endfunction()

# The Python tools (Monte Carlo driver, plots), with Debian's python3 that has matplotlib.
mvrp_script_test(scripts.PythonTools "python;slow" scripts/scripts_test.py $<TARGET_FILE:mvrp>)
# Campaigns through GNU parallel and a real single-node SLURM cluster the test starts (as root).
mvrp_script_test(scripts.Campaign "python;slow" scripts/campaign_test.py $<TARGET_FILE:mvrp>)
mvrp_script_test(scripts.PsfFrames "python;slow" scripts/psf_frames_test.py $<TARGET_FILE:mvrp>)
# Issue 23: campaign statistics that count what they measured (identical sweeps, n_eff, budget).
mvrp_script_test(scripts.CampaignStats "python;slow" scripts/campaign_stats_test.py $<TARGET_FILE:mvrp>)
# Issue 21: campaign files through the seeded mutation fuzzer (tests/fuzz/fuzz_campaign.py, which
# scripts/fuzz.sh runs for longer): 2000 inputs, no binary needed.
mvrp_script_test(scripts.FuzzCampaign python fuzz/fuzz_campaign.py --runs 2000)
# Issue 20: scripts/calibrate.py recovers known error models and writes a file scenes take.
mvrp_script_test(scripts.Calibrate python scripts/calibrate_test.py $<TARGET_FILE:mvrp>)
# Issue 10's promises through the real command line (signals, --force, disk full, drivers).
mvrp_script_test(app.CliRobustness "cli;slow" app/cli_robustness_test.py $<TARGET_FILE:mvrp>)
# Issue 21: run, estimate, compare, truth, scene and the labels refuse bad input in one line and
# bounded memory (the campaign items in scripts.Campaign, the fork in python.Bindings).
mvrp_script_test(app.NewSurfaces "cli;slow" app/new_surfaces_test.py $<TARGET_FILE:mvrp>)
# Issue 14: labels, external points, compare, recorded frames, each against the sweep.
mvrp_script_test(app.BringYourOwn "cli;slow" app/byo_test.py $<TARGET_FILE:mvrp>)
# Issue 15: assets/make_tanker.py is deterministic, the committed assets are its output, the
# detailed one is a valid glb under 4 MB with decodable textures and the plain one's hull.
mvrp_script_test(assets.TankerAsset "python;slow" assets/make_tanker_test.py)

# `import mvrp` (python/), with pytest, when pybind11 was found.
if(TARGET mvrp_python)
  add_test(NAME python.Bindings COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                                        ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.Bindings PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       LABELS python
                       ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:mvrp_python>;MVRP_EXE=$<TARGET_FILE:mvrp>;MPLBACKEND=Agg")
endif()

# The code follows .clang-format (the Debian clang-format that install-deps.sh installs).
find_program(MVRP_CLANG_FORMAT NAMES clang-format)
if(MVRP_CLANG_FORMAT)
  file(GLOB_RECURSE MVRP_FORMATTED CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/util/*.h ${PROJECT_SOURCE_DIR}/util/*.cc
       ${PROJECT_SOURCE_DIR}/estimator/*.h ${PROJECT_SOURCE_DIR}/estimator/*.cc
       ${PROJECT_SOURCE_DIR}/vision/*.h ${PROJECT_SOURCE_DIR}/vision/*.cc
       ${PROJECT_SOURCE_DIR}/render/*.h ${PROJECT_SOURCE_DIR}/render/*.cc
       ${PROJECT_SOURCE_DIR}/sim/*.h ${PROJECT_SOURCE_DIR}/sim/*.cc
       ${PROJECT_SOURCE_DIR}/app/*.h ${PROJECT_SOURCE_DIR}/app/*.cc
       ${PROJECT_SOURCE_DIR}/python/*.cc
       ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/tests/*.cc)
  add_test(NAME lint.ClangFormat COMMAND ${MVRP_CLANG_FORMAT} --dry-run --Werror ${MVRP_FORMATTED})
  set_tests_properties(lint.ClangFormat PROPERTIES LABELS unit)
endif()

# The option tables in docs/scenes.md are what `mvrp options` prints (scripts/gen_option_docs.py).
mvrp_script_test(app.OptionsDoc cli app/options_doc_test.py $<TARGET_FILE:mvrp>)
