#include "estimator/gross_error.h"

#include <limits>

namespace mvrp {

void EliminateGrossErrors(double t1_px, double t2_percent, std::vector<Match>* pairs,
                          std::vector<Match>* rejected) {
  while (pairs->size() >= 2) {
    const double n = static_cast<double>(pairs->size());
    double sum = 0;
    for (const Match& p : *pairs) sum += p.distance_px;
    int worst = -1;
    for (int i = 0; i < static_cast<int>(pairs->size()); ++i) {
      const double d = (*pairs)[i].distance_px;
      if (!(d > t1_px)) continue;
      const double mean_others = (sum - d) / (n - 1);
      const double excess_percent = mean_others > 0
                                        ? (d - mean_others) / mean_others * 100.0
                                        : std::numeric_limits<double>::infinity();
      if (excess_percent > t2_percent &&
          (worst < 0 || d > (*pairs)[worst].distance_px)) {
        worst = i;
      }
    }
    if (worst < 0) return;
    if (rejected) rejected->push_back((*pairs)[worst]);
    pairs->erase(pairs->begin() + worst);
  }
}

}  // namespace mvrp
