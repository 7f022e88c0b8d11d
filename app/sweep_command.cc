// `mvrp sweep`: the paper's comparison along the trajectory. The rendered frames go through every
// chosen detector's chain (sim/pipeline/sweep.h) and stream into the sweep directory
// (sim/report/sweep_dir.h).
#include <cmath>
#include <cstdio>

#include "app/commands.h"
#include "sim/pipeline/sweep.h"
#include "sim/report/sweep_dir.h"
#include "sim/scene/scene.h"
#include "util/output.h"

namespace mvrp {
namespace {

// A long run says so before it starts: about 0.1 us per pixel to render and 0.1 us per pixel per
// detector (scenes/paper.yaml on one core: 71 frames x 3 detectors at 512x384 in about 4 s).
void WarnIfLong(const Scene& scene, size_t n_frames, size_t n_detectors) {
  if (n_frames <= 1000) return;
  const double px = double(scene.intrinsics.width) * scene.intrinsics.height;
  const double s = n_frames * px * 1e-7 * (1.0 + n_detectors);
  std::fprintf(stderr,
               "sweep: %zu frames x %zu detectors, estimated %.0f min (--frames runs fewer)\n",
               n_frames, n_detectors, std::ceil(s / 60));
}

// Streams the rendered frames through the chains into the staged directory.
std::string Sweep(const SweepCommandOptions& o, const Scene& scene,
                  const std::vector<std::string>& detectors, const std::vector<int>& frames,
                  const StagedDir& staged) {
  SweepDirSpec spec;
  spec.scene = &scene;
  spec.detectors = detectors;
  spec.command_line = o.command_line;
  spec.plots = o.output.plots;
  spec.points = o.points_csv;
  SweepDirWriter writer(staged, spec);
  SweepConfig config;
  config.points = o.points_csv;
  config.detectors = detectors;
  config.frames = frames;
  config.jobs = o.jobs > 0 ? o.jobs : DefaultJobs();
  config.progress = ProgressPrinter("sweep", o.output.quiet);
  std::string renderer;
  const std::string err = RunRenderedSweep(scene, config, &writer, &renderer);
  writer.set_renderer(renderer);
  return err.empty() ? writer.Finish() : err;
}

}  // namespace

int RunSweepCommand(const SweepCommandOptions& o) {
  Scene scene;
  if (!LoadSceneOrReport(o.scene.scene, o.scene.overrides, &scene)) return kExitBadInput;
  if (o.has_seed) {
    // As if the scene file said `seed: N` and nothing else about seeds.
    scene.seed = scene.sensor_seed = scene.prior.seed = o.seed;
  }
  std::vector<std::string> detectors;
  std::vector<int> frames;
  std::string err = ParseDetectorList(o.detectors, &detectors);
  if (err.empty() && (o.frames.given || !o.frames.text.empty()))
    err = ParseFrameRange(o.frames.text, static_cast<int>(scene.trajectory.size()), &frames);
  if (err.empty() && o.output.out.empty()) err = "--out DIR is required";
  if (!err.empty()) return ReportBadInput("sweep", err);
  if (int rc = CheckFrameCost("sweep", scene)) return rc;
  frames = FramesOrAll(scene, frames);
  StagedDir staged(o.output.out, o.output.force);
  if (!staged.error().empty()) return ReportBadInput("sweep", staged.error());
  WarnIfLong(scene, frames.size(), detectors.size());
  const auto start = std::chrono::steady_clock::now();
  err = Sweep(o, scene, detectors, frames, staged);
  if (err.empty()) err = staged.Commit();
  if (!err.empty()) return ReportRunFailure("sweep", err);
  if (!o.output.quiet)
    std::fprintf(stderr, "sweep: wrote %s in %.1f s\n", o.output.out.c_str(), SecondsSince(start));
  return 0;
}

}  // namespace mvrp
