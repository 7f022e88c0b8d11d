# libFuzzer targets for the parsers of user files (MVRP_FUZZ=ON, Clang; run by scripts/fuzz.sh).
# Seed corpora: corpus/<target>/; dictionaries: <target>.dict.
foreach(target fuzz_scene fuzz_trajectory_csv fuzz_gltf fuzz_calibration fuzz_points_csv)
  add_executable(${target} ${target}.cc)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE mvrp_warnings)
endforeach()
target_link_libraries(fuzz_scene PRIVATE mvrp_scene)
target_link_libraries(fuzz_trajectory_csv PRIVATE mvrp_scene)
target_link_libraries(fuzz_gltf PRIVATE mvrp_render)
target_link_libraries(fuzz_calibration PRIVATE mvrp_scene)
target_link_libraries(fuzz_points_csv PRIVATE mvrp_pipeline)
