// Points from outside the harness (issue 14): an external detector's CSV read per frame, the
// visibility column of a rendered truth.csv, and the estimator run on them as the sweep runs a
// built-in detector (same chain, same rows), so its frames.csv, summary and plots compare directly.
//
// Points CSV: `frame,u,v[,score]`, one extracted point per line, pixels in OpenCV's convention
// (integer = pixel centre); an optional header line starting with `frame`; blank lines and lines
// starting with `#` are skipped. A frame without lines has no points (the detector found none).
// Within a frame the points keep the file's order.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "sim/pipeline/frame_source.h"

namespace mvrp {

struct ExternalPoint {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double score = 0;  // the detector's own (0 when the column is absent)
  // Per-axis standard deviations, px (sigma_u, sigma_v columns; 0 when absent: the detector's
  // sigma_px for every point).
  double sigma_u = 0, sigma_v = 0;
};

// Reads a points CSV for a scene of n_frames frames into points[frame]: frame,u,v[,score]
// [,sigma_u,sigma_v] (3, 4 or 6 columns, or as a header names them; frame,u,v,sigma_u,sigma_v
// with a header). "" on success, else
// "FILE:LINE:COL: KEY: expected ..., got ..." (frames outside 0..n_frames-1 are errors).
// Lines may end in LF, CRLF or CR; a UTF-8 byte-order mark is skipped. At most
// kMaxExternalPointsPerFrame points a frame and kMaxExternalPoints in all. *has_score (when given)
// says whether any row had a score column.
std::string ReadPointsCsv(const std::string& path, int n_frames,
                          std::map<int, std::vector<ExternalPoint>>* points,
                          bool* has_score = nullptr);
constexpr int kMaxExternalPointsPerFrame = 100000;
constexpr long kMaxExternalPoints = 4L << 20;  // 4,194,304 rows: about 170 MB held
// The longest detector name `mvrp estimate --detector` takes (it names the TUM files).
constexpr size_t kMaxDetectorNameBytes = 100;

// Reads the `visible` column of a truth.csv that `mvrp render --all` wrote: visible[frame][beacon]
// for each frame it lists, every one with exactly one row for each of the n_beacons beacons. Rows
// of frames beyond 0..n_frames-1 (a whole render's truth.csv for a shorter run) are checked but
// not kept, so memory stays within the run's frames. "" or a located error.
using Visibility = std::map<int, std::vector<bool>>;
std::string ReadVisibilityCsv(const std::string& path, int n_beacons, int n_frames,
                              Visibility* visible);
// "" when `visible` lists every frame of `frames`, else "PATH: no rows for frame N".
std::string CheckVisibilityCovers(const std::string& path, const Visibility& visible,
                                  const std::vector<int>& frames);

// An external detector's points along the scene's trajectory (sim/pipeline/frame_source.h): each
// frame of `frames` (all when empty) with the truth of the scene's trajectory (the given
// visibility, else "visible" = in view), its points scored at least `min_score`.
class PointsSource : public FrameSource {
 public:
  // The scene, points and visibility must outlive the source.
  PointsSource(const Scene& scene, const std::vector<int>& frames,
               const std::map<int, std::vector<ExternalPoint>>& points, const Visibility& visible,
               double min_score, std::string description);
  bool Next(SourceFrame* frame, std::string* error) override;
  int Count() const override { return static_cast<int>(frames_.size()); }
  bool HasTruth() const override { return true; }
  bool RenderedVisibility() const override { return !visible_.empty(); }
  std::string Description() const override { return description_; }

 private:
  const Scene& scene_;
  std::vector<int> frames_;
  const std::map<int, std::vector<ExternalPoint>>& points_;
  const Visibility& visible_;
  double min_score_;
  std::string description_;
  size_t next_ = 0;
};

// A detector name given by the user: letters, digits, '-', '_', '+', '.'; "" or the error.
std::string CheckDetectorName(const std::string& name);

}  // namespace mvrp
