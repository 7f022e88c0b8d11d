// Synthetic V images for the detector tests: anti-aliased (supersampled) discs and rectangles,
// flat images, straight edges and a small paper-like scene. Header-only, test code.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace mvrp::testing {

// Coverage of pixel (x, y) (centre at integer coordinates) by `inside`, ss×ss samples.
template <class Inside>
double Coverage(int x, int y, int ss, Inside inside) {
  int hits = 0;
  for (int j = 0; j < ss; ++j)
    for (int i = 0; i < ss; ++i) hits += inside(x - 0.5 + (i + 0.5) / ss, y - 0.5 + (j + 0.5) / ss);
  return static_cast<double>(hits) / (ss * ss);
}

inline uchar Clamp8(double v) { return cv::saturate_cast<uchar>(std::lround(v)); }

// A bright disc of `radius` px centred at (cx, cy) on a flat background, 16×16 supersampled.
// psf_sigma > 0 blurs it with a Gaussian (a camera's point spread), as the rendered beacons are.
inline cv::Mat Disc(int cols, int rows, double cx, double cy, double radius, double bg = 40,
                    double fg = 255, double psf_sigma = 0) {
  cv::Mat f(rows, cols, CV_64FC1, cv::Scalar(bg));
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      if (std::hypot(x - cx, y - cy) > radius + 1.5) continue;
      const double c = Coverage(x, y, 16, [&](double u, double v) {
        return (u - cx) * (u - cx) + (v - cy) * (v - cy) <= radius * radius;
      });
      f.at<double>(y, x) = bg + c * (fg - bg);
    }
  if (psf_sigma > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), psf_sigma);
  cv::Mat out;
  f.convertTo(out, CV_8UC1);
  return out;
}

// A Gaussian blob exp(−r²/2σ²) of the given peak on a background (a rendered beacon).
inline void AddBlob(cv::Mat* img, double cx, double cy, double sigma, double peak) {
  for (int y = 0; y < img->rows; ++y)
    for (int x = 0; x < img->cols; ++x) {
      const double r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (r2 > 25 * sigma * sigma) continue;
      uchar& p = img->at<uchar>(y, x);
      const double a = std::exp(-r2 / (2 * sigma * sigma));
      p = Clamp8(p + a * (peak - p));
    }
}

// A beacon light as rendered: an emitting disc of `radius` px centred at (cx, cy) (16×16
// supersampled coverage), blurred by a Gaussian PSF of psf_sigma px, `amplitude` DN at full
// coverage, added to *img and clipped at 255 (the core saturates when the sum exceeds it).
inline void AddLight(cv::Mat* img, double cx, double cy, double radius, double psf_sigma,
                     double amplitude) {
  cv::Mat light(img->rows, img->cols, CV_64FC1, cv::Scalar(0));
  for (int y = 0; y < img->rows; ++y)
    for (int x = 0; x < img->cols; ++x) {
      if (std::hypot(x - cx, y - cy) > radius + 1.5) continue;
      light.at<double>(y, x) = Coverage(x, y, 16, [&](double u, double v) {
        return (u - cx) * (u - cx) + (v - cy) * (v - cy) <= radius * radius;
      });
    }
  if (psf_sigma > 0) cv::GaussianBlur(light, light, cv::Size(0, 0), psf_sigma);
  for (int y = 0; y < img->rows; ++y)
    for (int x = 0; x < img->cols; ++x) {
      uchar& p = img->at<uchar>(y, x);
      p = Clamp8(p + amplitude * light.at<double>(y, x));
    }
}

// An axis-aligned bright rectangle [x0, x1] × [y0, y1] (continuous coordinates), anti-aliased.
inline cv::Mat Rectangle(int cols, int rows, double x0, double y0, double x1, double y1,
                         double bg = 40, double fg = 200) {
  cv::Mat out(rows, cols, CV_8UC1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const double c = Coverage(
          x, y, 8, [&](double u, double v) { return u >= x0 && u <= x1 && v >= y0 && v <= y1; });
      out.at<uchar>(y, x) = Clamp8(bg + c * (fg - bg));
    }
  return out;
}

// A bright triangle with vertices a, b, c (anti-aliased).
inline cv::Mat Triangle(int cols, int rows, cv::Point2d a, cv::Point2d b, cv::Point2d c,
                        double bg = 40, double fg = 200) {
  auto side = [](cv::Point2d p, cv::Point2d q, double u, double v) {
    return (q.x - p.x) * (v - p.y) - (q.y - p.y) * (u - p.x);
  };
  cv::Mat out(rows, cols, CV_8UC1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const double cov = Coverage(x, y, 8, [&](double u, double v) {
        const double s1 = side(a, b, u, v), s2 = side(b, c, u, v), s3 = side(c, a, u, v);
        return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
      });
      out.at<uchar>(y, x) = Clamp8(bg + cov * (fg - bg));
    }
  return out;
}

// A straight step edge: columns x < edge_x are dark, the others bright (pixel-aligned when
// edge_x is an integer minus 0.5; anti-aliased otherwise). angle_deg tilts it about the centre.
inline cv::Mat Edge(int cols, int rows, double edge_x, double angle_deg = 0, double dark = 40,
                    double bright = 200) {
  const double a = angle_deg * CV_PI / 180, cx = edge_x, cy = rows / 2.0;
  cv::Mat out(rows, cols, CV_8UC1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const double c = Coverage(x, y, 8, [&](double u, double v) {
        return (u - cx) * std::cos(a) + (v - cy) * std::sin(a) >= 0;
      });
      out.at<uchar>(y, x) = Clamp8(dark + c * (bright - dark));
    }
  return out;
}

}  // namespace mvrp::testing
