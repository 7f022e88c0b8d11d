// Renders a scene's frames: owns the GL context (OSMesa), the tanker mesh and the renderer, and
// turns a truth pose into the plain view the renderer takes (camera_from_tanker from the imaging
// model, sky-up and sun directions in the camera frame, a per-frame noise seed) plus what changes
// with time t = index / render.frame_rate_hz: the sub-frame poses of motion blur (the trajectory's
// rate at the frame, by central differences, times offsets over the exposure), the distractor
// lights lit at t (strobes), the faulty beacons' gains, and the auto-exposure gain.
//
// Auto-exposure makes a frame depend on the frames before it: frame K's gain is settled over the
// window of the W = AutoExposureWindow frames before it (render/auto_exposure.h), from their
// metered levels, which are kept here. Rendering frame K after frame K - 1 costs one frame;
// rendering it out of order first meters (a linear-only render, no sensor pass) those of the W
// frames before it it has not seen, at most W, so `mvrp render --frame K` costs at most W + 1
// renders for any K and gives the bytes of the K-th frame of `--all`.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "render/renderer.h"
#include "sim/scene/scene.h"

namespace mvrp {

class SceneRenderer {
 public:
  // nullptr and *error (one line) when OSMesa, the mesh or the renderer cannot be set up. The
  // scene is referenced, not copied: it must outlive the renderer.
  static std::unique_ptr<SceneRenderer> Create(const Scene& scene, std::string* error);
  // The same with a given (current) context, e.g. a window's (render/glfw_context.h).
  static std::unique_ptr<SceneRenderer> Create(const Scene& scene,
                                               std::unique_ptr<GlContext> context,
                                               std::string* error);

  // Renders frame `index` at pose `truth` (normally scene.trajectory[index]).
  void Render(int index, const Pose& truth, RenderedFrame* out);

  // Renders so far (full and metering-only), for tests of what a frame costs.
  long renders() const { return renders_; }

  // The view without the auto-exposure gain (1).
  RenderView View(int index, const Pose& truth) const;
  std::string ContextDescription() const { return context_->Description(); }

 private:
  SceneRenderer() = default;
  const Scene* scene_ = nullptr;
  std::unique_ptr<GlContext> context_;
  MeshData mesh_;
  std::vector<MeshData> boom_parts_;  // sim/boom.h, when the scene has a boom
  std::unique_ptr<Renderer> renderer_;
  // Auto-exposure: the metered level of each frame seen, those before the current window dropped.
  std::map<int, double> metered_;
  RenderedFrame meter_frame_;  // the metering renders' output (not the caller's frame)
  long renders_ = 0;
  double Metered(int frame, const Pose& truth_of_index, int index);
  double ExposureGain(int index, const Pose& truth);
  Intrinsics
      pinhole_;  // the camera the GL draws (the scene's, or with a lens the one LensFor made)
};

// With lens distortion, the GL draws a pinhole image with the scene's focal lengths that holds
// every ray of the distorted image (plus a margin of a few pixels) and resamples it (LensRemap).
// Fills the pinhole camera and the map; "" or the error (a lens whose pinhole image would exceed
// the GL's 16384 pixels, or whose pixels cannot be undistorted).
std::string LensFor(const Intrinsics& K, Intrinsics* pinhole, LensRemap* remap);

// The sub-frame poses of motion blur at frame `index` (without the centre pose): `truth` plus the
// trajectory's rate times offsets e (j / n) for j = +-1 .. +-(n - 1) / 2, n = samples, e the
// exposure. Empty when blur is off.
std::vector<Pose> SubframePoses(const Scene& scene, int index, const Pose& truth);

// The poses of a rolling shutter's bands of rows at frame `index`, top band first: `truth` plus the
// trajectory's rate times readout ((b + 0.5) / bands - 0.5), the time at which band b is read
// relative to the frame's. Empty for a global shutter.
std::vector<Pose> RollingShutterPoses(const Scene& scene, int index, const Pose& truth);

// Seed of one noise source for one frame, derived from the scene's master seed (SplitMix64), so
// that every source has its own generator and the same scene and seed give the same bytes.
std::uint64_t DeriveSeed(std::uint64_t master, std::uint64_t stream, std::uint64_t index);

}  // namespace mvrp
