// PFP matching (paper §4.2, step 4 "MGE", first half): projected beacons <-> extracted points.
//
// A projected beacon p_i and an extracted point e_j correspond when both hold (mutual nearest
// neighbour, [8] in the paper):
//   (1) p_i is the nearest projected beacon to e_j among all projected beacons, and
//   (2) e_j is the nearest extracted point to p_i among all extracted points.
// Distances are Euclidean, in pixels. Only beacons that project in front of the camera take part
// (a point behind the camera has no image); whether the image lands inside the frame does not
// matter. Ties go to the lower index. Brute force, O(N M): N = 7 beacons, M = tens of points.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace mvrp {

// One correspondence: beacon index <-> index into the extracted points, and their distance.
struct Match {
  int beacon = -1;
  int point = -1;
  double distance_px = 0;
};

// projected[i] is beacon i's image; usable[i] false (e.g. behind the camera) leaves beacon i out.
// usable may be empty (all usable); otherwise it has projected.size() entries. The pairs come out
// ordered by beacon index.
std::vector<Match> MatchMutualNearest(const std::vector<Eigen::Vector2d>& projected,
                                      const std::vector<bool>& usable,
                                      const std::vector<Eigen::Vector2d>& extracted);

}  // namespace mvrp
