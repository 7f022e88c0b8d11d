// Frame sources: the pull-style input of the pipeline (OpenVINS's simulator is the model: the
// caller owns the loop and asks for the next measurement with its truth). A source yields one
// frame at a time: its image as the V channel the detectors read (rendered or recorded), or the
// points an outside detector found in it, the truth when there is one, and its time. The sweep,
// `mvrp estimate`, `mvrp run`, `mvrp render`, the viewer and the bindings all iterate a source;
// the detector chains consume one frame at a time (sim/pipeline/detector_chain.h), so that an
// acquisition stage, a filter or a closed loop plugs in at the same place.
//
// Three sources: RenderedSource (here: the scene's frames drawn by the scene renderer, truth with
// the rendered visibility), PointsSource (sim/pipeline/external.h: an external detector's CSV along
// the scene's trajectory) and RecordedSource (sim/pipeline/recorded.h: a folder of images or a
// video with a calibration and optional truth).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "sim/scene/scene.h"
#include "sim/scene/truth.h"

namespace mvrp {

class SceneRenderer;

// One frame as the pipeline sees it.
struct SourceFrame {
  int index = 0;      // the frame's number (trajectory index, or its place in the recording)
  double time_s = 0;  // index / render.frame_rate_hz
  std::string name;   // the image's file name, "VIDEO#N", or "" for rendered frames
  std::string bad;    // "" when usable, else why not (the chains carry their estimate over it)
  cv::Mat v;          // the V channel (§3); empty when the points are given
  // Its pixel noise, DN (vision/point_uncertainty.h ImageNoiseDn), measured once for every chain;
  // < 0: not measured (a chain then measures it).
  double noise_dn = -1;
  bool has_points = false;
  std::vector<Eigen::Vector2d> points;     // the given points (pixels), when has_points
  std::vector<Eigen::Matrix2d> point_cov;  // their covariances (px²), when given; else empty
  bool has_truth = false;
  Pose truth_pose;                 // the tanker in the UAV frame, when has_truth
  std::vector<BeaconTruth> truth;  // per beacon (all zero without truth)
  // Cramér–Rao standard deviations at the truth with the visible beacons for a 1 px pixel sigma
  // (sim/pipeline/scoring.h CrbUnitSigma); zero without truth.
  Eigen::Matrix<double, 6, 1> crb = Eigen::Matrix<double, 6, 1>::Zero();
  // RenderedSource only: the renderer's output (RGB, depth, visibility), valid until the next call.
  const RenderedFrame* rendered = nullptr;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame into *frame (its buffers are reused): true; false at the end, or with *error
  // (one line) when the source cannot go on (interrupted, a truth pose missing).
  virtual bool Next(SourceFrame* frame, std::string* error) = 0;
  // Frames still to come counted from the start, when known in advance; else -1.
  virtual int Count() const = 0;
  // Whether the frames carry truth, and whether its visibility is the rendered one (truth.csv's
  // last column is then `visible`, else `in_view`).
  virtual bool HasTruth() const = 0;
  virtual bool RenderedVisibility() const = 0;
  // What the frames come from, for scene.json ("llvmpipe ...", "recorded frames: DIR", ...).
  virtual std::string Description() const = 0;
};

struct RenderedSourceOptions {
  std::vector<int> frames;  // trajectory indices in order; empty: all
  bool v_channel = true;    // compute each frame's V channel (the detectors' input)
  bool crb = true;          // compute the Cramér–Rao bound at the truth
};

// The scene's frames, drawn by a SceneRenderer (sim/scene/scene_renderer.h), with the truth of the
// rendered visibility. Not thread-safe: call it on the thread that owns the GL context.
class RenderedSource : public FrameSource {
 public:
  // Owns a new renderer (OSMesa); nullptr and *error when it cannot be set up.
  static std::unique_ptr<RenderedSource> Create(const Scene& scene,
                                                const RenderedSourceOptions& options,
                                                std::string* error);
  // Draws with `renderer` (not owned; e.g. the viewer's window). The scene and renderer must
  // outlive the source.
  RenderedSource(const Scene& scene, SceneRenderer* renderer, RenderedSourceOptions options);
  ~RenderedSource() override;

  bool Next(SourceFrame* frame, std::string* error) override;
  int Count() const override { return static_cast<int>(frames_.size()); }
  bool HasTruth() const override { return true; }
  bool RenderedVisibility() const override { return true; }
  std::string Description() const override;
  // The next Next yields the frame at `position` of the list (0 .. Count()-1); false outside.
  bool Seek(int position);
  const std::vector<int>& frames() const { return frames_; }

 private:
  const Scene& scene_;
  std::unique_ptr<SceneRenderer> owned_;
  SceneRenderer* renderer_;
  RenderedSourceOptions options_;
  std::vector<int> frames_;
  size_t next_ = 0;
  RenderedFrame rendered_;
};

// The frames (scene.trajectory indices) a list names: `frames`, or all when it is empty.
std::vector<int> FramesOrAll(const Scene& scene, const std::vector<int>& frames);
// Parses "START:END[:STEP]" (inclusive) or "i,j,k" against n frames.
std::string ParseFrameRange(const std::string& text, int n, std::vector<int>* frames);

}  // namespace mvrp
