// `mvrp estimate`: an external detector's points through the MVRP estimator and solvePnP, written
// as a sweep directory (the same frames.csv, summary, plots and TUM files as `mvrp sweep`).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/commands.h"
#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/external.h"
#include "sim/pipeline/sweep.h"
#include "sim/report/sweep_dir.h"
#include "sim/scene/scene.h"
#include "util/format.h"
#include "util/output.h"

namespace mvrp {

namespace {

// The arguments and input files, read; "" or the located error.
std::string ReadEstimateInputs(const EstimateCommandOptions& o, const Scene& scene,
                               std::vector<int>* frames,
                               std::map<int, std::vector<ExternalPoint>>* points,
                               Visibility* visible) {
  const int n = static_cast<int>(scene.trajectory.size());
  if (std::string e = CheckDetectorName(o.detector); !e.empty()) return "--detector: " + e;
  if (o.frames.given)
    if (std::string e = ParseFrameRange(o.frames.text, n, frames); !e.empty()) return e;
  *frames = FramesOrAll(scene, *frames);
  if (o.output.out.empty()) return "--out DIR is required";
  if (o.has_min_score && !std::isfinite(o.min_score))
    return "--min-score: expected a finite number, got " + Format("%g", o.min_score);
  bool has_score = false;
  if (std::string e = ReadPointsCsv(o.points, n, points, &has_score); !e.empty()) return e;
  if (o.has_min_score && !has_score)
    return "--min-score: " + o.points +
           " has no score column (frame,u,v,score...): there is nothing to compare with";
  if (o.visibility.empty()) return "";
  if (std::string e =
          ReadVisibilityCsv(o.visibility, static_cast<int>(scene.beacons.size()), n, visible);
      !e.empty())
    return e;
  return CheckVisibilityCovers(o.visibility, *visible, *frames);
}

}  // namespace

int RunEstimateCommand(const EstimateCommandOptions& o) {
  Scene scene;
  if (!LoadSceneOrReport(o.scene.scene, o.scene.overrides, &scene)) return kExitBadInput;
  std::vector<int> frames;
  std::map<int, std::vector<ExternalPoint>> points;
  Visibility visible;
  if (std::string e = ReadEstimateInputs(o, scene, &frames, &points, &visible); !e.empty())
    return ReportBadInput("estimate", e);
  StagedDir staged(o.output.out, o.output.force);
  if (!staged.error().empty()) return ReportBadInput("estimate", staged.error());
  const auto start = std::chrono::steady_clock::now();
  PointsSource source(scene, frames, points, visible, o.has_min_score ? o.min_score : -1e300,
                      "external points: " + o.points);
  auto chain = DetectorChain::CreateExternal(scene, o.detector,
                                             StartPose(scene, scene.trajectory[frames.front()]));
  SweepDirSpec spec;
  spec.scene = &scene;
  spec.detectors = {o.detector};
  spec.command_line = o.command_line;
  spec.renderer = source.Description();
  spec.plots = o.output.plots;
  spec.rendered_visibility = source.RenderedVisibility();
  SweepDirWriter writer(staged, spec);
  std::string err = RunPipeline(&source, {chain.get()}, EstimatorOptions(scene), {}, &writer);
  if (err.empty()) err = writer.Finish();
  if (err.empty()) err = staged.Commit();
  if (!err.empty()) return ReportRunFailure("estimate", err);
  if (!o.output.quiet)
    std::fprintf(stderr, "estimate: %d frames of %s, wrote %s in %.1f s\n", writer.frames(),
                 o.detector.c_str(), o.output.out.c_str(), SecondsSince(start));
  return 0;
}

}  // namespace mvrp
