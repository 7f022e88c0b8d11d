// `mvrp compare` as a CI gate (sim/report/compare.h): it must fail, not pass vacuously, when it
// compares nothing or is told to gate on something BASE does not have (issue 21 item 8).
#include "sim/report/compare.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace mvrp {
namespace {

namespace fs = std::filesystem;

class CompareGate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mvrp_compare_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Sweep(const std::string& name, const std::string& summary) {
    fs::create_directories(dir_ / name);
    std::ofstream(dir_ / name / "summary.csv") << summary;
    return (dir_ / name).string();
  }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

const char* kHeader = "detector,estimator,n_miss,e_x,share_ok\n";

TEST_F(CompareGate, ABaseWithoutRowsIsRefused) {
  const std::string base = Sweep("base", kHeader);
  SummaryTable b;
  ASSERT_EQ(ReadSummaryCsv(base, &b), "");
  EXPECT_EQ(CheckComparable(b, base, DefaultTolerances()),
            base + "/summary.csv: no detector rows (only a header): there is nothing to compare");
  // Only the paper's reference rows is no better.
  const std::string paper = Sweep("paper", std::string(kHeader) + "harris,paper,0,1,1\n");
  ASSERT_EQ(ReadSummaryCsv(paper, &b), "");
  EXPECT_NE(CheckComparable(b, paper, DefaultTolerances()), "");
}

TEST_F(CompareGate, AToleranceMustNameAColumnAndARowOfBase) {
  const std::string base = Sweep("base", std::string(kHeader) + "harris,mvrp,0,0.1,1\n");
  SummaryTable b;
  ASSERT_EQ(ReadSummaryCsv(base, &b), "");
  std::vector<Tolerance> t = DefaultTolerances();
  const std::string typo =
      Write("typo.csv", "detector,estimator,metric,abs,rel\n*,*,e_x,0.1,0\n*,*,e_xx,0.1,0\n");
  ASSERT_EQ(ReadTolerancesCsv(typo, &t), "");
  EXPECT_EQ(CheckComparable(b, base, t), typo + ":3:5: metric: 'e_xx' is not a column of " + base +
                                             "/summary.csv (a gate must name what it compares)");
  t = DefaultTolerances();
  const std::string nobody =
      Write("nobody.csv", "detector,estimator,metric,abs,rel\nsusan,*,e_x,0,0\n");
  ASSERT_EQ(ReadTolerancesCsv(nobody, &t), "");
  EXPECT_EQ(
      CheckComparable(b, base, t),
      nobody + ":2:1: detector, estimator: susan, * match no row of " + base + "/summary.csv");
  t = DefaultTolerances();
  const std::string good =
      Write("good.csv", "detector,estimator,metric,abs,rel\nharris,mvrp,e_x,0,0\n");
  ASSERT_EQ(ReadTolerancesCsv(good, &t), "");
  EXPECT_EQ(CheckComparable(b, base, t), "");
  // The comparison itself: e_x got worse by more than 0 -> one worse row.
  const std::string now = Sweep("now", std::string(kHeader) + "harris,mvrp,0,0.2,1\n");
  SummaryTable n;
  ASSERT_EQ(ReadSummaryCsv(now, &n), "");
  EXPECT_EQ(Compare(b, n, t).worse, 1);
}

// Issue 21 items 9, 12 and 16: CR-only line ends, a byte-order mark and megabytes of blank lines
// are read as the text they are, with bounded memory.
TEST_F(CompareGate, LineEndsByteOrderMarksAndBlankLines) {
  std::vector<Tolerance> a, b, c;
  const std::string lf = Write("lf.csv", "detector,estimator,metric,abs,rel\n*,*,e_x,0.1,0\n");
  const std::string cr = Write("cr.csv", "detector,estimator,metric,abs,rel\r*,*,e_x,0.1,0\r");
  const std::string bom = Write("bom.csv",
                                "\xEF\xBB\xBF"
                                "detector,estimator,metric,abs,rel\r\n*,*,e_x,0.1,0\r\n");
  ASSERT_EQ(ReadTolerancesCsv(lf, &a), "");
  ASSERT_EQ(ReadTolerancesCsv(cr, &b), "");
  ASSERT_EQ(ReadTolerancesCsv(bom, &c), "");
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(b[0].metric, "e_x");
  EXPECT_EQ(c[0].metric, "e_x");
  EXPECT_EQ(b[0].where, cr + ":2");
  std::string blank(50u << 20, '\n');
  blank = "detector,estimator,metric,abs,rel\n" + blank + "*,*,e_y,0,0\n";
  const std::string many = Write("blank.csv", blank);
  blank.clear();
  blank.shrink_to_fit();
  std::vector<Tolerance> d;
  ASSERT_EQ(ReadTolerancesCsv(many, &d), "");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].where, many + ":" + std::to_string(2 + (50 << 20)));
}

}  // namespace
}  // namespace mvrp
