// Off-screen renderer of the tanker scene: sky gradient, the shaded tanker mesh, the beacon lights,
// and a sensor model, into an 8-bit RGB image plus linear depth.
//
// Geometry: the GL projection is built from the pinhole intrinsics so that a point is drawn exactly
// at its pixel coordinates (estimator/imaging_model.h's convention): no half-pixel shift, no flip
// in the output (top row first). The equations are render/gl_math.h's.
//
// Beacons: each light is an emitting disc of radius r metres facing the camera, blurred by the
// optics (a Gaussian of psf_sigma_px), i.e. intensity(d) = I * 0.5 * erfc((d - R) / (sqrt(2) s))
// with R = f r / depth pixels and d the distance to the exact projection of its centre. It is
// drawn additively on top of the hull. A light is seen whole or not at all: it is visible when it
// is in front of the camera, inside the image and the mesh at its centre pixel is not nearer than
// its depth minus kOcclusionToleranceM (beacons sit a few centimetres proud of the skin, so
// grazing views must not hide them). The renderer reports that visibility as truth.
//
// Radiometry: linear RGB in float buffers; the sensor applies exposure (gain), gamma, Gaussian read
// noise (8-bit DN, seeded per frame by the caller) and quantisation on the CPU, deterministically.
//
// Passes, in order (Render calls them by name): sky, mesh (haze in its shader, render/haze.h),
// depth, beacon truth, lights (beacons and distractors), colour read-back into the linear image;
// for motion blur the sky, mesh and lights passes repeat for each extra sub-frame pose and the
// linear images are averaged (or, with motion_blur.hull off, only the lights are drawn at every
// sub-frame pose, each with weight 1 / samples, on the centre pose's hull: cheaper, and exact for
// the lights). A rolling shutter redraws the mesh, parts and lights band by band of rows
// (scissored), each band at its own pose, over the sky; truth and depth stay the centre pose's.
// Then the linear-radiance stage (render/optics.h: glare, vignetting; a lens remap belongs at its
// end), and the sensor (gain incl. auto-exposure, blooming (render/optics.h), gamma, noise,
// quantisation) and JPEG (render/jpeg.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/gl_context.h"
#include "render/lens_remap.h"
#include "render/mesh.h"
#include "render/render_options.h"

