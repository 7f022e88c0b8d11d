// Acquisition in the chain (sim/pipeline/detector_chain.h) on rendered frames: a cold start (no
// prior) is ok at frame 0 and matches the prior-seeded run; after an outage (every beacon dark,
// scenes/dropout.yaml) the chain is ok again on the first frame with the beacons back, never ok
// while they are dark; the scene keys' errors are located; acquisition off leaves a sweep as it
// was.
#include <gtest/gtest.h>

#include <map>

#include "sim/pipeline/sweep.h"
#include "sim/report/summary.h"
#include "sim/scene/scene.h"

namespace mvrp {
namespace {

const std::string kScenes = std::string(MVRP_SOURCE_DIR) + "/scenes/";

SweepResult Sweep(const std::string& scene_file, const std::vector<std::string>& overrides,
                  const std::string& frames, const std::vector<std::string>& detectors) {
  Scene scene;
  EXPECT_EQ(LoadScene(kScenes + scene_file, &scene, overrides), "");
  SweepConfig c;
  c.detectors = detectors;
  EXPECT_EQ(ParseFrameRange(frames, static_cast<int>(scene.trajectory.size()), &c.frames), "");
  SweepResult r;
  EXPECT_EQ(RunSweep(scene, c, &r), "");
  return r;
}

// (frame, detector) -> the mvrp row.
std::map<std::pair<int, std::string>, FrameRow> ByFrame(const SweepResult& r) {
  std::map<std::pair<int, std::string>, FrameRow> m;
  for (const FrameRow& row : r.rows)
    if (row.estimator == EstimatorKind::kMvrp) m[{row.frame, row.detector}] = row;
  return m;
}

TEST(Acquisition, ColdStartIsOkAtTheFirstFrameAndAsAvailableAsThePrior) {
  const std::vector<std::string> dets = {"harris+fit", "fast+fit", "susan+fit"};
  const auto cold = ByFrame(Sweep("paper.yaml", {"prior.source=none"}, "0:70:7", dets));
  const auto warm = ByFrame(Sweep("paper.yaml", {}, "0:70:7", dets));
  for (const auto& d : dets) {
    const FrameRow& first = cold.at({0, d});
    EXPECT_EQ(first.status, FrameStatus::kOk) << d;
    EXPECT_TRUE(first.acquired) << d;
    EXPECT_GT(first.acq_hypotheses, 0) << d;
    // Scored against the truth, which the chain never saw.
    EXPECT_LT(first.pos_error_m, 0.1) << d;
    EXPECT_FALSE(first.hmi) << d;
    int ok_cold = 0, ok_warm = 0;
    for (int f = 0; f <= 70; f += 7) {
      ok_cold += cold.at({f, d}).status == FrameStatus::kOk;
      ok_warm += warm.at({f, d}).status == FrameStatus::kOk;
      EXPECT_FALSE(warm.at({f, d}).acquisition_ran) << d;  // off with a prior (the default)
    }
    // On sparse frames (7 apart) tracking misses some that acquisition then finds: no fewer.
    EXPECT_GE(ok_cold, ok_warm) << d;
  }
}

TEST(Acquisition, ReacquiresOnTheFirstFrameAfterAnOutage) {
  const std::vector<std::string> dets = {"harris+fit", "fast+fit"};
  const SweepResult r = Sweep("dropout.yaml", {}, "26:42", dets);
  const auto rows = ByFrame(r);
  for (const auto& d : dets) {
    EXPECT_EQ(rows.at({29, d}).status, FrameStatus::kOk) << d;
    for (int f = 30; f <= 37; ++f) {
      EXPECT_EQ(rows.at({f, d}).n_visible, 0) << d << " " << f;
      EXPECT_NE(rows.at({f, d}).status, FrameStatus::kOk) << d << " " << f;
    }
    EXPECT_GE(rows.at({38, d}).n_visible, 4) << d;
    EXPECT_EQ(rows.at({38, d}).status, FrameStatus::kOk) << d;
    EXPECT_LT(rows.at({38, d}).pos_error_m, 0.2) << d;
  }
  // The summary's outage accounting agrees.
  for (const SummaryRow& s : Summarize(r.rows)) {
    EXPECT_EQ(s.outages, 1) << s.detector;
    EXPECT_EQ(s.outages_unrecovered, 0) << s.detector;
    EXPECT_EQ(s.reacq_latency_max, 0) << s.detector;
    EXPECT_EQ(s.wrong_locks, 0) << s.detector;
  }
}

TEST(AcquisitionScene, KeysAreCheckedWithTheirLocation) {
  Scene s;
  const std::string paper = kScenes + "paper.yaml";
  std::string e = LoadScene(paper, &s, {"acquisition.gate_px=-1"});
  EXPECT_NE(e.find("acquisition.gate_px"), std::string::npos) << e;
  e = LoadScene(paper, &s, {"acquisition.method=ransac"});
  EXPECT_NE(e.find("acquisition.method: expected guided or exhaustive"), std::string::npos) << e;
  e = LoadScene(paper, &s, {"acquisition.no_such=1"});
  EXPECT_NE(e.find("acquisition.no_such: unknown key"), std::string::npos) << e;
  e = LoadScene(paper, &s, {"prior.source=gps"});
  EXPECT_NE(e.find("prior.source: expected truth_noise or none"), std::string::npos) << e;
  e = LoadScene(paper, &s, {"prior.source=none", "acquisition.enabled=0"});
  EXPECT_NE(e.find("acquisition.enabled: expected 1 with prior.source none"), std::string::npos)
      << e;
  e = LoadScene(paper, &s, {"acquisition.range_min_m=900"});
  EXPECT_NE(e.find("range_min_m < range_max_m"), std::string::npos) << e;
  ASSERT_EQ(LoadScene(kScenes + "dropout.yaml", &s), "");
  EXPECT_EQ(s.render.beacon_faults[0].first_frame, 30);
  EXPECT_EQ(s.render.beacon_faults[0].last_frame, 37);
  EXPECT_TRUE(s.acquisition.enabled);
  ASSERT_EQ(LoadScene(kScenes + "cold_start.yaml", &s), "");
  EXPECT_EQ(s.prior.source, PriorSource::kNone);
  EXPECT_TRUE(s.acquisition.enabled);  // the default without a prior
}

}  // namespace
}  // namespace mvrp
