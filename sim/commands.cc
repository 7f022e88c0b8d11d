#include "sim/commands.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "sim/labels.h"
#include "sim/output.h"
#include "sim/scene.h"
#include "sim/scene_renderer.h"
#include "sim/sweep.h"
#include "sim/sweep_dir.h"
#include "sim/truth.h"

#include <unistd.h>
#include <chrono>
#include <cstdlib>

namespace mvrp {
namespace {

bool Load(const std::string& path, const std::vector<std::string>& overrides, Scene* scene) {
  const std::string err = LoadScene(path.empty() ? DefaultScenePath() : path, scene, overrides);
  if (!err.empty()) std::cerr << "mvrp: " << err << "\n";
  return err.empty();
}

// The renderer's RGB as an image file (OpenCV writes B, G, R).
cv::Mat ToBgr(const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

// Depth in millimetres, 16 bit (0 = sky; depths beyond 65.535 m saturate at 65535).
cv::Mat DepthMillimetres(const cv::Mat& depth) {
  cv::Mat mm;
  depth.convertTo(mm, CV_16U, 1000.0);  // saturates at 65535
  return mm;
}

// FILE.png -> FILE_depth.png (16-bit millimetres) or FILE_depth.tiff (32-bit float metres).
std::string DepthPath(const std::string& png, const char* ext) {
  const std::filesystem::path p(png);
  return (p.parent_path() / (p.stem().string() + "_depth" + ext)).string();
}

// One frame's files (the image and, with depth, both depth files), written as one: on failure
// none of them is touched.
// label: the frame's JSON label (sim/labels.h), written beside as FILE.json; "" for none.
std::string WriteFrame(const std::string& png, const RenderedFrame& frame, bool depth,
                       const std::string& label = "") {
  std::vector<std::pair<std::string, cv::Mat>> images = {{png, ToBgr(frame.rgb)}};
  if (depth) {
    images.push_back({DepthPath(png, ".png"), DepthMillimetres(frame.depth)});
    images.push_back({DepthPath(png, ".tiff"), frame.depth});
  }
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& [path, image] : images) {
    files.push_back({path, ""});
    if (std::string e = EncodeImage(path, image, &files.back().second); !e.empty()) return e;
  }
  if (!label.empty())
    files.push_back({std::filesystem::path(png).replace_extension(".json").string(), label});
  return WriteFilesAtomic(files);
}

// Prints "mvrp CMD: ERR" and returns the exit status of a run-time failure: 128 + the signal when
// the run was interrupted, else kExitFailure.
int RunFailure(const char* cmd, const std::string& err) {
  std::cerr << "mvrp " << cmd << ": " << OneLine(err) << "\n";
  return Interrupted() ? InterruptedExitStatus() : kExitFailure;
}

}  // namespace

bool LoadSceneOrReport(const std::string& path, const std::vector<std::string>& overrides,
                       Scene* scene) {
  return Load(path, overrides, scene);
}

int ReportRunFailure(const char* cmd, const std::string& err) { return RunFailure(cmd, err); }

std::string OneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

int RunSceneCommand(const std::string& scene_path, const std::vector<std::string>& overrides) {
  Scene scene;
  if (!Load(scene_path, overrides, &scene)) return kExitBadInput;
  std::cout << SceneToJson(scene);
  return 0;
}

int RunTruthCommand(const std::string& scene_path, const std::vector<std::string>& overrides) {
  Scene scene;
  if (!Load(scene_path, overrides, &scene)) return kExitBadInput;
  std::string out = TruthCsvHeader("in_view");
  for (size_t f = 0; f < scene.trajectory.size(); ++f)
    out += TruthCsvRows(static_cast<int>(f), FrameTruth(scene, scene.trajectory[f]), false);
  std::cout << out;
  return 0;
}

int RunRenderCommand(const RenderCommandOptions& o) {
  Scene scene;
  if (!Load(o.scene, o.overrides, &scene)) return kExitBadInput;
  const int n = static_cast<int>(scene.trajectory.size());
  if (o.all == (o.frame >= 0)) {
    std::cerr << "mvrp render: give exactly one of --frame K or --all\n";
    return kExitBadInput;
  }
  if (!o.all && o.frame >= n) {
    std::cerr << "mvrp render: --frame " << o.frame << ": the scene has frames 0.." << n - 1
              << "\n";
    return kExitBadInput;
  }
  if (o.out.empty()) {
    std::cerr << "mvrp render: --out is required\n";
    return kExitBadInput;
  }
  if (!o.all && std::filesystem::path(o.out).extension() != ".png") {
    std::cerr << "mvrp render: --out " << o.out << ": expected a .png file name\n";
    return kExitBadInput;
  }
  std::unique_ptr<StagedDir> staged;
  if (o.all) {
    staged = std::make_unique<StagedDir>(o.out, o.force);
    if (!staged->error().empty()) {
      std::cerr << "mvrp render: " << staged->error() << "\n";
      return kExitBadInput;
    }
  } else {
    const auto dir = std::filesystem::path(o.out).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      std::cerr << "mvrp render: " << o.out << ": cannot write (directory " << dir.string()
                << " does not exist)\n";
      return kExitBadInput;
    }
    if (::access(dir.empty() ? "." : dir.c_str(), W_OK) != 0) {
      std::cerr << "mvrp render: " << o.out << ": cannot write (permission denied)\n";
      return kExitBadInput;
    }
  }
  std::string err;
  auto renderer = SceneRenderer::Create(scene, &err);
  if (!renderer) {
    std::cerr << "mvrp render: " << err << "\n";
    return kExitFailure;
  }
  RenderedFrame frame;
  if (!o.all) {
    renderer->Render(o.frame, scene.trajectory[o.frame], &frame);
    const Pose& pose = scene.trajectory[o.frame];
    err = WriteFrame(
        o.out, frame, o.depth,
        o.labels ? FrameLabelJson(scene, o.frame, std::filesystem::path(o.out).filename().string(),
                                  pose, FrameTruth(scene, pose, &frame.beacon_visible))
                 : "");
    if (!err.empty()) {
      std::cerr << "mvrp render: " << err << "\n";
      return kExitFailure;
    }
    return 0;
  }
  std::string truth = TruthCsvHeader("visible");
  char name[64];
  for (int f = 0; f < n; ++f) {
    if (Interrupted()) return RunFailure("render", "interrupted (nothing written)");
    renderer->Render(f, scene.trajectory[f], &frame);
    std::snprintf(name, sizeof name, "frame_%04d.png", f);
    const auto beacons = FrameTruth(scene, scene.trajectory[f], &frame.beacon_visible);
    err = WriteFrame(staged->Path(name), frame, o.depth,
                     o.labels ? FrameLabelJson(scene, f, name, scene.trajectory[f], beacons) : "");
    if (!err.empty()) return RunFailure("render", err);
    truth += TruthCsvRows(f, beacons, true);
  }
  err = WriteFileAtomic(staged->Path("truth.csv"), truth);
  if (err.empty() && o.labels)
    err = WriteFilesAtomic({{staged->Path("camera.json"), CameraJson(scene)},
                            {staged->Path("camera.yaml"), CameraOpenCvYaml(scene)}});
  if (err.empty()) err = staged->Commit();
  if (!err.empty()) return RunFailure("render", err);
  return 0;
}

