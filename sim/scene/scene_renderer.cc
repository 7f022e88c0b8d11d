#include "sim/scene/scene_renderer.h"

#include <algorithm>
#include <cmath>

#include <iostream>
#include <mutex>
#include <set>

#include "render/auto_exposure.h"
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

namespace {

// What the mesh uses and the renderer does not draw, on stderr once per process (a sweep with
// --jobs N creates N renderers of one scene).
void ReportNotDrawn(const Scene& scene, const MeshData& mesh) {
  static std::mutex mutex;
  static std::set<std::string> said;
  std::vector<std::string> lines;
  for (const std::string& u : mesh.unsupported) lines.push_back("not drawn: " + u);
  for (const std::string& w : mesh.warnings) lines.push_back(w);
  if (scene.render.shading == Shading::kLambert) {
    bool maps = false;
    for (const MeshMaterial& m : mesh.materials)
      maps = maps || m.metallic_roughness.texture >= 0 || m.normal.texture >= 0 ||
             m.occlusion.texture >= 0 || m.emissive_map.texture >= 0;
    if (maps)
      lines.push_back(
          "not drawn: the metallic-roughness, normal, occlusion and emissive maps "
          "(render.shading is lambert; render.shading: pbr draws them)");
  }
  const std::lock_guard<std::mutex> lock(mutex);
  for (const std::string& l : lines) {
    const std::string line = scene.Locate("render.mesh") + ": " + scene.render.mesh + ": " + l;
    if (said.insert(line).second) std::cerr << "mvrp: warning: " << line << "\n";
  }
}

}  // namespace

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
  std::map<std::string, MeshData> parts;
  if (scene.boom.enabled)
    for (const char* name : BoomPartNames()) parts[name];
  if (std::string e =
          LoadGltfMesh(scene.render.mesh, &r->mesh_, {float(hc.x()), float(hc.y()), float(hc.z())},
                       scene.boom.enabled ? &parts : nullptr);
      !e.empty()) {
    *error = scene.Locate("render.mesh") + ": " + e;
    return nullptr;
  }
  ReportNotDrawn(scene, r->mesh_);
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
  if (scene.boom.enabled) {
    for (const char* name : BoomPartNames())
      if (parts[name].indices.empty()) {
        *error = scene.Locate("render.mesh") + ": the mesh has no node '" + name +
                 "' (the boom section needs the boom's nodes; see assets/make_tanker.py)";
        return nullptr;
      } else {
        r->boom_parts_.push_back(std::move(parts[name]));
      }
  }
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
                                  r->pinhole_.height, error, r->boom_parts_, remap);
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
  for (const Pose& p : SubframePoses(s, index, truth))
    v.subframe_camera_from_tanker.push_back(CameraFromTanker(p, s.pitch_deg));
  for (const Pose& p : RollingShutterPoses(s, index, truth))
    v.band_camera_from_tanker.push_back(CameraFromTanker(p, s.pitch_deg));
  const double t = index / s.render.frame_rate_hz;
  constexpr double kTwoPi = 6.283185307179586;
  for (const LightSpec& l : s.render.lights) {
    if (l.flash_hz > 0) {  // on for flash_s at the start of every cycle (frame times exact)
      const double cycles = (t - l.phase_s) * l.flash_hz;
      const double into = std::max(0.0, cycles - std::floor(cycles + 1e-9)) / l.flash_hz;
      if (cycles < -1e-9 || into >= l.flash_s) continue;
    }
    v.lights.push_back({l.position, l.color * l.intensity, l.radius_m});
  }
  if (s.boom.enabled) {
    const BoomPose bp =
        BoomPoseAt(s.boom, index, static_cast<int>(s.trajectory.size()), UavFromTanker(truth));
    v.part_tanker_from_rest = BoomTransforms(bp);
    v.beacon_occluded =
        BeaconsBehindBoom(boom_parts_, v.part_tanker_from_rest, v.camera_from_tanker, s.beacons);
  }
  if (!s.render.beacon_faults.empty()) {
    v.beacon_gain.assign(s.beacons.size(), 1.0);
    for (const BeaconFault& f : s.render.beacon_faults)
      if (index >= f.first_frame && index <= f.last_frame)
        v.beacon_gain[f.beacon] =
            f.failed ? 0.0 : 1.0 - f.depth * (0.5 + 0.5 * std::sin(kTwoPi * f.flicker_hz * t));
  }
  return v;
}

