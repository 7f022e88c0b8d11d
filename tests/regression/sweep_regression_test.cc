// Accuracy regression of the whole pipeline: a reduced sweep of the paper scene (every 5th frame,
// the paper's three detectors and the oracle) against committed tolerances. A change that makes
// N_miss or any mean |e| worse than its tolerance fails CI, and so does one that lowers the share
// of `ok` frames, raises the mean protection levels, or lets an `ok` frame be HMI or misleading.
// Tolerances (tolerances.csv) were set from measured values with a stated margin; see that file's
// header.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "sim/pipeline/sweep.h"
#include "sim/report/summary.h"

namespace mvrp {
namespace {

struct Tolerance {
  double n_miss;
  double e[6];
  double min_share_ok, max_hmi, max_misleading, max_pl_pos_m, max_pl_att_deg;
  double min_nees, max_nees, max_alarms;  // the consistency of the ok frames (issue 20)
};

std::map<std::string, Tolerance> ReadTolerances(const std::string& path) {
  std::map<std::string, Tolerance> t;
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("detector,", 0) == 0) continue;
    std::stringstream ss(line);
    std::string name, cell;
    std::getline(ss, name, ',');
    Tolerance tol{};
    std::getline(ss, cell, ',');
    tol.n_miss = std::stod(cell);
    for (double& e : tol.e) {
      std::getline(ss, cell, ',');
      e = std::stod(cell);
    }
    for (double* v : {&tol.min_share_ok, &tol.max_hmi, &tol.max_misleading, &tol.max_pl_pos_m,
                      &tol.max_pl_att_deg, &tol.min_nees, &tol.max_nees, &tol.max_alarms}) {
      std::getline(ss, cell, ',');
      *v = std::stod(cell);
    }
    t[name] = tol;
  }
  return t;
}

TEST(SweepRegression, PaperEvery5thFrameWithinCommittedTolerances) {
  Scene scene;
  ASSERT_EQ(LoadScene(std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml", &scene), "");
  const auto tolerances =
      ReadTolerances(std::string(MVRP_SOURCE_DIR) + "/tests/regression/tolerances.csv");
  ASSERT_EQ(tolerances.size(), 5u);
  SweepConfig config;
  config.detectors = {"harris", "susan", "fast", "harris+fit", "oracle"};
  ASSERT_EQ(ParseFrameRange("0:70:5", static_cast<int>(scene.trajectory.size()), &config.frames),
            "");
  SweepResult result;
  ASSERT_EQ(RunSweep(scene, config, &result), "");
  const char* names[6] = {"x", "y", "z", "psi", "theta", "phi"};
  int checked = 0;
  for (const auto& s : Summarize(result.rows)) {
    if (s.estimator != EstimatorKind::kMvrp) continue;
    const auto it = tolerances.find(s.detector);
    ASSERT_NE(it, tolerances.end()) << s.detector;
    std::ostringstream measured;
    measured << s.detector << " measured: n_miss " << s.n_miss << ", |e| "
             << s.mean_abs_error.transpose();
    EXPECT_LE(s.n_miss, it->second.n_miss) << measured.str();
    for (int i = 0; i < 6; ++i)
      EXPECT_LE(s.mean_abs_error[i], it->second.e[i]) << names[i] << ": " << measured.str();
    std::ostringstream integrity;
    integrity << s.detector << " measured: share_ok " << s.share_ok << ", hmi " << s.hmi
              << ", misleading " << s.misleading << ", mean PL " << s.mean_pl_pos_m << " m "
              << s.mean_pl_att_deg << " deg";
    EXPECT_GE(s.share_ok, it->second.min_share_ok) << integrity.str();
    EXPECT_LE(s.hmi, it->second.max_hmi) << integrity.str();
    EXPECT_LE(s.misleading, it->second.max_misleading) << integrity.str();
    EXPECT_LE(s.mean_pl_pos_m, it->second.max_pl_pos_m) << integrity.str();
    EXPECT_LE(s.mean_pl_att_deg, it->second.max_pl_att_deg) << integrity.str();
    std::ostringstream consistency;
    consistency << s.detector << " measured: mean NEES " << s.mean_nees_ok << " of " << s.ok
                << " ok frames, alarms " << s.alarms << " of " << s.tests;
    if (s.ok > 0) {
      EXPECT_GE(s.mean_nees_ok, it->second.min_nees) << consistency.str();
      EXPECT_LE(s.mean_nees_ok, it->second.max_nees) << consistency.str();
    }
    EXPECT_LE(s.alarms, it->second.max_alarms) << consistency.str();
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

// The textured tanker: near contact (frames 60-70) the hull's panel corners lie a few
// pixels from the beacons: FAST matched some of them, and 4-7 pairs fitted at 1-2 px while the
// pose was about 1 m and 4 deg off. The fault-free protection levels (about 0.9 m) called those
// frames `ok` (10 HMI frames of fast in the full sweep); the single-fault ones must not.
TEST(SweepRegression, TexturedTankerApproachHasNoHmi) {
  Scene scene;
  ASSERT_EQ(LoadScene(std::string(MVRP_SOURCE_DIR) + "/scenes/textured_tanker.yaml", &scene), "");
  SweepConfig config;
  config.detectors = {"fast", "fast+subpix", "shi-tomasi-cv"};
  // The whole approach: near contact the chain matters (each frame starts from the last).
  ASSERT_EQ(ParseFrameRange("0:70", static_cast<int>(scene.trajectory.size()), &config.frames), "");
  const auto hmi_of = [&](const Scene& sc) {
    SweepResult result;
    EXPECT_EQ(RunSweep(sc, config, &result), "");
    int hmi = 0, misleading = 0;
    for (const auto& row : result.rows) {
      hmi += row.hmi;
      misleading += row.misleading;
    }
    return std::pair{hmi, misleading};
  };
  const auto [hmi, misleading] = hmi_of(scene);
  EXPECT_EQ(hmi, 0);
  EXPECT_EQ(misleading, 0);
  // Without them the same frames are HMI: the case this guards (4 rows with the per-point error
  // models of issue 20, 10 with the single sigma_px before).
  Scene fault_free = scene;
  fault_free.estimator["fault_pl"] = 0;
  EXPECT_GT(hmi_of(fault_free).first, 2);
}

}  // namespace
}  // namespace mvrp
