// `mvrp run`: the pipeline on recorded frames (a folder of images or a video) with a calibration
// file; with truth poses it writes a sweep directory, without them the estimates and statuses.
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "sim/commands.h"
#include "sim/recorded.h"
#include "sim/scene.h"
#include "sim/sweep_dir.h"

namespace mvrp {
namespace {

std::string ParsePrior(const std::string& text, Pose* pose) {
  std::stringstream ss(text);
  std::vector<double> v;
  for (std::string x; std::getline(ss, x, ',');) {
    char* end = nullptr;
    const double d = std::strtod(x.c_str(), &end);
    if (x.empty() || *end != '\0' || !std::isfinite(d))
      return "--prior " + text + ": expected x,y,z,psi,theta,phi (metres, degrees), got '" + x +
             "'";
    v.push_back(d);
  }
  if (v.size() != 6)
    return "--prior " + text + ": expected 6 values x,y,z,psi,theta,phi, got " +
           std::to_string(v.size());
  *pose = Pose::FromVector(Eigen::Map<Eigen::Matrix<double, 6, 1>>(v.data()));
  return "";
}

// The vision registry's names (the oracles need rendered truth: they belong to `mvrp sweep`).
std::string ParseRecordedDetectors(const std::string& text, std::vector<std::string>* names) {
  if (std::string e = ParseDetectorList(text, names); !e.empty()) return e;
  std::vector<std::string> out;
  for (const auto& n : *names) {
    if (n == "oracle" || n == "oracle-int") {
      if (text == "all") continue;
      return "--detectors: " + n + " needs the rendered truth (use mvrp sweep)";
    }
    out.push_back(n);
  }
  *names = out;
  return "";
}

}  // namespace

int RunRecordedCommand(const RunCommandOptions& o) {
  Scene scene;
  if (!LoadSceneOrReport(o.scene, o.overrides, &scene)) return kExitBadInput;
  RecordedConfig config;
  std::string err = ParseRecordedDetectors(o.detectors, &config.detectors);
  if (err.empty() && o.out.empty()) err = "--out DIR is required";
  if (err.empty()) err = ReadCalibration(o.calibration, &config.calibration);
  if (err.empty()) {
    // The calibration replaces the scene's camera; the pitch and beacons stay the scene's.
    scene.intrinsics = config.calibration.intrinsics;
    scene.hfov_deg = 0;
  }
  if (err.empty() && !o.truth.empty()) err = ReadTruthPoses(o.truth, &config.truth);
  if (err.empty() && !o.visibility.empty()) {
    if (o.truth.empty())
      err = "--visibility needs --truth (it says which beacons the truth poses can see)";
    else
      err =
          ReadVisibilityCsv(o.visibility, static_cast<int>(scene.beacons.size()), &config.visible);
  }
  if (err.empty()) {
    if (!o.prior.empty())
      err = ParsePrior(o.prior, &config.prior);
    else if (!config.truth.empty())
      config.prior = PriorPose(scene, config.truth.front());  // as the sweep: truth + GPS/INS noise
    else
      err = "--prior x,y,z,psi,theta,phi is required without --truth";
  }
  std::unique_ptr<FrameSource> source;
  if (err.empty()) source = FrameSource::Open(o.input, &err);
  if (err.empty() && !config.truth.empty() && source->Count() > 0 &&
      source->Count() > static_cast<int>(config.truth.size()))
    err = "--truth " + o.truth + ": " + std::to_string(config.truth.size()) + " poses for " +
          std::to_string(source->Count()) + " frames (expected one per frame)";
  if (!err.empty()) {
    std::cerr << "mvrp run: " << OneLine(err) << "\n";
    return kExitBadInput;
  }
  StagedDir staged(o.out, o.force);
  if (!staged.error().empty()) {
    std::cerr << "mvrp run: " << staged.error() << "\n";
    return kExitBadInput;
  }
  const auto start = std::chrono::steady_clock::now();
  RecordedResult result;
  err = RunRecorded(
      scene, source.get(), config,
      [](const RecordedFrame& f) {
        std::cerr << "mvrp run: skipped frame " << f.frame << " (" << f.name << "): " << f.bad
                  << "\n";
      },
      &result);
  if (err.empty() && result.frames.size() == static_cast<size_t>(result.bad))
    err = o.input + ": no frame could be read";
  if (!err.empty()) return ReportRunFailure("run", err);
  const std::string source_name = "recorded frames: " + o.input;
  std::vector<std::pair<std::string, std::string>> files = {
      {"inputs.csv", InputsCsv(result.frames)}};
  if (!config.truth.empty()) {
    config.truth.resize(result.frames.size());
    scene.trajectory = config.truth;
    SweepDirContents contents;
    contents.scene = &scene;
    contents.rows = &result.rows;
    contents.truth_csv = result.truth_csv;
    contents.detectors = config.detectors;
    contents.command_line = o.command_line;
    contents.renderer = source_name;
    contents.plots = o.plots;
    err = WriteSweepDir(staged, contents);
  } else {
    scene.trajectory.clear();
    files.push_back({"estimates.csv", EstimatesCsv(result.rows)});
    files.push_back({"scene.json", SceneJsonWithRun(scene, o.command_line, source_name)});
    for (const auto& d : config.detectors) {
      files.push_back(
          {"trajectory_" + FileSafe(d) + ".tum", TumTrajectory(result.rows, d, "mvrp")});
      files.push_back({"trajectory_" + FileSafe(d) + "_solvepnp.tum",
                       TumTrajectory(result.rows, d, "solvepnp")});
    }
  }
  for (const auto& [name, data] : files)
    if (err.empty()) err = WriteFileAtomic(staged.Path(name), data);
  if (err.empty()) err = staged.Commit();
  if (!err.empty()) return ReportRunFailure("run", err);
  if (!o.quiet)
    std::fprintf(stderr, "run: %zu frames (%d skipped), %zu detectors, wrote %s in %.1f s\n",
                 result.frames.size(), result.bad, config.detectors.size(), o.out.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace mvrp
