// Gross matching error elimination (paper §4.2, step 4 "MGE", second half).
//
// For each matched pair i with distance d_i and the mean d_bar of the OTHER pairs' distances, the
// pair is a gross error when
//     d_i > T1   and   (d_i - d_bar) / d_bar * 100 > T2        (T1 in pixels, T2 in percent).
// Gross errors are removed and the test repeated until none is left.
//
// Two readings. The paper's step 3 ("remove the wrong matched point pairs ... and return to
// step 2"): every flagged pair of a pass is removed at once, then the test is repeated (the
// default, worst_only = false). The alternative (worst_only = true): ONE pair per pass, the flagged
// pair with the largest d_i, then every d_bar is recomputed. A gross error inflates the d_bar of
// the others, and a second gross error inflates the d_bar of the first, so a pass's verdicts depend
// on pairs that are about to go; removing the worst and re-testing makes every verdict against a
// set that no longer contains a larger known error. Both agree on the usual case of one or two
// clear outliers among good pairs.
//
// Edge cases: a single pair has no others and is never a gross error. When d_bar = 0 (all other
// pairs exact) the relative excess is taken as infinite, so d_i > T1 alone decides.
#pragma once

#include <vector>

#include "estimator/matching.h"

namespace mvrp {

// Removes gross errors from *pairs in place (order of the survivors kept). The removed pairs are
// appended to *rejected (if not null) in the order they were removed.
void EliminateGrossErrors(double t1_px, double t2_percent, bool worst_only,
                          std::vector<Match>* pairs, std::vector<Match>* rejected);

}  // namespace mvrp
