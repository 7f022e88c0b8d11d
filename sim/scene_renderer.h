// Renders a scene's frames: owns the GL context (OSMesa), the tanker mesh and the renderer, and
// turns a truth pose into the plain view the renderer takes (camera_from_tanker from the imaging
// model, sky-up and sun directions in the camera frame, a per-frame noise seed).
#pragma once

#include <memory>
#include <string>

#include "render/renderer.h"
#include "sim/scene.h"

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

  RenderView View(int index, const Pose& truth) const;
  std::string ContextDescription() const { return context_->Description(); }

 private:
  SceneRenderer() = default;
  const Scene* scene_ = nullptr;
  std::unique_ptr<GlContext> context_;
  MeshData mesh_;
  std::unique_ptr<Renderer> renderer_;
  Intrinsics
      pinhole_;  // the camera the GL draws (the scene's, or with a lens the one LensFor made)
};

// With lens distortion, the GL draws a pinhole image with the scene's focal lengths that holds
// every ray of the distorted image (plus a margin of a few pixels) and resamples it (LensRemap).
// Fills the pinhole camera and the map; "" or the error (a lens whose pinhole image would exceed
// the GL's 16384 pixels, or whose pixels cannot be undistorted).
std::string LensFor(const Intrinsics& K, Intrinsics* pinhole, LensRemap* remap);

// Seed of one noise source for one frame, derived from the scene's master seed (SplitMix64), so
// that every source has its own generator and the same scene and seed give the same bytes.
std::uint64_t DeriveSeed(std::uint64_t master, std::uint64_t stream, std::uint64_t index);

}  // namespace mvrp
