// Scene files (YAML): the set-up of one experiment. scenes/paper.yaml is the paper's §5.1.
//
// One loader fills a Scene and can print every resolved value (ToJson). Unknown keys, wrong types,
// missing required fields and out-of-range values are errors naming file, line:column, key and
// what was expected. Library code never exits: LoadScene returns the error text.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "estimator/imaging_model.h"
#include "render/render_options.h"

namespace mvrp {

// GPS/INS prior for the first frame (§4.3): truth plus Gaussian noise, seeded.
struct PriorOptions {
  std::array<double, 6> sigma = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};  // metres and degrees
  std::uint64_t seed = 1;
};

// Key/value parameters of one named section entry (a detector's options, the estimator's).
using ParamMap = std::map<std::string, double>;

struct Scene {
  std::string path;  // the file it was read from ("" for built-in)
  std::string name;
  std::uint64_t seed = 1;  // master seed; every noise source derives its own from it
  // Seed of the sensor's read noise (render.sensor.seed; the master seed when not given). Each
  // frame's noise generator is seeded with DeriveSeed(sensor_seed, 1, frame).
  std::uint64_t sensor_seed = 1;

  Intrinsics intrinsics;
  double pitch_deg = 38.0;
  double hfov_deg = 0;  // 0 when fx, fy were given explicitly

  std::vector<Eigen::Vector3d> beacons;  // tanker frame, metres (Table 1)
  std::vector<Pose> trajectory;          // tanker in UAV frame per frame

  // Estimator section: T1 (px) and T2 (%) of §4.2 and the rest of the estimator's options.
  ParamMap estimator;
  PriorOptions prior;

  // Detector name -> its options, as given in the `detectors:` section.
  std::map<std::string, ParamMap> detectors;

  // Render section; render.mesh is resolved relative to the scene file.
  RenderOptions render;
};

// Loads and validates a scene file. Returns "" on success, else a one-line error
// "FILE:LINE:COL: KEY: expected ..., got ...".
// `overrides` are "KEY=VALUE" assignments applied on top of the file (the --set option): KEY is a
// dotted path (estimator.t1_px, render.sensor.noise_sigma, camera.hfov_deg), VALUE is YAML
// (3, [0, 80, 60, 0, 0, 0], true). The file must be valid on its own; an error caused by an
// override is reported as "--set: KEY: ...".
std::string LoadScene(const std::string& path, Scene* scene,
                      const std::vector<std::string>& overrides = {});

// The scene every command uses when none is given: scenes/paper.yaml of the source tree or of the
// install, whichever exists.
std::string DefaultScenePath();

// Resolved scene as JSON (the output of `mvrp scene`), with every estimator option and every
// registered detector's resolved parameters.
std::string SceneToJson(const Scene& scene);

// A JSON string literal (quotes, backslashes and control characters escaped).
std::string JsonString(const std::string& s);

// The estimator's options: defaults overridden by the `estimator:` section (validated on load).
struct MvrpOptions;
MvrpOptions EstimatorOptions(const Scene& scene);
// A detector's parameters from the `detectors:` section; `name+subpix` inherits `name`'s entry and
// its own entry overrides it.
ParamMap DetectorParamsFor(const Scene& scene, const std::string& detector);

}  // namespace mvrp
