// mvrp: the command-line front end. One table of commands (name, help, how its options are
// declared, what runs it), as COLMAP's exe/colmap.cc; the option groups several commands share
// are declared once below. CLI11 is included here alone (it costs ~10 s per translation unit);
// each command is a plain function of app/commands.h in its own file.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "util/output.h"
#include "util/text.h"

namespace mvrp {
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

// The shared option groups.
void AddScene(CLI::App* c, SceneArgs* a,
              const char* help = "scene file (default: scenes/paper.yaml)",
              const char* name = "scene") {
  c->add_option(name, a->scene, help);
  c->add_option("--set", a->overrides,
                "override a scene value: KEY=VALUE, e.g. estimator.t1_px=3 (repeatable)");
}
void AddOutput(CLI::App* c, OutputArgs* a, const char* what = "output directory",
               bool required = true) {
  auto* out = c->add_option("--out", a->out, what);
  if (required) out->required();
  c->add_flag("--force", a->force, "replace an existing DIR");
}
void AddRunOutput(CLI::App* c, OutputArgs* a, const char* quiet_help) {
  AddOutput(c, a);
  c->add_flag("--quiet", a->quiet, quiet_help);
  c->add_flag("!--no-plots", a->plots, "skip the matplotlib plots");
}
CLI::Option* AddFrames(CLI::App* c, FramesArg* a) {
  return c->add_option("--frames", a->text, "START:END[:STEP] (inclusive) or i,j,k");
}
void AddDetectors(CLI::App* c, std::string* detectors) {
  c->add_option("--detectors", *detectors, "comma-separated detectors, or all")
      ->capture_default_str();
}

// Every command's options, filled by parsing; `Run` reads them after the parse.
struct Options {
  SceneArgs scene;
  RenderCommandOptions render;
  SweepCommandOptions sweep;
  EstimateCommandOptions estimate;
  RunCommandOptions run;
  CompareCommandOptions compare;
};

struct Command {
  const char* name;
  const char* help;
  std::function<void(CLI::App*, Options*)> declare;
  std::function<int(CLI::App*, Options*, const std::string& command_line)> run;
};

void DeclareRender(CLI::App* c, Options* o) {
  RenderCommandOptions& r = o->render;
  AddScene(c, &r.scene);
  c->add_option("--frame", r.frame, "render frame K (from 0)")->check(WholeNumber(9));
  c->add_flag("--all", r.all, "render every frame into DIR");
  AddOutput(c, &r.output, "FILE.png (--frame) or DIR (--all)");
  c->add_flag("--depth", r.depth,
              "also write depth: 16-bit PNG in millimetres and 32-bit float TIFF in metres");
  c->add_flag("--labels", r.labels,
              "also write per-frame JSON labels (pose, beacon pixels) and camera.json");
}

void DeclareSweep(CLI::App* c, Options* o) {
  SweepCommandOptions& s = o->sweep;
  AddScene(c, &s.scene);
  AddRunOutput(c, &s.output, "no progress on stderr");
  AddDetectors(c, &s.detectors);
  c->add_option("--seed", s.seed, "master seed (replaces the scene's seeds)")
      ->check(WholeNumber(18));
  AddFrames(c, &s.frames);
  c->add_option("--jobs", s.jobs, "threads for the detector chains (default: all cores)")
      ->check(CLI::Range(1, 1024));
  c->add_flag("--points-csv", s.points_csv,
              "also write points.csv: every extracted point, its covariance and its error "
              "(scripts/calibrate.py)");
}

void DeclareEstimate(CLI::App* c, Options* o) {
  EstimateCommandOptions& e = o->estimate;
  AddScene(c, &e.scene);
  c->add_option("--points", e.points, "CSV of frame,u,v[,score][,sigma_u,sigma_v]")->required();
  c->add_option("--detector", e.detector, "the detector's name in the outputs")->required();
  c->add_option("--visibility", e.visibility,
                "truth.csv of `mvrp render --all` (occlusion; default: in view = visible)");
  AddRunOutput(c, &e.output, "no summary line on stderr");
  AddFrames(c, &e.frames);
  c->add_option("--min-score", e.min_score, "drop points scored below S");
}

void DeclareRun(CLI::App* c, Options* o) {
  RunCommandOptions& r = o->run;
  AddScene(c, &r.scene,
           "scene file: pitch, beacons, estimator, detectors (default: scenes/paper.yaml)",
           "scene,--scene");
  auto* images = c->add_option("--images", r.input, "folder of *.png, *.jpg, *.jpeg");
  auto* video = c->add_option("--video", r.input, "video file (OpenCV)");
  images->excludes(video);
  c->add_option("--calibration", r.calibration, "OpenCV FileStorage YAML or ROS camera_info")
      ->required();
  c->add_option("--truth", r.truth, "truth poses: CSV x,y,z,psi,theta,phi or TUM (.tum)");
  c->add_option("--visibility", r.visibility, "truth.csv of `mvrp render --all`");
  c->add_option("--prior", r.prior, "x,y,z,psi,theta,phi for the first frame");
  AddDetectors(c, &r.detectors);
  AddRunOutput(c, &r.output, "no summary line on stderr");
}

void DeclareCompare(CLI::App* c, Options* o) {
  c->add_option("base", o->compare.base, "the reference sweep directory")->required();
  c->add_option("new", o->compare.now, "the sweep directory to judge")->required();
  c->add_option("--tolerances", o->compare.tolerances,
                "CSV detector,estimator,metric,abs,rel[,better] added to the defaults");
}

const std::vector<Command>& Commands() {
  static const std::vector<Command> kCommands = {
      {"scene", "print the resolved scene as JSON",
       [](CLI::App* c, Options* o) { AddScene(c, &o->scene); },
       [](CLI::App*, Options* o, const std::string&) { return RunSceneCommand(o->scene); }},
      {"truth", "print every beacon's truth projection as CSV",
       [](CLI::App* c, Options* o) { AddScene(c, &o->scene); },
       [](CLI::App*, Options* o, const std::string&) { return RunTruthCommand(o->scene); }},
      {"render", "render frames to PNG (with truth.csv for --all)", DeclareRender,
       [](CLI::App*, Options* o, const std::string&) { return RunRenderCommand(o->render); }},
      {"sweep", "the paper's comparison along the trajectory", DeclareSweep,
       [](CLI::App* c, Options* o, const std::string& line) {
         o->sweep.has_seed = c->count("--seed") > 0;
         o->sweep.frames.given = c->count("--frames") > 0;
         o->sweep.command_line = line;
         return RunSweepCommand(o->sweep);
       }},
      {"estimate",
       "the estimator on an external detector's points (CSV frame,u,v[,score][,sigma_u,sigma_v])",
       DeclareEstimate,
       [](CLI::App* c, Options* o, const std::string& line) {
         o->estimate.frames.given = c->count("--frames") > 0;
         o->estimate.has_min_score = c->count("--min-score") > 0;
         o->estimate.command_line = line;
         return RunEstimateCommand(o->estimate);
       }},
      {"run", "the pipeline on recorded frames (images or a video) with a camera calibration",
       DeclareRun,
       [](CLI::App*, Options* o, const std::string& line) {
         if (o->run.input.empty())
           return ReportBadInput("run", "give --images DIR or --video FILE");
         o->run.command_line = line;
         return RunRecordedCommand(o->run);
       }},
      {"compare", "compare two sweep directories (Markdown); exit 1 when a metric got worse",
       DeclareCompare,
       [](CLI::App*, Options* o, const std::string&) { return RunCompareCommand(o->compare); }},
      {"options", "print the estimator's and detectors' option tables (Markdown)",
       [](CLI::App*, Options*) {},
       [](CLI::App*, Options*, const std::string&) { return RunOptionsCommand(); }},
      {"view", "live viewer: play the trajectory with the pipeline's overlays (GLFW)",
       [](CLI::App* c, Options*) { c->allow_extras(); }, nullptr},
  };
  return kCommands;
}

// What the commands printed must have reached standard output (a full disk, a closed pipe): a
// report that was cut short is a failure, not exit 0. `status` when it got there.
int CheckStandardOutput(const char* command, int status) {
  // The write that failed set errno (ENOSPC, EPIPE ...); nothing since clears the stream's error.
  const int earlier = std::ferror(stdout) ? errno : 0;
  std::cout.flush();
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  if (flushed && !std::cout.bad() && !std::ferror(stdout)) return status;
  const int err = errno ? errno : earlier;
  std::cerr << "mvrp " << command << ": cannot write to standard output ("
            << (err ? std::strerror(err) : "write error") << ")\n";
  return status ? status : kExitFailure;
}

// "scene, truth, ..., view".
std::string CommandList() {
  std::string list;
  for (const auto& c : Commands()) list += (list.empty() ? "" : ", ") + std::string(c.name);
  return list;
}

int Run(int argc, char** argv) {
  // Page faults are expensive on our machines: keep large per-frame buffers on the heap.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // `mvrp view ...` runs the viewer executable (GLFW) with the rest of the arguments.
  if (argc >= 2 && std::string(argv[1]) == "view") return RunViewCommand(argc - 2, argv + 2);
  // A first word that is no option and no command (CLI11 would say "A subcommand is required").
  if (argc >= 2 && argv[1][0] != '-') {
    const std::string word = argv[1];
    bool known = false;
    for (const auto& c : Commands()) known |= word == c.name;
    if (!known) {
      std::cerr << "mvrp: unknown command '" << ShownText(word) << "' (expected one of "
                << CommandList() << "; see mvrp --help)\n";
      return kExitBadInput;
    }
  }
  CLI::App app{"mvrp: monocular vision-based relative pose (MVRP) simulation harness"};
  app.require_subcommand(1);
  auto options = std::make_unique<Options>();
  std::vector<std::pair<CLI::App*, const Command*>> parsed;
  for (const auto& c : Commands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    c.declare(sub, options.get());
    parsed.push_back({sub, &c});
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "mvrp: " << OneLine(e.what()) << " (see mvrp --help)\n";
    return kExitBadInput;
  }
  for (const auto& [sub, command] : parsed)
    if (*sub && command->run)
      return CheckStandardOutput(command->name,
                                 command->run(sub, options.get(), JoinedCommandLine(argc, argv)));
  return kExitBadInput;
}

}  // namespace
}  // namespace mvrp

int main(int argc, char** argv) {
  mvrp::InstallInterruptHandlers();  // an interrupted run removes its staging directory
  try {
    return mvrp::Run(argc, argv);
  } catch (const std::exception& e) {  // library code returns errors; this is the last resort
    std::cerr << "mvrp: " << mvrp::OneLine(e.what()) << "\n";
    return mvrp::kExitFailure;
  }
}
