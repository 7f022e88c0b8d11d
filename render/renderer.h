// Off-screen renderer of the tanker scene: sky gradient, the shaded tanker mesh, the beacon lights,
// and a sensor model, into an 8-bit RGB image plus linear depth.
//
// Geometry: the GL projection is built from the pinhole intrinsics so that a point whose OpenCV
// pixel coordinates are (u, v) (integer = pixel centre, origin top-left, v down; see
// estimator/imaging_model.h) is drawn exactly there: window x = u + 0.5, window y = H - (v + 0.5).
// No half-pixel shift, no flip in the output (top row first).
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
};

struct RenderedFrame {
  cv::Mat rgb;                             // CV_8UC3, R G B, top row first
  cv::Mat depth;                           // CV_32FC1, camera z in metres, 0 where only sky is seen
  std::vector<Eigen::Vector2d> beacon_uv;  // exact projection of each beacon centre (pinhole image)
  std::vector<double> beacon_depth;        // camera z of each beacon centre
  std::vector<bool> beacon_visible;        // drawn (see the header comment)
};

class Renderer {
 public:
  // The context must be current and stay alive as long as the renderer. nullptr and *error on
  // failure (bad options, shader or framebuffer errors). width x height is the GL image (the view's
  // pinhole camera); with a lens remap the output image is remap's size, resampled from it in
  // linear radiance before the sensor model (depth by nearest sample), and beacon_uv stays in the
  // pinhole image.
  static std::unique_ptr<Renderer> Create(GlContext* context, const MeshData& mesh,
                                          const RenderOptions& options, int width, int height,
                                          std::string* error, const LensRemap& remap = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one frame of the given size (the one passed to Create). `beacons` in the tanker frame.
  // Reuses out's buffers when their size matches.
  void Render(const RenderView& view, const std::vector<Eigen::Vector3d>& beacons,
              RenderedFrame* out);

 private:
  struct Gpu;
  Renderer(GlContext* context, const RenderOptions& options, int width, int height);
  GlContext* context_;
  RenderOptions options_;
  int width_, height_;
  std::unique_ptr<Gpu> gpu_;
  std::vector<float> color_buf_, depth_buf_;
  LensRemap remap_, remap_bottom_up_;  // empty without a lens; the second for GL's row order
  cv::Mat remapped_, pinhole_depth_;
};

// Linear depth from a GL depth-buffer value d in [0, 1] for near/far planes (0 for d = 1).
double LinearDepth(double d, double near_m, double far_m);

}  // namespace mvrp
