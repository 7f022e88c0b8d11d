# The harness, as three libraries with one job each (docs/architecture.md):
#   scene/    mvrp_scene     scene files, trajectory, boom, truth, calibration, the scene renderer
#   pipeline/ mvrp_pipeline  the frame sources, the detector chains, scoring, the sweep loop
#   report/   mvrp_report    frames.csv, summaries, sweep directories, labels, overlays, compare
# Dependencies point one way: report -> pipeline -> scene -> {estimator, vision, render} -> util.
add_subdirectory(scene)
add_subdirectory(pipeline)
add_subdirectory(report)
