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

#include "sim/sweep.h"

namespace mvrp {

struct ExternalPoint {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double score = 0;  // the detector's own (0 when the column is absent)
};

// Reads a points CSV for a scene of n_frames frames into points[frame]. "" on success, else
// "FILE:LINE:COL: KEY: expected ..., got ..." (frames outside 0..n_frames-1 are errors).
std::string ReadPointsCsv(const std::string& path, int n_frames,
                          std::map<int, std::vector<ExternalPoint>>* points);

// Reads the `visible` column of a truth.csv that `mvrp render --all` wrote: visible[frame][beacon]
// for each frame it lists, every one with all n_beacons beacons. "" or a located error.
using Visibility = std::map<int, std::vector<bool>>;
std::string ReadVisibilityCsv(const std::string& path, int n_beacons, Visibility* visible);
// "" when `visible` lists every frame of `frames`, else "PATH: no rows for frame N".
std::string CheckVisibilityCovers(const std::string& path, const Visibility& visible,
                                  const std::vector<int>& frames);

struct EstimateConfig {
  std::string detector;     // the name the rows carry
  std::vector<int> frames;  // in order; empty = all
  double min_score = -1e300;
  // visible[frame][beacon] from a rendered truth.csv, covering the frames; empty: "visible" = in
  // view (no occlusion).
  Visibility visible;
};

// The MVRP estimator and solvePnP on the given points along the scene's trajectory, one chain from
// the sweep's prior, rows as the sweep writes them (t_fe_ms = 0: not measured here) and the
// truth.csv of those frames. "" or a one-line error.
std::string EstimateExternal(const Scene& scene, const EstimateConfig& config,
                             const std::map<int, std::vector<ExternalPoint>>& points,
                             std::vector<FrameRow>* rows, std::string* truth_csv);

// A detector name given by the user: letters, digits, '-', '_', '+', '.'; "" or the error.
std::string CheckDetectorName(const std::string& name);

}  // namespace mvrp
