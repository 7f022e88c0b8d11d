// `mvrp render`: one frame to FILE.png, or every frame into DIR with truth.csv (and, with
// --labels, per-frame JSON labels and the camera files), pulled from the rendered frame source.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "app/commands.h"
#include "sim/pipeline/frame_source.h"
#include "sim/report/labels.h"
#include "sim/scene/scene.h"
#include "sim/scene/truth.h"
#include "util/output.h"

namespace mvrp {
namespace {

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
// label: the frame's JSON label (sim/report/labels.h), written beside as FILE.json; "" for none.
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

// The arguments' errors before anything is rendered; "" when they are fine.
std::string CheckRenderArgs(const RenderCommandOptions& o, int n) {
  if (o.all == (o.frame >= 0)) return "give exactly one of --frame K or --all";
  if (!o.all && o.frame >= n)
    return "--frame " + std::to_string(o.frame) + ": the scene has frames 0.." +
           std::to_string(n - 1);
  if (o.output.out.empty()) return "--out is required";
  if (o.all) return "";
  if (std::filesystem::path(o.output.out).extension() != ".png")
    return "--out " + o.output.out + ": expected a .png file name";
  const auto dir = std::filesystem::path(o.output.out).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    return o.output.out + ": cannot write (directory " + dir.string() + " does not exist)";
  if (::access(dir.empty() ? "." : dir.c_str(), W_OK) != 0)
    return o.output.out + ": cannot write (permission denied)";
  return "";
}

int RenderOne(const RenderCommandOptions& o, const Scene& scene, RenderedSource* source) {
  SourceFrame f;
  std::string err;
  if (!source->Next(&f, &err)) return ReportRunFailure("render", err);
  const std::string name = std::filesystem::path(o.output.out).filename().string();
  err = WriteFrame(o.output.out, *f.rendered, o.depth,
                   o.labels ? FrameLabelJson(scene, f.index, name, f.truth_pose, f.truth) : "");
  return err.empty() ? 0 : ReportRunFailure("render", err);
}

int RenderAll(const RenderCommandOptions& o, const Scene& scene, RenderedSource* source,
              StagedDir* staged) {
  std::string truth = TruthCsvHeader("visible"), err;
  char name[64];
  SourceFrame f;
  while (source->Next(&f, &err)) {
    std::snprintf(name, sizeof name, "frame_%04d.png", f.index);
    err = WriteFrame(staged->Path(name), *f.rendered, o.depth,
                     o.labels ? FrameLabelJson(scene, f.index, name, f.truth_pose, f.truth) : "");
    if (!err.empty()) return ReportRunFailure("render", err);
    truth += TruthCsvRows(f.index, f.truth, true);
  }
  if (err.empty()) err = WriteFileAtomic(staged->Path("truth.csv"), truth);
  if (err.empty() && o.labels)
    err = WriteFilesAtomic({{staged->Path("camera.json"), CameraJson(scene)},
                            {staged->Path("camera.yaml"), CameraOpenCvYaml(scene)}});
  if (err.empty()) err = staged->Commit();
  return err.empty() ? 0 : ReportRunFailure("render", err);
}

}  // namespace

int RunRenderCommand(const RenderCommandOptions& o) {
  Scene scene;
  if (!LoadSceneOrReport(o.scene.scene, o.scene.overrides, &scene)) return kExitBadInput;
  if (std::string e = CheckRenderArgs(o, static_cast<int>(scene.trajectory.size())); !e.empty())
    return ReportBadInput("render", e);
  if (int rc = CheckFrameCost("render", scene)) return rc;
  std::unique_ptr<StagedDir> staged;
  if (o.all) {
    staged = std::make_unique<StagedDir>(o.output.out, o.output.force);
    if (!staged->error().empty()) return ReportBadInput("render", staged->error());
  }
  RenderedSourceOptions options;
  if (!o.all) options.frames = {o.frame};
  options.v_channel = options.crb = false;
  std::string err;
  auto source = RenderedSource::Create(scene, options, &err);
  if (!source) {
    std::cerr << "mvrp render: " << err << "\n";
    return kExitFailure;
  }
  return o.all ? RenderAll(o, scene, source.get(), staged.get())
               : RenderOne(o, scene, source.get());
}

}  // namespace mvrp
