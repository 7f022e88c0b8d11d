// `mvrp run`: the pipeline on recorded frames (a folder of images or a video) with a calibration
// file; with truth poses it writes a sweep directory, without them the estimates and statuses.
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/recorded.h"
#include "sim/pipeline/sweep.h"
#include "sim/report/frames.h"
#include "sim/report/sweep_dir.h"
#include "sim/scene/scene.h"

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

// Reads the calibration (which replaces the scene's camera; the pitch and beacons stay the
// scene's), the truth, the visibility and the prior, and opens the frames. "" or the error.
std::string ReadRunInputs(const RunCommandOptions& o, Scene* scene, RecordedConfig* config,
                          std::vector<std::string>* detectors, std::optional<Pose>* prior,
                          std::unique_ptr<ImageReader>* reader) {
  if (std::string e = ParseRecordedDetectors(o.detectors, detectors); !e.empty()) return e;
  if (o.output.out.empty()) return "--out DIR is required";
  if (std::string e = ReadCalibration(o.calibration, &config->calibration); !e.empty()) return e;
  scene->intrinsics = config->calibration.intrinsics;
  scene->hfov_deg = 0;
  if (!o.truth.empty())
    if (std::string e = ReadTruthPoses(o.truth, &config->truth); !e.empty()) return e;
  if (!o.visibility.empty()) {
    if (o.truth.empty())
      return "--visibility needs --truth (it says which beacons the truth poses can see)";
    const int n_beacons = static_cast<int>(scene->beacons.size());
    if (std::string e = ReadVisibilityCsv(o.visibility, n_beacons,
                                          static_cast<int>(config->truth.size()), &config->visible);
        !e.empty())
      return e;
  }
  if (!o.prior.empty()) {
    Pose given;
    if (std::string e = ParsePrior(o.prior, &given); !e.empty()) return e;
    *prior = given;
  } else if (!config->truth.empty()) {
    *prior = StartPose(*scene, config->truth.front());  // as the sweep: truth + GPS/INS noise
  } else {
    // No prior and no truth: acquisition from the first frame (estimator/acquisition.h).
    scene->prior.source = PriorSource::kNone;
    scene->acquisition.enabled = true;
    prior->reset();
  }
  std::string err;
  *reader = ImageReader::Open(o.input, config->calibration.intrinsics.width,
                              config->calibration.intrinsics.height, &err);
  if (!err.empty()) return err;
  const int count = (*reader)->Count();
  if (!config->truth.empty() && count > static_cast<int>(config->truth.size()))
    return "--truth " + o.truth + ": " + std::to_string(config->truth.size()) + " poses for " +
           std::to_string(count) + " frames (expected one per frame)";
  return "";
}

}  // namespace

int RunRecordedCommand(const RunCommandOptions& o) {
  Scene scene;
  if (!LoadSceneOrReport(o.scene.scene, o.scene.overrides, &scene)) return kExitBadInput;
  RecordedConfig config;
  std::vector<std::string> detectors;
  std::optional<Pose> prior;
  std::unique_ptr<ImageReader> reader;
  if (std::string e = ReadRunInputs(o, &scene, &config, &detectors, &prior, &reader); !e.empty())
    return ReportBadInput("run", e);
  StagedDir staged(o.output.out, o.output.force);
  if (!staged.error().empty()) return ReportBadInput("run", staged.error());
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<DetectorChain>> owned;
  std::vector<DetectorChain*> chains;
  std::string err;
  for (const auto& name : detectors) {
    owned.push_back(DetectorChain::CreateRecorded(scene, name, prior, &config.calibration, &err));
    if (!owned.back()) return ReportRunFailure("run", err);
    chains.push_back(owned.back().get());
  }
  RecordedSource source(scene, reader.get(), config, "recorded frames: " + o.input);
  SweepDirSpec spec;
  spec.scene = &scene;
  spec.detectors = detectors;
  spec.command_line = o.command_line;
  spec.renderer = source.Description();
  spec.plots = o.output.plots;
  spec.truth = source.HasTruth();
  spec.rendered_visibility = source.RenderedVisibility();
  spec.inputs = true;
  SweepDirWriter writer(staged, spec);
  PipelineOptions run;
  run.bad_frame = [](const SourceFrame& f) {
    std::cerr << "mvrp run: skipped frame " << f.index << " (" << f.name << "): " << f.bad << "\n";
  };
  err = RunPipeline(&source, chains, EstimatorOptions(scene), run, &writer);
  if (err.empty() && writer.frames() == writer.bad()) err = o.input + ": no frame could be read";
  // scene.json: the recorded truth is the trajectory (none without truth).
  config.truth.resize(source.HasTruth() ? writer.frames() : 0);
  scene.trajectory = config.truth;
  if (err.empty()) err = writer.Finish();
  if (err.empty()) err = staged.Commit();
  if (!err.empty()) return ReportRunFailure("run", err);
  if (!o.output.quiet)
    std::fprintf(stderr, "run: %d frames (%d skipped), %zu detectors, wrote %s in %.1f s\n",
                 writer.frames(), writer.bad(), detectors.size(), o.output.out.c_str(),
                 SecondsSince(start));
  return 0;
}

}  // namespace mvrp
