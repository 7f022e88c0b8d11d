// The `mvrp` sub-commands as plain functions, one file each (app/*_command.cc); app/main.cc holds
// the command table, parses the command line with CLI11 into the structs below and calls them.
// The option groups that several commands share (SCENE and --set, --out/--force/--quiet/
// --no-plots, --frames, --jobs, --detectors) are one struct each, declared once in main.cc.
// Each command returns the process exit status: 0 on success, 2 on bad input, 1 on a run-time
// failure (128 + the signal when interrupted). Errors are printed to stderr as one line.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "util/text.h"

namespace mvrp {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

// SCENE (the default scene when empty) and its --set KEY=VALUE overrides (sim/scene/scene.h).
struct SceneArgs {
  std::string scene;
  std::vector<std::string> overrides;
};
// --out DIR (or FILE), --force (replace an earlier result), --quiet, --no-plots.
struct OutputArgs {
  std::string out;
  bool force = false, quiet = false, plots = true;
};
// --frames START:END[:STEP] or i,j,k; given: it was on the command line (then "" is an error).
struct FramesArg {
  std::string text;
  bool given = false;
};

struct Scene;
// Loads a.scene with a.overrides; false after printing the error.
bool LoadSceneOrReport(const std::string& path, const std::vector<std::string>& overrides,
                       Scene* scene);
// Prints "mvrp CMD: ERR" (one line); returns kExitBadInput.
// The frame-cost check of the commands that render (sim/scene/frame_cost.h): 0 when the frames fit
// in memory (a warning line first when they are large), else kExitBadInput after the line.
int CheckFrameCost(const char* cmd, const Scene& scene);
int ReportBadInput(const char* cmd, const std::string& err);
// Prints "mvrp CMD: ERR" (one line); returns kExitFailure, or 128 + the signal when interrupted.
int ReportRunFailure(const char* cmd, const std::string& err);
// argv joined by spaces (recorded in scene.json).
std::string JoinedCommandLine(int argc, char** argv);
// "CMD: frame K of N, elapsed, ETA" on stderr (a rewritten line on a terminal); empty when quiet.
std::function<void(int, int)> ProgressPrinter(const char* cmd, bool quiet);
double SecondsSince(std::chrono::steady_clock::time_point start);

int RunSceneCommand(const SceneArgs& a);  // the resolved scene as JSON
int RunTruthCommand(const SceneArgs& a);  // every beacon's truth projection as CSV

struct RenderCommandOptions {
  SceneArgs scene;
  int frame = -1;       // --frame K
  bool all = false;     // --all
  OutputArgs output;    // FILE.png for one frame, DIR for --all
  bool depth = false;   // also write depth (16-bit PNG, millimetres; 32-bit TIFF, metres)
  bool labels = false;  // per-frame JSON labels and camera.json (sim/report/labels.h)
};
int RunRenderCommand(const RenderCommandOptions& o);

struct SweepCommandOptions {
  SceneArgs scene;
  OutputArgs output;
  std::string detectors = "harris,susan,fast";  // or "all"
  bool has_seed = false;
  unsigned long long seed = 0;  // --seed N replaces the scene's master and prior seeds
  FramesArg frames;
  int jobs = 0;             // --jobs N; 0: all cores
  bool points_csv = false;  // --points-csv: points.csv beside frames.csv
  std::string command_line;
};
int RunSweepCommand(const SweepCommandOptions& o);

// `mvrp estimate`: the estimator on an external detector's points (sim/pipeline/external.h),
// written as a sweep directory.
struct EstimateCommandOptions {
  SceneArgs scene;
  OutputArgs output;
  std::string points;      // --points FILE (frame,u,v[,score])
  std::string detector;    // --detector NAME: the name in the rows and file names
  std::string visibility;  // --visibility truth.csv of `mvrp render --all`
  FramesArg frames;
  bool has_min_score = false;
  double min_score = 0;  // --min-score S: drop points scored below S
  std::string command_line;
};
int RunEstimateCommand(const EstimateCommandOptions& o);

// `mvrp run`: the pipeline on recorded frames (sim/pipeline/recorded.h).
struct RunCommandOptions {
  SceneArgs scene;  // pitch, beacons, estimator and detector options
  OutputArgs output;
  std::string input;        // --images DIR or --video FILE
  std::string calibration;  // --calibration FILE (OpenCV YAML or ROS camera_info)
  std::string truth;        // --truth FILE (CSV or .tum), optional
  std::string visibility;   // --visibility truth.csv (occlusion), optional
  std::string prior;        // --prior x,y,z,psi,theta,phi, optional with --truth
  std::string detectors = "harris,susan,fast";
  std::string command_line;
};
int RunRecordedCommand(const RunCommandOptions& o);

// `mvrp compare BASE NEW [--tolerances FILE]` (sim/report/compare.h): the Markdown report on
// stdout; exit 1 when a metric is worse than its tolerance.
struct CompareCommandOptions {
  std::string base, now, tolerances;
};
int RunCompareCommand(const CompareCommandOptions& o);

// `mvrp options`: the option tables of docs/scenes.md (Markdown), from the declarations.
std::string OptionTablesMarkdown();
int RunOptionsCommand();

// `mvrp view ARGS...`: runs the live viewer, the mvrp-view executable beside this one (it links
// GLFW, mvrp does not), with ARGS (execv; returns only when that fails, with kExitFailure).
int RunViewCommand(int argc, char** argv);

}  // namespace mvrp
