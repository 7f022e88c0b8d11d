#include "sim/scene_renderer.h"

#include "render/gltf_loader.h"

#include <algorithm>
#include <cmath>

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

std::string LensFor(const Intrinsics& K, Intrinsics* pinhole, LensRemap* remap) {
  *pinhole = K;
  pinhole->distortion = Distortion();
  *remap = LensRemap();
  if (K.distortion.IsZero()) return "";
  // The undistorted extent of the image's outline (pixel edges), every half pixel.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  const auto extend = [&](double u, double v) {
    Eigen::Vector2d xy;
    if (!NormalizedFromPixel(K, Eigen::Vector2d(u, v), &xy)) return false;
    x0 = std::min(x0, xy.x());
    x1 = std::max(x1, xy.x());
    y0 = std::min(y0, xy.y());
    y1 = std::max(y1, xy.y());
    return true;
  };
  for (double u = -0.5; u <= K.width - 0.5; u += 0.5)
    if (!extend(u, -0.5) || !extend(u, K.height - 0.5)) return "the lens cannot be undistorted";
  for (double v = -0.5; v <= K.height - 0.5; v += 0.5)
    if (!extend(-0.5, v) || !extend(K.width - 0.5, v)) return "the lens cannot be undistorted";
  extend(K.cx, K.cy);
  constexpr double kMarginPx = 4;  // bilinear footprint and a beacon's blur at the edge
  const double w = K.fx * (x1 - x0) + 2 * kMarginPx, h = K.fy * (y1 - y0) + 2 * kMarginPx;
  if (!(w <= 16384 && h <= 16384))
    return "the lens needs a " + std::to_string(static_cast<long>(w)) + "x" +
           std::to_string(static_cast<long>(h)) +
           " pinhole image to cover its field of view, more than the GL's 16384";
  pinhole->width = static_cast<int>(std::ceil(w));
  pinhole->height = static_cast<int>(std::ceil(h));
  // Pixel edge -0.5 of the pinhole image at x0 - margin.
  pinhole->cx = kMarginPx - 0.5 - K.fx * x0;
  pinhole->cy = kMarginPx - 0.5 - K.fy * y0;
  remap->width = K.width;
  remap->height = K.height;
  remap->map_x.create(K.height, K.width, CV_32FC1);
  remap->map_y.create(K.height, K.width, CV_32FC1);
  for (int r = 0; r < K.height; ++r)
    for (int c = 0; c < K.width; ++c) {
      Eigen::Vector2d xy;
      if (!NormalizedFromPixel(K, Eigen::Vector2d(c, r), &xy))
        return "the lens cannot be undistorted at pixel (" + std::to_string(c) + ", " +
               std::to_string(r) + ")";
      remap->map_x.at<float>(r, c) = static_cast<float>(pinhole->fx * xy.x() + pinhole->cx);
      remap->map_y.at<float>(r, c) = static_cast<float>(pinhole->fy * xy.y() + pinhole->cy);
    }
  return "";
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
  LensRemap remap;
  if (std::string e = LensFor(scene.intrinsics, &r->pinhole_, &remap); !e.empty()) {
    *error = scene.Locate("camera.k1") + ": camera: " + e;
    return nullptr;
  }
  if (limit("camera.k1", r->pinhole_.width, max_size, "GL_MAX_RENDERBUFFER_SIZE") ||
      limit("camera.k1", r->pinhole_.height, max_size, "GL_MAX_RENDERBUFFER_SIZE"))
    return nullptr;
  r->context_ = std::move(context);
  r->renderer_ = Renderer::Create(r->context_.get(), r->mesh_, scene.render, r->pinhole_.width,
                                  r->pinhole_.height, error, remap);
  if (!r->renderer_) return nullptr;
  return r;
}

RenderView SceneRenderer::View(int index, const Pose& truth) const {
  const Scene& s = *scene_;
  RenderView v;
  v.width = pinhole_.width;
  v.height = pinhole_.height;
  v.fx = pinhole_.fx;
  v.fy = pinhole_.fy;
  v.cx = pinhole_.cx;
  v.cy = pinhole_.cy;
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
