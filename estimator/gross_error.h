// Gross matching error elimination (paper §4.2, step 4 "MGE", second half).
//
// For each matched pair i with distance d_i and the mean d_bar of the OTHER pairs' distances, the
// pair is a gross error when
//     d_i > T1   and   (d_i - d_bar) / d_bar * 100 > T2        (T1 in pixels, T2 in percent).
// Gross errors are removed and the test repeated until none is left.
//
// Two readings of the paper's step 3 ("remove the wrong matched point pairs ... and return to
// step 2"): every flagged pair of a pass removed at once (worst_only = false, the default), or only
// the worst flagged pair per pass (worst_only = true). They keep the same survivors: when any pair
// is flagged the largest d is, and removing it only lowers the others' means, so a flagged pair
// stays flagged and each pass's flagged set is the largest k pairs. Only the order of `rejected`
// differs (tests/estimator/gross_error_test.cc checks the equivalence on random sets).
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
