#include "estimator/matching.h"

#include <cmath>
#include <limits>

namespace mvrp {

std::vector<Match> MatchMutualNearest(const std::vector<Eigen::Vector2d>& projected,
                                      const std::vector<bool>& usable,
                                      const std::vector<Eigen::Vector2d>& extracted) {
  const int n = static_cast<int>(projected.size());
  const int m = static_cast<int>(extracted.size());
  auto ok = [&](int i) { return usable.empty() || usable[i]; };
  std::vector<Match> pairs;
  if (n == 0 || m == 0) return pairs;

  // For every extracted point, its nearest usable beacon (condition 1).
  std::vector<int> nearest_beacon(m, -1);
  for (int j = 0; j < m; ++j) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      if (!ok(i)) continue;
      const double d = (projected[i] - extracted[j]).squaredNorm();
      if (d < best) {
        best = d;
        nearest_beacon[j] = i;
      }
    }
  }
  // For every usable beacon, its nearest extracted point (condition 2); keep mutual ones.
  for (int i = 0; i < n; ++i) {
    if (!ok(i)) continue;
    int best_j = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < m; ++j) {
      const double d = (projected[i] - extracted[j]).squaredNorm();
      if (d < best) {
        best = d;
        best_j = j;
      }
    }
    if (best_j >= 0 && nearest_beacon[best_j] == i) {
      pairs.push_back(Match{i, best_j, std::sqrt(best)});
    }
  }
  return pairs;
}

}  // namespace mvrp
