#include "estimator/gross_error.h"

#include <gtest/gtest.h>

namespace mvrp {
namespace {

std::vector<Match> Pairs(const std::vector<double>& d) {
  std::vector<Match> out;
  for (size_t i = 0; i < d.size(); ++i) out.push_back(Match{int(i), int(i), d[i]});
  return out;
}

TEST(EliminateGrossErrors, RemovesTheOutlierOnly) {
  auto pairs = Pairs({1.0, 1.2, 0.8, 9.0, 1.1});
  std::vector<Match> rejected;
  EliminateGrossErrors(5.0, 50.0, &pairs, &rejected);
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].beacon, 3);
  ASSERT_EQ(pairs.size(), 4u);
  for (const auto& p : pairs) EXPECT_NE(p.beacon, 3);
}

TEST(EliminateGrossErrors, BelowT1IsNeverAGrossError) {
  // 4.9 px is 390% above the others' mean but not above T1 = 5 px.
  auto pairs = Pairs({1.0, 1.0, 1.0, 4.9});
  std::vector<Match> rejected;
  EliminateGrossErrors(5.0, 50.0, &pairs, &rejected);
  EXPECT_TRUE(rejected.empty());
  EXPECT_EQ(pairs.size(), 4u);
}

TEST(EliminateGrossErrors, UniformlyLargeDistancesAreKept) {
  // A bad initial value shifts every pair alike: all above T1 but none 50% above the others.
  auto pairs = Pairs({20.0, 22.0, 25.0, 21.0, 24.0});
  EliminateGrossErrors(5.0, 50.0, &pairs, nullptr);
  EXPECT_EQ(pairs.size(), 5u);
}

TEST(EliminateGrossErrors, RepeatsUntilNoneLeftWorstFirst) {
  // 30 and 12: with both present, 12 is not 50% above the others' mean ((1+1+1+30)/4 = 8.25 ->
  // 45%); once 30 is gone it is (mean 1 -> 1100%).
  auto pairs = Pairs({1.0, 1.0, 12.0, 1.0, 30.0});
  std::vector<Match> rejected;
  EliminateGrossErrors(5.0, 50.0, &pairs, &rejected);
  ASSERT_EQ(rejected.size(), 2u);
  EXPECT_EQ(rejected[0].beacon, 4);
  EXPECT_EQ(rejected[1].beacon, 2);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].beacon, 0);
  EXPECT_EQ(pairs[1].beacon, 1);
  EXPECT_EQ(pairs[2].beacon, 3);
}

TEST(EliminateGrossErrors, ThresholdT2IsRelative) {
  // d = 9, others' mean 6: 50% above, not more than T2 = 50% -> kept; T2 = 40% -> removed.
  auto pairs = Pairs({6.0, 6.0, 9.0});
  EliminateGrossErrors(5.0, 50.0, &pairs, nullptr);
  EXPECT_EQ(pairs.size(), 3u);
  EliminateGrossErrors(5.0, 40.0, &pairs, nullptr);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].beacon, 1);
}

TEST(EliminateGrossErrors, ExactOthersAndSinglePair) {
  auto pairs = Pairs({0.0, 0.0, 6.0});  // others' mean 0: excess infinite, d > T1 decides
  EliminateGrossErrors(5.0, 50.0, &pairs, nullptr);
  EXPECT_EQ(pairs.size(), 2u);
  auto one = Pairs({100.0});  // no others: nothing to compare with
  EliminateGrossErrors(5.0, 50.0, &one, nullptr);
  EXPECT_EQ(one.size(), 1u);
}

}  // namespace
}  // namespace mvrp