namespace mvrp {

constexpr double kOcclusionToleranceM = 0.25;

// A light that is not a beacon (navigation and anti-collision lights: distractors). Drawn like a
// beacon, hidden like one by the mesh; it is in no truth.
struct RenderLight {
  Eigen::Vector3d position_tanker = Eigen::Vector3d::Zero();
  Eigen::Vector3d radiance{1, 1, 1};  // colour times intensity, as BeaconLightOptions
  double radius_m = 0.15;
};

// What the camera is and where it looks, as plain numbers (the renderer decides no pose).
struct RenderView {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // OpenCV pixel convention
  Eigen::Matrix4d camera_from_tanker =
      Eigen::Matrix4d::Identity();                        // camera: x right, y down, z forward
  Eigen::Vector3d up_camera = -Eigen::Vector3d::UnitY();  // world up, camera frame (sky)
  Eigen::Vector3d sun_camera =
      -Eigen::Vector3d::UnitY();  // unit vector toward the sun, camera frame
  std::uint64_t noise_seed = 0;
  // Motion blur: further sub-frame poses over the exposure; the frame is the mean of the centre
  // pose's image and theirs (equal weights, linear radiance). Truth and depth are the centre's.
  std::vector<Eigen::Matrix4d> subframe_camera_from_tanker;
  std::vector<double> beacon_gain;  // radiance scale per beacon (0 = failed); empty = all 1
  std::vector<RenderLight> lights;  // distractor lights lit in this frame
  double exposure_gain = 1.0;       // auto-exposure's gain on top of sensor.exposure
  // Only meter (RenderedFrame::metered, depth and beacon truth): the linear image is drawn, the
  // sensor pass (gain, bloom, noise, JPEG) is skipped and `rgb` left as it was.
  bool meter_only = false;
  // Movable parts (the boom, see Create): tanker_from_rest of each part, in Create's order; empty
  // = the rest pose. Which beacons they hide is the caller's geometric truth, beacon_occluded
  // (empty = none): the beacon truth's depth test sees the tanker alone, the parts are drawn after.
  std::vector<Eigen::Matrix4d> part_tanker_from_rest;
  std::vector<bool> beacon_occluded;
  // Rolling shutter: camera_from_tanker of each band of rows, top band first (the rows of band b
  // are [b H / n, (b + 1) H / n)); empty = global shutter. Replaces motion blur's sub-frames.
  std::vector<Eigen::Matrix4d> band_camera_from_tanker;
};

struct RenderedFrame {
  cv::Mat rgb;                             // CV_8UC3, R G B, top row first
  cv::Mat depth;                           // CV_32FC1, camera z in metres, 0 where only sky is seen
  std::vector<Eigen::Vector2d> beacon_uv;  // exact projection of each beacon centre (pinhole image)
  std::vector<double> beacon_depth;        // camera z of each beacon centre
  std::vector<bool> beacon_visible;        // drawn (see the header comment; a failed one is not)
  double metered = 0;  // mean linear level of the image before the gain (auto-exposure's input)
  double exposure_gain = 1;  // the auto-exposure gain it was drawn with (RenderView's)
};

class Renderer {
 public:
  // The context must be current and stay alive as long as the renderer. nullptr and *error on
  // failure (bad options, shader or framebuffer errors). width x height is the GL image (the view's
  // pinhole camera). `parts`: meshes drawn with their own transform
  // (RenderView::part_tanker_from_rest). With a lens `remap` the output image is the remap's size,
  // resampled from the pinhole image at the end of the linear-radiance stage, before the sensor
  // (depth by nearest sample); beacon_uv stays in the pinhole image.
  static std::unique_ptr<Renderer> Create(GlContext* context, const MeshData& mesh,
                                          const RenderOptions& options, int width, int height,
                                          std::string* error,
                                          const std::vector<MeshData>& parts = {},
                                          const LensRemap& remap = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one frame of the given size (the one passed to Create). `beacons` in the tanker frame.
  // Reuses out's buffers when their size matches.
  void Render(const RenderView& view, const std::vector<Eigen::Vector3d>& beacons,
              RenderedFrame* out);

 private:
  struct Gpu;
  // The GL side's view of a frame (render/gl_math.h, GLM): its projection, poses and unit vectors,
  // converted once from the RenderView at the entry of Render.
  struct GlPose;
  struct GlView;
  Renderer(GlContext* context, const RenderOptions& options, int width, int height);
  GlContext* context_;
  RenderOptions options_;
  int width_, height_;
  // The passes of Render, in order.
  void SkyPass(const RenderView& view, const GlView& gl_view);
  void MeshPass(const GlView& gl_view, const GlPose& pose);
  void PartsPass(const GlView& gl_view, const GlPose& pose);
  void DepthPass(RenderedFrame* out);
  void BeaconTruthPass(const RenderView& view, const std::vector<Eigen::Vector3d>& beacons,
                       RenderedFrame* out);
  void LightsPass(const RenderView& view, const Eigen::Matrix4d& camera_from_tanker,
                  const std::vector<Eigen::Vector3d>& beacons, const RenderedFrame& out,
                  double weight);
  void RollingShutterPass(const RenderView& view, const GlView& gl_view,
                          const std::vector<Eigen::Vector3d>& beacons, const RenderedFrame& out);
  void ReadColorPass(bool accumulate);
  void LinearStagePass(const RenderView& view, const cv::Mat& depth);
  void SensorPass(const RenderView& view, RenderedFrame* out);

  std::unique_ptr<Gpu> gpu_;
  std::vector<float> color_buf_, depth_buf_;
  cv::Mat linear_;              // CV_32FC3 linear RGB, top row first
  LensRemap remap_;             // empty without a lens
  cv::Mat remapped_;            // reused by the lens remap
  cv::Mat vignette_, scratch_;  // reused buffers of the linear stage
  std::vector<bool> light_visible_;
  std::vector<uchar> jpeg_buf_;
  std::vector<double> levels_, noise_;  // the sensor's curve and noise, per sample
};

// Linear depth from a GL depth-buffer value d in [0, 1] for near/far planes (0 for d = 1).
double LinearDepth(double d, double near_m, double far_m);

}  // namespace mvrp