int RunSweepCommand(const SweepCommandOptions& o) {
  Scene scene;
  if (!Load(o.scene, o.overrides, &scene)) return kExitBadInput;
  if (o.has_seed) {
    // As if the scene file said `seed: N` and nothing else about seeds.
    scene.seed = scene.sensor_seed = scene.prior.seed = o.seed;
  }
  SweepConfig config;
  config.jobs = o.jobs > 0 ? o.jobs : DefaultJobs();
  std::string err = ParseDetectorList(o.detectors, &config.detectors);
  if (err.empty() && (o.has_frames || !o.frames.empty()))
    err = ParseFrameRange(o.frames, static_cast<int>(scene.trajectory.size()), &config.frames);
  if (err.empty() && o.out.empty()) err = "--out DIR is required";
  if (!err.empty()) {
    std::cerr << "mvrp sweep: " << err << "\n";
    return kExitBadInput;
  }
  StagedDir staged(o.out, o.force);
  if (!staged.error().empty()) {
    std::cerr << "mvrp sweep: " << staged.error() << "\n";
    return kExitBadInput;
  }
  // A long run says so before it starts: about 0.1 us per pixel to render and 0.1 us per pixel per
  // detector (scenes/paper.yaml on one core: 71 frames x 3 detectors at 512x384 in about 4 s).
  const size_t n_frames = config.frames.empty() ? scene.trajectory.size() : config.frames.size();
  if (n_frames > 1000) {
    const double px = double(scene.intrinsics.width) * scene.intrinsics.height;
    const double s = n_frames * px * 1e-7 * (1.0 + config.detectors.size());
    std::fprintf(stderr,
                 "sweep: %zu frames x %zu detectors, estimated %.0f min (--frames runs fewer)\n",
                 n_frames, config.detectors.size(), std::ceil(s / 60));
  }
  const auto start = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO);
  if (!o.quiet) {
    config.progress = [&](int done, int total) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = done > 0 ? el / done * (total - done) : 0;
      if (tty || done == total || done % 10 == 0) {
        std::fprintf(stderr, "%ssweep: frame %d of %d, elapsed %.1f s, ETA %.1f s%s",
                     tty ? "\r" : "", done, total, el, eta, tty && done < total ? "" : "\n");
        std::fflush(stderr);
      }
    };
  }
  SweepResult result;
  err = RunSweep(scene, config, &result);
  if (!err.empty()) return RunFailure("sweep", err);
  SweepDirContents contents;
  contents.scene = &scene;
  contents.rows = &result.rows;
  contents.truth_csv = std::move(result.truth_csv);
  contents.detectors = config.detectors;
  contents.command_line = o.command_line;
  contents.renderer = result.context;
  contents.plots = o.plots;
  err = WriteSweepDir(staged, contents);
  if (!err.empty()) return RunFailure("sweep", err);
  err = staged.Commit();
  if (!err.empty()) return RunFailure("sweep", err);
  if (!o.quiet)
    std::fprintf(stderr, "sweep: wrote %s in %.1f s\n", o.out.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

int RunViewCommand(int argc, char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string viewer =
      ((ec ? std::filesystem::path() : self.parent_path()) / "mvrp-view").string();
  std::vector<char*> args = {const_cast<char*>(viewer.c_str())};
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(viewer.c_str(), args.data());
  std::cerr << "mvrp view: cannot run " << viewer << ": " << std::strerror(errno)
            << " (build the mvrp-view target)\n";
  return kExitFailure;
}

}  // namespace mvrp
