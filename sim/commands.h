// The `mvrp` sub-commands as plain functions (main.cc only parses the command line with CLI11).
// Each returns the process exit status: 0 on success, 2 on bad input, 1 on a run-time failure.
// Errors are printed to stderr as one line.
#pragma once

#include <string>
#include <vector>

namespace mvrp {

constexpr int kExitBadInput = 2;
// The text with its line breaks replaced by spaces (errors are one line).
std::string OneLine(std::string text);
constexpr int kExitFailure = 1;

struct Scene;
// Shared by the command files: loads SCENE (the default when empty) with --set overrides; false
// after printing the error.
bool LoadSceneOrReport(const std::string& path, const std::vector<std::string>& overrides,
                       Scene* scene);
// Prints "mvrp CMD: ERR" (one line); returns kExitFailure, or 128 + the signal when interrupted.
int ReportRunFailure(const char* cmd, const std::string& err);

// overrides: the --set KEY=VALUE assignments (sim/scene.h LoadScene).
int RunSceneCommand(const std::string& scene_path, const std::vector<std::string>& overrides);
int RunTruthCommand(const std::string& scene_path, const std::vector<std::string>& overrides);

struct RenderCommandOptions {
  std::string scene;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  int frame = -1;                      // --frame K
  bool all = false;                    // --all
  std::string out;                     // FILE.png for one frame, DIR for --all
  bool depth = false;                  // also write depth (16-bit PNG, millimetres)
  bool force = false;                  // replace an existing non-empty DIR
  bool labels = false;                 // per-frame JSON labels and camera.json (sim/labels.h)
};
int RunRenderCommand(const RenderCommandOptions& o);

struct SweepCommandOptions {
  std::string scene;
  std::vector<std::string> overrides;           // --set KEY=VALUE
  std::string out;                              // DIR
  std::string detectors = "harris,susan,fast";  // or "all"
  bool has_seed = false;
  unsigned long long seed = 0;  // --seed N replaces the scene's master and prior seeds
  std::string frames;           // --frames RANGE
  bool has_frames = false;      // --frames was given (then "" is an error)
  bool quiet = false, force = false, plots = true;
  int jobs = 0;  // --jobs N; 0: all cores
  std::string command_line;
};
int RunSweepCommand(const SweepCommandOptions& o);

// `mvrp estimate`: the estimator on an external detector's points (sim/external.h), written as a
// sweep directory (sim/estimate_command.cc).
struct EstimateCommandOptions {
  std::string scene;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  std::string points;                  // --points FILE (frame,u,v[,score])
  std::string detector;                // --detector NAME: the name in the rows and file names
  std::string visibility;              // --visibility truth.csv of `mvrp render --all`
  std::string out;                     // DIR
  std::string frames;                  // --frames RANGE
  bool has_frames = false;
  bool has_min_score = false;
  double min_score = 0;  // --min-score S: drop points scored below S
  bool quiet = false, force = false, plots = true;
  std::string command_line;
};
int RunEstimateCommand(const EstimateCommandOptions& o);

// `mvrp run`: the pipeline on recorded frames (sim/recorded.h), sim/run_command.cc.
struct RunCommandOptions {
  std::string scene;                   // pitch, beacons, estimator and detector options
  std::vector<std::string> overrides;  // --set KEY=VALUE
  std::string input;                   // --images DIR or --video FILE
  std::string calibration;             // --calibration FILE (OpenCV YAML or ROS camera_info)
  std::string truth;                   // --truth FILE (CSV or .tum), optional
  std::string visibility;              // --visibility truth.csv (occlusion), optional
  std::string prior;                   // --prior x,y,z,psi,theta,phi, optional with --truth
  std::string detectors = "harris,susan,fast";
  std::string out;
  bool quiet = false, force = false, plots = true;
  std::string command_line;
};
int RunRecordedCommand(const RunCommandOptions& o);

// `mvrp compare BASE NEW [--tolerances FILE]` (sim/compare.h): the Markdown report on stdout;
// exit 1 when a metric is worse than its tolerance.
int RunCompareCommand(const std::string& base, const std::string& now,
                      const std::string& tolerances_path);

// `mvrp view ARGS...`: runs the live viewer, the mvrp-view executable beside this one (it links
// GLFW, mvrp does not), with ARGS (execv; returns only when that fails, with kExitFailure).
int RunViewCommand(int argc, char** argv);

}  // namespace mvrp
