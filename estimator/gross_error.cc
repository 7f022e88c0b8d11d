#include "estimator/gross_error.h"

#include <algorithm>
#include <limits>

namespace mvrp {

void EliminateGrossErrors(double t1_px, double t2_percent, bool worst_only,
                          std::vector<Match>* pairs, std::vector<Match>* rejected) {
  std::vector<bool> flagged;
  while (pairs->size() >= 2) {
    const double n = static_cast<double>(pairs->size());
    double sum = 0;
    for (const Match& p : *pairs) sum += p.distance_px;
    flagged.assign(pairs->size(), false);
    int worst = -1;
    for (int i = 0; i < static_cast<int>(pairs->size()); ++i) {
      const double d = (*pairs)[i].distance_px;
      if (!(d > t1_px)) continue;
      const double mean_others = (sum - d) / (n - 1);
      const double excess_percent = mean_others > 0 ? (d - mean_others) / mean_others * 100.0
                                                    : std::numeric_limits<double>::infinity();
      if (excess_percent > t2_percent) {
        flagged[i] = true;
        if (worst < 0 || d > (*pairs)[worst].distance_px) worst = i;
      }
    }
    if (worst < 0) return;
    if (worst_only) std::fill(flagged.begin(), flagged.end(), false), flagged[worst] = true;
    std::vector<Match> kept;
    for (size_t i = 0; i < pairs->size(); ++i) {
      if (!flagged[i])
        kept.push_back((*pairs)[i]);
      else if (rejected)
        rejected->push_back((*pairs)[i]);
    }
    pairs->swap(kept);
  }
}

}  // namespace mvrp
