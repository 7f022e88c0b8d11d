#include "estimator/gross_error.h"

#include <gtest/gtest.h>

#include <random>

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
  EliminateGrossErrors(5.0, 50.0, false, &pairs, &rejected);
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].beacon, 3);
  ASSERT_EQ(pairs.size(), 4u);
  for (const auto& p : pairs) EXPECT_NE(p.beacon, 3);
}

TEST(EliminateGrossErrors, BelowT1IsNeverAGrossError) {
  // 4.9 px is 390% above the others' mean but not above T1 = 5 px.
  auto pairs = Pairs({1.0, 1.0, 1.0, 4.9});
  std::vector<Match> rejected;
  EliminateGrossErrors(5.0, 50.0, false, &pairs, &rejected);
  EXPECT_TRUE(rejected.empty());
  EXPECT_EQ(pairs.size(), 4u);
}

TEST(EliminateGrossErrors, UniformlyLargeDistancesAreKept) {
  // A bad initial value shifts every pair alike: all above T1 but none 50% above the others.
  auto pairs = Pairs({20.0, 22.0, 25.0, 21.0, 24.0});
  EliminateGrossErrors(5.0, 50.0, false, &pairs, nullptr);
  EXPECT_EQ(pairs.size(), 5u);
}

TEST(EliminateGrossErrors, PaperRemovesEveryFlaggedPairOfAPassAtOnce) {
  // 10 and 11 are both flagged in the first pass (others' means 3.5 and 3.25).
  auto pairs = Pairs({1.0, 1.0, 1.0, 10.0, 11.0});
  std::vector<Match> rejected;
  EliminateGrossErrors(5.0, 50.0, false, &pairs, &rejected);
  ASSERT_EQ(rejected.size(), 2u);
  EXPECT_EQ(rejected[0].beacon, 3) << "in pair order: removed together";
  EXPECT_EQ(rejected[1].beacon, 4);
  auto worst = Pairs({1.0, 1.0, 1.0, 10.0, 11.0});
  rejected.clear();
  EliminateGrossErrors(5.0, 50.0, true, &worst, &rejected);
  ASSERT_EQ(rejected.size(), 2u);
  EXPECT_EQ(rejected[0].beacon, 4) << "worst first";
  EXPECT_EQ(rejected[1].beacon, 3);
}

// Removing the worst pair only lowers the others' means, so a pair flagged in a pass stays
// flagged: both readings end with the same survivors (only the order of removal differs).
TEST(EliminateGrossErrors, BothReadingsKeepTheSameSurvivors) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> good(0.0, 3.0), bad(4.0, 40.0);
  std::uniform_int_distribution<int> count(2, 9), outliers(0, 4);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> d(count(rng));
    const int k = outliers(rng);
    for (size_t i = 0; i < d.size(); ++i) d[i] = static_cast<int>(i) < k ? bad(rng) : good(rng);
    auto a = Pairs(d), b = Pairs(d);
    EliminateGrossErrors(5.0, 50.0, false, &a, nullptr);
    EliminateGrossErrors(5.0, 50.0, true, &b, nullptr);
    ASSERT_EQ(a.size(), b.size()) << trial;
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].beacon, b[i].beacon);
  }
}

TEST(EliminateGrossErrors, RepeatsUntilNoneLeftWorstFirst) {
  // 30 and 12: with both present, 12 is not 50% above the others' mean ((1+1+1+30)/4 = 8.25 ->
  // 45%); once 30 is gone it is (mean 1 -> 1100%).
  auto pairs = Pairs({1.0, 1.0, 12.0, 1.0, 30.0});
  std::vector<Match> rejected;
  EliminateGrossErrors(5.0, 50.0, true, &pairs, &rejected);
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
  EliminateGrossErrors(5.0, 50.0, false, &pairs, nullptr);
  EXPECT_EQ(pairs.size(), 3u);
  EliminateGrossErrors(5.0, 40.0, false, &pairs, nullptr);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].beacon, 1);
}

TEST(EliminateGrossErrors, ExactOthersAndSinglePair) {
  auto pairs = Pairs({0.0, 0.0, 6.0});  // others' mean 0: excess infinite, d > T1 decides
  EliminateGrossErrors(5.0, 50.0, false, &pairs, nullptr);
  EXPECT_EQ(pairs.size(), 2u);
  auto one = Pairs({100.0});  // no others: nothing to compare with
  EliminateGrossErrors(5.0, 50.0, false, &one, nullptr);
  EXPECT_EQ(one.size(), 1u);
}

}  // namespace
}  // namespace mvrp
