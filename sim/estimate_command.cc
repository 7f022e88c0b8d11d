// `mvrp estimate`: an external detector's points through the MVRP estimator and solvePnP, written
// as a sweep directory (the same frames.csv, summary, plots and TUM files as `mvrp sweep`).
#include <chrono>
#include <cstdio>
#include <iostream>

#include "sim/commands.h"
#include "sim/external.h"
#include "sim/output.h"
#include "sim/scene.h"
#include "sim/sweep_dir.h"

namespace mvrp {

int RunEstimateCommand(const EstimateCommandOptions& o) {
  Scene scene;
  if (!LoadSceneOrReport(o.scene, o.overrides, &scene)) return kExitBadInput;
  const int n = static_cast<int>(scene.trajectory.size());
  EstimateConfig config;
  config.detector = o.detector;
  if (o.has_min_score) config.min_score = o.min_score;
  std::string err;
  if (std::string e = CheckDetectorName(o.detector); !e.empty()) err = "--detector: " + e;
  if (err.empty() && o.has_frames) err = ParseFrameRange(o.frames, n, &config.frames);
  if (err.empty() && o.out.empty()) err = "--out DIR is required";
  std::map<int, std::vector<ExternalPoint>> points;
  if (err.empty()) err = ReadPointsCsv(o.points, n, &points);
  if (err.empty() && !o.visibility.empty()) {
    err = ReadVisibilityCsv(o.visibility, static_cast<int>(scene.beacons.size()), &config.visible);
    std::vector<int> frames = config.frames;
    if (frames.empty())
      for (int f = 0; f < n; ++f) frames.push_back(f);
    if (err.empty()) err = CheckVisibilityCovers(o.visibility, config.visible, frames);
  }
  if (!err.empty()) {
    std::cerr << "mvrp estimate: " << OneLine(err) << "\n";
    return kExitBadInput;
  }
  StagedDir staged(o.out, o.force);
  if (!staged.error().empty()) {
    std::cerr << "mvrp estimate: " << staged.error() << "\n";
    return kExitBadInput;
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<FrameRow> rows;
  SweepDirContents contents;
  err = EstimateExternal(scene, config, points, &rows, &contents.truth_csv);
  if (!err.empty()) return ReportRunFailure("estimate", err);
  contents.scene = &scene;
  contents.rows = &rows;
  contents.detectors = {o.detector};
  contents.command_line = o.command_line;
  contents.renderer = "external points: " + o.points;
  contents.plots = o.plots;
  err = WriteSweepDir(staged, contents);
  if (err.empty()) err = staged.Commit();
  if (!err.empty()) return ReportRunFailure("estimate", err);
  if (!o.quiet)
    std::fprintf(stderr, "estimate: %zu frames of %s, wrote %s in %.1f s\n", rows.size() / 2,
                 o.detector.c_str(), o.out.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace mvrp
