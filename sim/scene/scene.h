// Scene files (YAML): the set-up of one experiment. scenes/paper.yaml is the paper's §5.1.
//
// One loader fills a Scene and can print every resolved value (ToJson). Unknown keys, wrong types,
// missing required fields and out-of-range values are errors naming file, line:column, key and
// what was expected. Library code never exits: LoadScene returns the error text.
//
// Every numeric field has a physical range (README "Scene files"); the limits that bound the work
// and memory of one run are the constants below. Input files (the scene, a trajectory CSV) must be
// regular files no larger than their bound, checked before they are read.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "estimator/acquisition.h"
#include "estimator/imaging_model.h"
#include "render/render_options.h"
#include "sim/scene/boom.h"
#include "util/input_file.h"

namespace mvrp {

// GPS/INS prior for the first frame (§4.3): truth plus Gaussian noise, seeded (`truth_noise`,
// the default), or none at all (`none`: acquisition from the first frame, estimator/acquisition.h).
enum class PriorSource { kTruthNoise, kNone };
const char* ToString(PriorSource s);  // "truth_noise", "none"
struct PriorOptions {
  PriorSource source = PriorSource::kTruthNoise;
  std::array<double, 6> sigma = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};  // metres and degrees
  std::uint64_t seed = 1;
};

// Key/value parameters of one named section entry (a detector's options, the estimator's).
using ParamMap = std::map<std::string, double>;

// Bounds on the inputs (README "Scene files").
constexpr std::uintmax_t kMaxSceneFileBytes = 16u << 20;  // 16 MiB
constexpr std::uintmax_t kMaxCsvFileBytes = 256u << 20;   // 256 MiB
constexpr int kMaxImageSide = 16384;                      // llvmpipe's GL_MAX_RENDERBUFFER_SIZE
// width * height * max(1, msaa_samples): the renderer keeps 20 bytes per sample (RGBA32F colour
// and a 32-bit depth), so this is about 1.3 GB of GL buffers.
constexpr long long kMaxImageSamples = 1LL << 26;
constexpr double kMaxTranslationM = 1e4;              // pose translations: within ±10 km
constexpr double kMaxAngleDeg = 360;                  // pose angles
constexpr double kMinFocalPx = 1, kMaxFocalPx = 1e6;  // camera.fx, fy (and a calibration's)
constexpr int kDefaultMaxFrames = 100000;             // trajectory.max_frames
constexpr int kMaxMaxFrames = 10000000;  // the most that trajectory.max_frames may allow

struct Scene {
  std::string path;  // the file it was read from ("" for built-in)
  std::string name;
  std::uint64_t seed = 1;  // master seed; every noise source derives its own from it
  // Seed of the sensor's read noise (render.sensor.seed; the master seed when not given). Each
  // frame's noise generator is seeded with DeriveSeed(sensor_seed, 1, frame).
  std::uint64_t sensor_seed = 1;

  Intrinsics intrinsics;    // with the lens distortion (camera.k1 ...) when given
  std::string calibration;  // camera.calibration, resolved ("" when the camera is in the file)
  double pitch_deg = 38.0;
  double hfov_deg = 0;  // 0 when fx, fy were given explicitly

  std::vector<Eigen::Vector3d> beacons;  // tanker frame, metres (Table 1)
  std::vector<Pose> trajectory;          // tanker in UAV frame per frame
  int max_frames = kDefaultMaxFrames;    // trajectory.max_frames: the cap on trajectory.size()

  // Estimator section: T1 (px) and T2 (%) of §4.2 and the rest of the estimator's options.
  ParamMap estimator;
  PriorOptions prior;
  // Acquisition (estimator/acquisition.h): enabled by default exactly when prior.source is none.
  AcquisitionOptions acquisition;

  // Detector name -> its options, as given in the `detectors:` section.
  std::map<std::string, ParamMap> detectors;
  // `error_models: FILE` (relative to the scene): detector name -> its error model's keys
  // (model_floor_px, ...; vision/point_uncertainty.h), under what `detectors:` sets.
  std::string error_models_file;
  std::map<std::string, ParamMap> error_models;

  // Render section; render.mesh is resolved relative to the scene file.
  RenderOptions render;
  // Boom section (sim/boom.h): the boom's pose along the trajectory; off when absent.
  BoomOptions boom;

  // Where keys that later stages check were given: "camera.width" -> "FILE:LINE:COL" (keys that
  // were not given map to the file alone). See Locate.
  std::map<std::string, std::string> locations;
  // "FILE:LINE:COL: KEY" for an error found after loading (the GL's limits, the mesh file).
  std::string Locate(const std::string& key) const;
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

// The estimator's options: defaults overridden by the `estimator:` section (validated on load).
struct MvrpOptions;
MvrpOptions EstimatorOptions(const Scene& scene);
// A detector's parameters from the `detectors:` section; `name+subpix` inherits `name`'s entry and
// its own entry overrides it.
ParamMap DetectorParamsFor(const Scene& scene, const std::string& detector);

}  // namespace mvrp
