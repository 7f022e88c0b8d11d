// mvrp: the command-line front end. Parses arguments (CLI11, included here alone) and calls the
// sub-command functions of sim/commands.h.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <iterator>

#include "sim/commands.h"
#include "sim/output.h"
#include "sim/scene.h"

namespace {

// Validator for whole non-negative numbers, with a one-line message in the project's format.
CLI::Validator WholeNumber(size_t max_digits) {
  return CLI::Validator(
      [max_digits](std::string& s) {
        if (s.empty() || s.size() > max_digits ||
            s.find_first_not_of("0123456789") != std::string::npos)
          return "expected a non-negative whole number of at most " + std::to_string(max_digits) +
                 " digits, got '" + s + "'";
        return std::string();
      },
      "N");
}

int Run(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
  mvrp::InstallInterruptHandlers();  // an interrupted run removes its staging directory
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {  // library code returns errors; this is the last resort
    std::cerr << "mvrp: " << mvrp::OneLine(e.what()) << "\n";
    return mvrp::kExitFailure;
  }
}

namespace {

int Run(int argc, char** argv) {
  // Page faults are expensive on our machines: keep large per-frame buffers on the heap.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);

  // `mvrp view ...` runs the viewer executable (GLFW) with the rest of the arguments.
  if (argc >= 2 && std::string(argv[1]) == "view") return mvrp::RunViewCommand(argc - 2, argv + 2);
  // A first word that is no option and no command (CLI11 would say "A subcommand is required").
  if (argc >= 2 && argv[1][0] != '-') {
    const std::string cmd = argv[1];
    const char* known[] = {"scene", "truth", "render", "sweep", "estimate", "run", "compare"};
    if (std::find(std::begin(known), std::end(known), cmd) == std::end(known)) {
      std::cerr << "mvrp: unknown command '" << mvrp::ShownText(cmd)
                << "' (expected one of scene, truth, render, sweep, estimate, run, compare, view; "
                   "see mvrp --help)\n";
      return mvrp::kExitBadInput;
    }
  }

  CLI::App app{"mvrp: monocular vision-based relative pose (MVRP) simulation harness"};
  app.require_subcommand(1);
  std::string scene;
  std::vector<std::string> sets;
  const char* set_help = "override a scene value: KEY=VALUE, e.g. estimator.t1_px=3 (repeatable)";

  auto* scene_cmd = app.add_subcommand("scene", "print the resolved scene as JSON");
  scene_cmd->add_option("scene", scene, "scene file (default: scenes/paper.yaml)");
  scene_cmd->add_option("--set", sets, set_help);

  auto* truth_cmd = app.add_subcommand("truth", "print every beacon's truth projection as CSV");
  truth_cmd->add_option("scene", scene, "scene file (default: scenes/paper.yaml)");
  truth_cmd->add_option("--set", sets, set_help);

  mvrp::RenderCommandOptions render;
  auto* render_cmd =
      app.add_subcommand("render", "render frames to PNG (with truth.csv for --all)");
  render_cmd->add_option("scene", render.scene, "scene file (default: scenes/paper.yaml)");
  render_cmd->add_option("--set", render.overrides, set_help);
  render_cmd->add_option("--frame", render.frame, "render frame K (from 0)")->check(WholeNumber(9));
  render_cmd->add_flag("--all", render.all, "render every frame into DIR");
  render_cmd->add_option("--out", render.out, "FILE.png (--frame) or DIR (--all)")->required();
  render_cmd->add_flag(
      "--depth", render.depth,
      "also write depth: 16-bit PNG in millimetres and 32-bit float TIFF in metres");
  render_cmd->add_flag("--force", render.force, "replace an existing DIR");
  render_cmd->add_flag("--labels", render.labels,
                       "also write per-frame JSON labels (pose, beacon pixels) and camera.json");

  mvrp::SweepCommandOptions sweep;
  auto* sweep_cmd = app.add_subcommand("sweep", "the paper's comparison along the trajectory");
  sweep_cmd->add_option("scene", sweep.scene, "scene file (default: scenes/paper.yaml)");
  sweep_cmd->add_option("--set", sweep.overrides, set_help);
  sweep_cmd->add_option("--out", sweep.out, "output directory")->required();
  sweep_cmd->add_option("--detectors", sweep.detectors, "comma-separated detectors, or all")
      ->capture_default_str();
  sweep_cmd->add_option("--seed", sweep.seed, "master seed (replaces the scene's seeds)")
      ->check(WholeNumber(18));
  sweep_cmd->add_option("--frames", sweep.frames, "START:END[:STEP] (inclusive) or i,j,k");
  sweep_cmd
      ->add_option("--jobs", sweep.jobs, "threads for the detector chains (default: all cores)")
      ->check(CLI::Range(1, 1024));
  sweep_cmd->add_flag("--quiet", sweep.quiet, "no progress on stderr");
  sweep_cmd->add_flag("--force", sweep.force, "replace an existing DIR");
  sweep_cmd->add_flag("!--no-plots", sweep.plots, "skip the matplotlib plots");

  mvrp::EstimateCommandOptions est;
  auto* est_cmd = app.add_subcommand(
      "estimate", "the estimator on an external detector's points (CSV frame,u,v[,score])");
  est_cmd->add_option("scene", est.scene, "scene file (default: scenes/paper.yaml)");
  est_cmd->add_option("--set", est.overrides, set_help);
  est_cmd->add_option("--points", est.points, "CSV of frame,u,v[,score]")->required();
  est_cmd->add_option("--detector", est.detector, "the detector's name in the outputs")->required();
  est_cmd->add_option("--visibility", est.visibility,
                      "truth.csv of `mvrp render --all` (occlusion; default: in view = visible)");
  est_cmd->add_option("--out", est.out, "output directory")->required();
  est_cmd->add_option("--frames", est.frames, "START:END[:STEP] (inclusive) or i,j,k");
  est_cmd->add_option("--min-score", est.min_score, "drop points scored below S");
  est_cmd->add_flag("--quiet", est.quiet, "no summary line on stderr");
  est_cmd->add_flag("--force", est.force, "replace an existing DIR");
  est_cmd->add_flag("!--no-plots", est.plots, "skip the matplotlib plots");

  mvrp::RunCommandOptions run;
  auto* run_cmd = app.add_subcommand(
      "run", "the pipeline on recorded frames (images or a video) with a camera calibration");
  run_cmd->add_option(
      "scene,--scene", run.scene,
      "scene file: pitch, beacons, estimator, detectors (default: scenes/paper.yaml)");
  run_cmd->add_option("--set", run.overrides, set_help);
  auto* images = run_cmd->add_option("--images", run.input, "folder of *.png, *.jpg, *.jpeg");
  auto* video = run_cmd->add_option("--video", run.input, "video file (OpenCV)");
  images->excludes(video);
  run_cmd
      ->add_option("--calibration", run.calibration, "OpenCV FileStorage YAML or ROS camera_info")
      ->required();
  run_cmd->add_option("--truth", run.truth, "truth poses: CSV x,y,z,psi,theta,phi or TUM (.tum)");
  run_cmd->add_option("--visibility", run.visibility, "truth.csv of `mvrp render --all`");
  run_cmd->add_option("--prior", run.prior, "x,y,z,psi,theta,phi for the first frame");
  run_cmd->add_option("--detectors", run.detectors, "comma-separated detectors, or all")
      ->capture_default_str();
  run_cmd->add_option("--out", run.out, "output directory")->required();
  run_cmd->add_flag("--quiet", run.quiet, "no summary line on stderr");
  run_cmd->add_flag("--force", run.force, "replace an existing DIR");
  run_cmd->add_flag("!--no-plots", run.plots, "skip the matplotlib plots");

  std::string cmp_base, cmp_new, cmp_tolerances;
  auto* cmp_cmd = app.add_subcommand(
      "compare", "compare two sweep directories (Markdown); exit 1 when a metric got worse");
  cmp_cmd->add_option("base", cmp_base, "the reference sweep directory")->required();
  cmp_cmd->add_option("new", cmp_new, "the sweep directory to judge")->required();
  cmp_cmd->add_option("--tolerances", cmp_tolerances,
                      "CSV detector,estimator,metric,abs,rel[,better] added to the defaults");

  // Listed for --help only: "view" is dispatched above, before parsing (see `mvrp view --help`).
  app.add_subcommand("view", "live viewer: play the trajectory with the pipeline's overlays (GLFW)")
      ->allow_extras();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "mvrp: " << mvrp::OneLine(e.what()) << " (see mvrp --help)\n";
    return mvrp::kExitBadInput;
  }
  if (*scene_cmd) return mvrp::RunSceneCommand(scene, sets);
  if (*truth_cmd) return mvrp::RunTruthCommand(scene, sets);
  if (*render_cmd) return mvrp::RunRenderCommand(render);
  if (*sweep_cmd) {
    sweep.has_seed = sweep_cmd->count("--seed") > 0;
    sweep.has_frames = sweep_cmd->count("--frames") > 0;
    for (int i = 0; i < argc; ++i) sweep.command_line += (i ? " " : "") + std::string(argv[i]);
    return mvrp::RunSweepCommand(sweep);
  }
  auto command_line = [&] {
    std::string s;
    for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
    return s;
  };
  if (*run_cmd) {
    if (run.input.empty()) {
      std::cerr << "mvrp run: give --images DIR or --video FILE\n";
      return mvrp::kExitBadInput;
    }
    run.command_line = command_line();
    return mvrp::RunRecordedCommand(run);
  }
  if (*cmp_cmd) return mvrp::RunCompareCommand(cmp_base, cmp_new, cmp_tolerances);
  if (*est_cmd) {
    est.has_frames = est_cmd->count("--frames") > 0;
    est.has_min_score = est_cmd->count("--min-score") > 0;
    est.command_line = command_line();
    return mvrp::RunEstimateCommand(est);
  }
  return mvrp::kExitBadInput;
}

}  // namespace
