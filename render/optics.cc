#include "render/optics.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mvrp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSunRadiusDeg = 0.267;

// Lens-flare ghosts: position gain g along c + g (s - c), radius in pixels at fx = 500, tint.
struct Ghost {
  double gain, radius_px;
  float tint[3];
};
constexpr Ghost kGhosts[] = {{-0.8, 18, {0.6f, 0.8f, 1.0f}},
                             {-0.4, 8, {1.0f, 0.7f, 0.4f}},
                             {0.25, 5, {0.7f, 1.0f, 0.6f}},
                             {0.6, 12, {1.0f, 0.9f, 0.6f}},
                             {1.4, 25, {0.5f, 0.6f, 1.0f}}};

}  // namespace

void AddGlare(const GlareOptions& o, const PinholeView& k, const Eigen::Vector3d& sun_camera,
              const cv::Mat& depth, cv::Mat* linear) {
  if (o.veil <= 0 && o.sun_radiance <= 0 && o.flare <= 0) return;
  const int W = linear->cols, H = linear->rows;
  const Eigen::Vector3d s = sun_camera.normalized();
  if (s.z() > 0) {  // hidden behind the mesh?
    const long u = std::lround(k.fx * s.x() / s.z() + k.cx),
               v = std::lround(k.fy * s.y() / s.z() + k.cy);
    if (u >= 0 && u < depth.cols && v >= 0 && v < depth.rows && depth.at<float>(v, u) > 0) return;
  }
  const double h2 = o.halo_deg * o.halo_deg;
  const double pixel_deg = 180.0 / kPi / std::max(k.fx, 1e-9);
  const bool sun_in_front = s.z() > 0;
  for (int v = 0; v < H; ++v) {
    float* p = linear->ptr<float>(v);
    const double y = (v - k.cy) / k.fy;
    for (int u = 0; u < W; ++u) {
      const double x = (u - k.cx) / k.fx;
      const double cos_t = (x * s.x() + y * s.y() + s.z()) / std::sqrt(x * x + y * y + 1.0);
      const double t = std::acos(std::clamp(cos_t, -1.0, 1.0)) * 180.0 / kPi;
      double add = o.veil * h2 / (t * t + h2);
      if (sun_in_front && o.sun_radiance > 0)
        add += o.sun_radiance * std::clamp((kSunRadiusDeg - t) / pixel_deg + 0.5, 0.0, 1.0);
      const float a = static_cast<float>(add);
      p[3 * u] += a;
      p[3 * u + 1] += 0.97f * a;
      p[3 * u + 2] += 0.90f * a;
    }
  }
  if (o.flare <= 0 || !sun_in_front) return;
  // The sun's image and how far outside the field it is (ghosts fade over 10 degrees).
  const double su = k.fx * s.x() / s.z() + k.cx, sv = k.fy * s.y() / s.z() + k.cy;
  const double half_field = std::atan(std::max(0.5 * W / k.fx, 0.5 * H / k.fy)) * 180.0 / kPi;
  const double off_axis = std::acos(std::clamp(s.z(), -1.0, 1.0)) * 180.0 / kPi;
  const double fade = std::clamp(1.0 - (off_axis - half_field) / 10.0, 0.0, 1.0);
  if (fade <= 0) return;
  const double scale = k.fx / 500.0;
  for (const Ghost& g : kGhosts) {
    const double gu = k.cx + g.gain * (su - k.cx), gv = k.cy + g.gain * (sv - k.cy);
    const double r = g.radius_px * scale;
    const int u0 = std::max(0, static_cast<int>(std::floor(gu - r - 2)));
    const int u1 = std::min(W - 1, static_cast<int>(std::ceil(gu + r + 2)));
    const int v0 = std::max(0, static_cast<int>(std::floor(gv - r - 2)));
    const int v1 = std::min(H - 1, static_cast<int>(std::ceil(gv + r + 2)));
    for (int v = v0; v <= v1; ++v) {
      float* p = linear->ptr<float>(v);
      for (int u = u0; u <= u1; ++u) {
        const double d = std::hypot(u - gu, v - gv);
        const double w = std::clamp((r - d) / 2.0 + 0.5, 0.0, 1.0);  // 2 px soft rim
        if (w <= 0) continue;
        const double a = o.flare * fade * w;
        for (int c = 0; c < 3; ++c) p[3 * u + c] += static_cast<float>(a * g.tint[c]);
      }
    }
  }
}

void ApplyVignetting(const VignettingOptions& o, const PinholeView& k, cv::Mat* map,
                     cv::Mat* linear) {
  if (o.strength <= 0) return;
  const int W = linear->cols, H = linear->rows;
  if (map->rows != H || map->cols != W || map->type() != CV_32FC1) {
    map->create(H, W, CV_32FC1);
    for (int v = 0; v < H; ++v) {
      float* m = map->ptr<float>(v);
      const double y = (v - k.cy) / k.fy;
      for (int u = 0; u < W; ++u) {
        const double x = (u - k.cx) / k.fx;
        const double c2 = 1.0 / (1.0 + x * x + y * y);  // cos^2 of the field angle
        m[u] = static_cast<float>(1.0 - o.strength + o.strength * c2 * c2);
      }
    }
  }
  for (int v = 0; v < H; ++v) {
    float* p = linear->ptr<float>(v);
    const float* m = map->ptr<float>(v);
    for (int u = 0; u < W; ++u)
      for (int c = 0; c < 3; ++c) p[3 * u + c] *= m[u];
  }
}

void Bloom(const BloomOptions& o, double gain, cv::Mat* linear, cv::Mat* scratch) {
  if (o.spill <= 0 || !(gain > 0)) return;
  const float well = static_cast<float>(o.full_well / gain);
  const float spill = static_cast<float>(o.spill);
  scratch->create(linear->size(), CV_32FC3);
  bool any = false;
  for (int v = 0; v < linear->rows; ++v) {
    float* p = linear->ptr<float>(v);
    float* e = scratch->ptr<float>(v);
    for (int i = 0; i < 3 * linear->cols; ++i) {
      const float x = std::max(p[i] - well, 0.f) * spill;
      e[i] = x;
      p[i] -= x;
      any = any || x > 0;
    }
  }
  if (!any) return;
  const auto ksize = [](double sigma) {
    return sigma > 0 ? 2 * static_cast<int>(std::ceil(3 * sigma)) + 1 : 1;
  };
  cv::GaussianBlur(*scratch, *scratch, cv::Size(ksize(o.sigma_px), ksize(o.streak_px)),
                   std::max(o.sigma_px, 1e-3), std::max(o.streak_px, 1e-3), cv::BORDER_REFLECT);
  *linear += *scratch;
}

}  // namespace mvrp