namespace {

// The trajectory's rate (per second) at frame `index`, by central differences (one-sided at the
// ends); zero for a single frame.
Eigen::Matrix<double, 6, 1> TrajectoryRate(const Scene& s, int index) {
  const int n = static_cast<int>(s.trajectory.size());
  if (n < 2) return Eigen::Matrix<double, 6, 1>::Zero();
  const int lo = std::clamp(index - 1, 0, n - 1), hi = std::clamp(index + 1, 0, n - 1);
  return (s.trajectory[hi].Vector() - s.trajectory[lo].Vector()) *
         (s.render.frame_rate_hz / std::max(1, hi - lo));
}

}  // namespace

std::vector<Pose> SubframePoses(const Scene& s, int index, const Pose& truth) {
  const MotionBlurOptions& b = s.render.motion_blur;
  std::vector<Pose> poses;
  if (b.exposure_s <= 0 || b.samples <= 1 || s.trajectory.size() < 2) return poses;
  const Eigen::Matrix<double, 6, 1> rate = TrajectoryRate(s, index);
  const int half = (b.samples - 1) / 2;
  for (int j = -half; j <= half; ++j)
    if (j != 0)
      poses.push_back(Pose::FromVector(truth.Vector() + rate * (b.exposure_s * j / b.samples)));
  return poses;
}

std::vector<Pose> RollingShutterPoses(const Scene& s, int index, const Pose& truth) {
  const RollingShutterOptions& o = s.render.rolling_shutter;
  std::vector<Pose> poses;
  if (o.readout_s <= 0) return poses;
  const Eigen::Matrix<double, 6, 1> rate = TrajectoryRate(s, index);
  for (int b = 0; b < o.bands; ++b)
    poses.push_back(
        Pose::FromVector(truth.Vector() + rate * (o.readout_s * ((b + 0.5) / o.bands - 0.5))));
  return poses;
}

void SceneRenderer::Render(int index, const Pose& truth, RenderedFrame* out) {
  const Scene& s = *scene_;
  RenderView v = View(index, truth);
  if (s.render.auto_exposure.enabled) v.exposure_gain = ExposureGain(index, truth);
  renderer_->Render(v, s.beacons, out);
  ++renders_;
  if (s.render.auto_exposure.enabled) metered_[index] = out->metered;
}

// Frame `frame`'s metered level (a frame before `index`): kept, or metered now.
double SceneRenderer::Metered(int frame, const Pose& truth_of_index, int index) {
  const auto it = metered_.find(frame);
  if (it != metered_.end()) return it->second;
  const int n = static_cast<int>(scene_->trajectory.size());
  RenderView v =
      View(frame, frame == index || frame >= n ? truth_of_index : scene_->trajectory[frame]);
  v.meter_only = true;
  renderer_->Render(v, scene_->beacons, &meter_frame_);
  ++renders_;
  return metered_[frame] = meter_frame_.metered;
}

double SceneRenderer::ExposureGain(int index, const Pose& truth) {
  const Scene& s = *scene_;
  const AutoExposureOptions& ae = s.render.auto_exposure;
  const double dt = 1.0 / s.render.frame_rate_hz, exposure = s.render.sensor.exposure;
  const int start = std::max(0, index - AutoExposureWindow(ae, dt));
  metered_.erase(metered_.begin(), metered_.lower_bound(start));  // bounded: the window's
  double gain = start == 0 ? 1.0 : SettledExposureGain(ae, exposure, Metered(start, truth, index));
  for (int f = start; f < index; ++f)
    gain = NextExposureGain(ae, exposure, gain, Metered(f, truth, index), dt);
  return gain;
}

}  // namespace mvrp
