#include "sim/scene/frame_cost.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "util/format.h"

namespace mvrp {
namespace {

// The pinhole image the GL draws for the scene's lens: the bounding box of the image border's
// undistorted rays at the scene's focal lengths (sim/scene/scene_renderer.h LensFor), estimated
// from the border alone.
long GlPixels(const Intrinsics& k) {
  const long out = static_cast<long>(k.width) * k.height;
  if (k.distortion.IsZero()) return out;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  bool any = false;
  const int n = 64;
  for (int i = 0; i <= n; ++i)
    for (int side = 0; side < 4; ++side) {
      const double t = static_cast<double>(i) / n;
      const double u = side < 2 ? t * (k.width - 1) : (side == 2 ? 0 : k.width - 1);
      const double v = side < 2 ? (side == 0 ? 0 : k.height - 1) : t * (k.height - 1);
      Eigen::Vector2d xy;
      if (!NormalizedFromPixel(k, Eigen::Vector2d(u, v), &xy)) continue;
      const double px = k.fx * xy.x(), py = k.fy * xy.y();
      x0 = any ? std::min(x0, px) : px;
      x1 = any ? std::max(x1, px) : px;
      y0 = any ? std::min(y0, py) : py;
      y1 = any ? std::max(y1, py) : py;
      any = true;
    }
  if (!any) return out;
  return std::max(out, static_cast<long>((x1 - x0 + 8) * (y1 - y0 + 8)));
}

double MemTotalBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (in >> key) {
    if (key == "MemTotal:") {
      in >> kb;
      return kb * 1024;
    }
    std::getline(in, key);
  }
  return 0;
}

std::string Gb(double bytes) { return Format("%.1f GB", bytes / 1e9); }

}  // namespace

FrameCost EstimateFrameCost(const Scene& s) {
  FrameCost c;
  const Intrinsics& k = s.intrinsics;
  const double out = static_cast<double>(k.width) * k.height;
  c.gl_pixels = GlPixels(k);
  const double gl = static_cast<double>(c.gl_pixels);
  const RenderOptions& r = s.render;
  const int samples = std::max(1, r.msaa_samples);
  // Memory (measured): 166 MB of code, mesh and driver; per GL pixel 46 bytes (the colour and depth
  // buffers, the float read-back) and, with MSAA (2 or 4: llvmpipe allocates 4 samples for either),
  // 80 more (4 samples of RGBA32F colour and depth); per output pixel 36 (the linear image, the
  // sensor's levels and noise, RGB, depth, V channel); with a lens 24 more per output pixel (the
  // maps, the resampled image and depth) and 16 per GL pixel (the pinhole image kept beside them).
  const bool lens = !k.distortion.IsZero();
  const bool msaa = r.msaa_samples >= 2;
  c.bytes = 166e6 + gl * (46.0 + (msaa ? 80 : 0)) + out * 36 + (lens ? out * 24 + gl * 16 : 0);
  // Time: about 0.15 us per output pixel for the sensor and the detectors' V channel, 0.02 us per
  // GL sample for each whole image drawn (motion blur draws one a sub-frame); the rolling shutter
  // draws its bands (together one image) with about 1.4 ms of set-up each; bloom, where the image
  // saturates, convolves with its kernel (2 ceil(3 sigma) + 1 taps a direction, 3 channels, about
  // 1 ns a tap).
  const int images = r.motion_blur.exposure_s > 0 && r.motion_blur.samples > 1 && r.motion_blur.hull
                         ? r.motion_blur.samples
                         : 1;
  const int bands = r.rolling_shutter.readout_s > 0 ? r.rolling_shutter.bands : 0;
  c.seconds = out * 1.5e-7 + images * gl * samples * 2e-8 + bands * 1.4e-3;
  if (r.bloom.spill > 0) {
    const auto taps = [](double sigma) { return sigma > 0 ? 2 * std::ceil(3 * sigma) + 1 : 1; };
    c.seconds += out * 3 * (taps(r.bloom.sigma_px) + taps(r.bloom.streak_px)) * 1e-9;
  }
  return c;
}

std::string FrameCostWarning(const Scene& s) {
  const FrameCost c = EstimateFrameCost(s);
  if (c.bytes < 4e9 && c.seconds < 5) return "";
  return Format(
      "%dx%d frames need about %s of memory and about %.0f s each (docs/scenes.md, "
      "What a frame costs)",
      s.intrinsics.width, s.intrinsics.height, Gb(c.bytes).c_str(), c.seconds);
}

std::string CheckFrameCostFits(const Scene& s) {
  const FrameCost c = EstimateFrameCost(s);
  const double total = MemTotalBytes();
  if (total <= 0 || c.bytes <= 0.9 * total) return "";
  return s.Locate("camera.width") +
         Format(
             ": camera: %dx%d frames (msaa_samples %d) need about %s of memory, more than this "
             "machine's %s (docs/scenes.md, What a frame costs): expected a smaller image",
             s.intrinsics.width, s.intrinsics.height, s.render.msaa_samples, Gb(c.bytes).c_str(),
             Gb(total).c_str());
}

}  // namespace mvrp
