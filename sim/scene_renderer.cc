#include "sim/scene_renderer.h"

#include "render/gltf_loader.h"

namespace mvrp {

std::uint64_t DeriveSeed(std::uint64_t master, std::uint64_t stream, std::uint64_t index) {
  std::uint64_t z = master + 0x9e3779b97f4a7c15ULL * (1 + stream) + 0xbf58476d1ce4e5b9ULL * index;
  for (int i = 0; i < 2; ++i) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
  }
  return z;
}

std::unique_ptr<SceneRenderer> SceneRenderer::Create(const Scene& scene, std::string* error) {
  std::unique_ptr<GlContext> context = OsMesaContext::Create(error);
  if (!context) return nullptr;
  return Create(scene, std::move(context), error);
}

std::unique_ptr<SceneRenderer> SceneRenderer::Create(const Scene& scene,
                                                     std::unique_ptr<GlContext> context,
                                                     std::string* error) {
  std::unique_ptr<SceneRenderer> r(new SceneRenderer);
  r->scene_ = &scene;
  const auto& hc = scene.render.hull_color;
  if (std::string e =
          LoadGltfMesh(scene.render.mesh, &r->mesh_, {float(hc.x()), float(hc.y()), float(hc.z())});
      !e.empty()) {
    *error = scene.Locate("render.mesh") + ": " + e;
    return nullptr;
  }
  // The GL's limits, named by the scene key that asks for more (llvmpipe: 16384, 8 samples).
  const GlApi& gl = context->gl();
  GLint max_size = 0, max_samples = 0;
  gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const auto limit = [&](const char* key, int value, GLint max, const char* name) {
    if (max <= 0 || value <= max) return false;
    *error = scene.Locate(key) + ": expected at most " + std::to_string(max) + " (" + name +
             " of " + context->Description() + "), got " + std::to_string(value);
    return true;
  };
  if (limit("camera.width", scene.intrinsics.width, max_size, "GL_MAX_RENDERBUFFER_SIZE") ||
      limit("camera.height", scene.intrinsics.height, max_size, "GL_MAX_RENDERBUFFER_SIZE") ||
      (scene.render.msaa_samples >= 2 &&
       limit("render.msaa_samples", scene.render.msaa_samples, max_samples, "GL_MAX_SAMPLES")))
    return nullptr;
  r->context_ = std::move(context);
  r->renderer_ = Renderer::Create(r->context_.get(), r->mesh_, scene.render, scene.intrinsics.width,
                                  scene.intrinsics.height, error);
  if (!r->renderer_) return nullptr;
  return r;
}

RenderView SceneRenderer::View(int index, const Pose& truth) const {
  const Scene& s = *scene_;
  RenderView v;
  v.width = s.intrinsics.width;
  v.height = s.intrinsics.height;
  v.fx = s.intrinsics.fx;
  v.fy = s.intrinsics.fy;
  v.cx = s.intrinsics.cx;
  v.cy = s.intrinsics.cy;
  v.camera_from_tanker = CameraFromTanker(truth, s.pitch_deg);
  // The UAV flies level: world up is Z_U, the sun is given in the UAV frame.
  const Eigen::Matrix3d c_from_u = CameraFromUav(s.pitch_deg).block<3, 3>(0, 0);
  v.up_camera = c_from_u * Eigen::Vector3d::UnitZ();
  const double az = DegToRad(s.render.sun_azimuth_deg), el = DegToRad(s.render.sun_elevation_deg);
  v.sun_camera = c_from_u * Eigen::Vector3d(std::sin(az) * std::cos(el),
                                            std::cos(az) * std::cos(el), std::sin(el));
  v.noise_seed = DeriveSeed(s.sensor_seed, /*stream=*/1, static_cast<std::uint64_t>(index));
  return v;
}

void SceneRenderer::Render(int index, const Pose& truth, RenderedFrame* out) {
  renderer_->Render(View(index, truth), scene_->beacons, out);
}

}  // namespace mvrp
