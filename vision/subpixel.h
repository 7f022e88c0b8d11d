// Sub-pixel refinement of feature points (not in the paper; registered as `<name>+subpix` for every
// base detector, vision/detector.h).
//
// A beacon is a bright, roughly symmetric blob, so its centre is the intensity-weighted centroid of
// the V image around the detected pixel once the local background is subtracted:
//   b = median of the window's perimeter pixels,  w(u,v) = max(0, V(u,v) − b),
//   p = Σ w·(u,v) / Σ w   over the (2·radius+1)² window (clipped to the image),
// repeated with the window re-centred on round(p) up to `iterations` times. The refined point is
// kept only when the bright spot lies inside the final window, i.e. the perimeter holds at most
// max_rim_fraction of Σ w, and it moved at most max_shift px from the detection; otherwise (a dark
// corner, an edge, a corner of a large bright region, whose weight runs out of the window) the
// detection is kept as it is. radius = 4 covers a beacon of radius up to ~3.5 px; max_shift = 3
// lets a detection on the rim of a small flat disc (SUSAN's, vision/susan.h) move to its centre.
#pragma once

#include "util/options.h"

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector.h"

namespace mvrp {

struct SubpixelOptions {
  int radius = 4;                 // window half-size, px
  int iterations = 3;             // re-centring passes
  double max_shift = 3.0;         // px; a larger move keeps the detection unrefined
  double max_rim_fraction = 0.1;  // of the weight on the window's perimeter, else unrefined

  std::string Check() const;
  template <class V>
  void Visit(V&& v) {
    v("radius", radius, Closed(1, 15), "window half-size, px");
    v("iterations", iterations, Closed(1, 10), "re-centring passes");
    v("max_shift", max_shift, Closed(0, 100), "px; a larger move keeps the detection unrefined");
    v("max_rim_fraction", max_rim_fraction, Closed(0, 1),
      "of the weight on the window's perimeter, else unrefined");
  }
};

// Refines every point of *points in place (responses unchanged).
void RefineSubpixel(const cv::Mat& v, const SubpixelOptions& options,
                    std::vector<FeaturePoint>* points);

// A base detector followed by RefineSubpixel. Its parameters are the base's plus the subpixel
// options with the prefix "subpix_" (subpix_radius, subpix_iterations, subpix_max_shift,
// subpix_max_rim_fraction).
class SubpixelDetector : public Detector {
 public:
  SubpixelDetector(std::unique_ptr<Detector> base, const SubpixelOptions& options);
  const std::string& name() const override { return name_; }
  void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) override;
  DetectorParams Params() const override;
  Detector* base() override { return base_.get(); }
  void Refine(const cv::Mat& v, std::vector<FeaturePoint>* points) override;

 private:
  std::unique_ptr<Detector> base_;
  SubpixelOptions options_;
  std::string name_;
};

}  // namespace mvrp
