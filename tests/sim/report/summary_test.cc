// The consistency columns of the summary (sim/report/summary.h): the NEES band, the alarm rate and
// the median PL/error ratio, on rows made by hand.
#include "sim/report/summary.h"

#include <gtest/gtest.h>

namespace mvrp {
namespace {

FrameRow Row(FrameStatus status, double nees, double pl, double err, bool alarm) {
  FrameRow r;
  r.detector = "d";
  r.status = status;
  r.has_covariance = true;
  r.nees = nees;
  r.pl_pos_m = pl;
  r.pl_att_deg = 2 * pl;
  r.pos_error_m = err;
  r.att_error_deg = err;
  r.chi2_dof = 8;
  r.alarm = alarm;
  return r;
}

TEST(SummaryConsistency, NeesBandAlarmsAndPlRatio) {
  SummaryAccumulator acc;
  acc.Add(Row(FrameStatus::kOk, 4, 1.0, 0.5, false));   // PL/error 2
  acc.Add(Row(FrameStatus::kOk, 8, 1.0, 0.1, true));    // 10 (an alarm, then an exclusion)
  acc.Add(Row(FrameStatus::kOk, 6, 1.0, 0.25, false));  // 4
  acc.Add(Row(FrameStatus::kInconsistent, 50, 1.0, 0.25, true));
  FrameRow untested = Row(FrameStatus::kUnchecked, 0, 1.0, 0.25, false);
  untested.chi2_dof = 0;
  acc.Add(untested);
  const auto rows = acc.Rows();
  ASSERT_EQ(rows.size(), 1u);
  const SummaryRow& s = rows[0];
  EXPECT_EQ(s.ok, 3);
  EXPECT_DOUBLE_EQ(s.mean_nees_ok, 6.0);
  // The mean of 3 chi2(6) values is chi2(18) / 3: its 2.5 % and 97.5 % quantiles are 8.2307 and
  // 31.5264 (tables), so the band is 2.7436 to 10.5088.
  EXPECT_NEAR(s.nees_band_lo, 8.2307 / 3, 1e-3);
  EXPECT_NEAR(s.nees_band_hi, 31.5264 / 3, 1e-3);
  EXPECT_EQ(s.tests, 4);
  EXPECT_EQ(s.alarms, 2);
  EXPECT_DOUBLE_EQ(s.alarm_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.pl_ratio_median_pos, 4.0);
  EXPECT_DOUBLE_EQ(s.pl_ratio_median_att, 8.0);
}

}  // namespace
}  // namespace mvrp
