// The sweep: argument parsing, the oracle reference, determinism, and the CLI's outputs.
#include "sim/pipeline/sweep.h"
#include "sim/report/frames.h"
#include "sim/report/summary.h"

#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/sim/frames_csv.h"
#include "vision/detector.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;
const std::string kPaper = std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml";

Scene Paper() {
  Scene s;
  EXPECT_EQ(LoadScene(kPaper, &s), "");
  return s;
}

TEST(SweepArgs, FrameRanges) {
  std::vector<int> f;
  EXPECT_EQ(ParseFrameRange("0:70:5", 71, &f), "");
  EXPECT_EQ(f.size(), 15u);
  EXPECT_EQ(f.back(), 70);
  EXPECT_EQ(ParseFrameRange("3:5", 71, &f), "");
  EXPECT_EQ(f, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(ParseFrameRange("0,35,70", 71, &f), "");
  EXPECT_EQ(f, (std::vector<int>{0, 35, 70}));
  EXPECT_NE(ParseFrameRange("0:71", 71, &f).find("out of range"), std::string::npos);
  EXPECT_NE(ParseFrameRange("5:1", 71, &f), "");
  EXPECT_NE(ParseFrameRange("a:b", 71, &f), "");
  EXPECT_NE(ParseFrameRange("0:10:0", 71, &f), "");
  EXPECT_NE(ParseFrameRange("4,2", 71, &f).find("increase"), std::string::npos);
}

TEST(SweepArgs, DetectorLists) {
  std::vector<std::string> d;
  EXPECT_EQ(ParseDetectorList("harris,susan,fast", &d), "");
  EXPECT_EQ(d, (std::vector<std::string>{"harris", "susan", "fast"}));
  EXPECT_EQ(ParseDetectorList("all", &d), "");
  EXPECT_EQ(d, AllDetectorNames());
  for (const char* n :
       {"harris+subpix", "fast9-cv", "harris-cv", "shi-tomasi-cv", "oracle", "oracle-int"})
    EXPECT_NE(std::find(d.begin(), d.end(), n), d.end()) << n;
  const std::string e = ParseDetectorList("harris,sussan", &d);
  EXPECT_NE(e.find("unknown detector 'sussan'"), std::string::npos) << e;
}

TEST(Sweep, OracleRecoversTheTruthAndRowsAreComplete) {
  const Scene scene = Paper();
  SweepConfig c;
  c.detectors = {"oracle", "oracle-int", "fast"};
  c.frames = {0, 1, 2};
  SweepResult r;
  ASSERT_EQ(RunSweep(scene, c, &r), "");
  ASSERT_EQ(r.rows.size(), 3u * 3u * 2u);
  for (const auto& row : r.rows) {
    EXPECT_EQ(row.n_visible, 7);
    if (row.detector == "oracle") {
      EXPECT_EQ(row.status, FrameStatus::kOk);
      EXPECT_EQ(row.n_miss, 0);
      EXPECT_EQ(row.n_matched, 7);
      EXPECT_LT((row.estimate.Vector() - row.truth.Vector()).norm(), 1e-5)
          << row.frame << ToString(row.estimator);
    }
  }
  // The frame 0 prior is off the truth (GPS/INS noise), so the oracle's 0 error is the estimator's.
  const std::string csv = FramesCsv(r.rows);
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "frame,detector,estimator,x,y,z,psi,theta,phi,x_est,y_est,z_est,psi_est,theta_est,phi_est,"
      "n_visible,n_extracted,n_miss,n_matched,n_rejected,reproj_rms_px,iterations,status,sigma_px,"
      "sigma_x,sigma_y,sigma_z,sigma_psi,sigma_theta,sigma_phi,chi2,chi2_dof,chi2_threshold,"
      "pl_pos_m,pl_att_deg,excluded,pos_error_m,att_error_deg,nees,hmi,misleading,acquisition,"
      "acq_hypotheses,t_fe_ms,t_match_ms,t_lm_ms,t_acq_ms");
}

// The integrity columns: each chain's nominal sigma_px, the test with 2N - 6 degrees of freedom,
// protection levels that grow with the noise, and the scoring against the truth.
TEST(Sweep, IntegrityColumnsAndScoring) {
  Scene scene = Paper();
  scene.detectors["harris"]["sigma_px"] = 0.9;
  SweepConfig c;
  c.detectors = {"oracle", "oracle-int", "harris", "fast"};
  c.frames = {0, 1, 2};
  SweepResult r;
  ASSERT_EQ(RunSweep(scene, c, &r), "");
  // The same without the single-fault protection levels: the fault-free ones, never larger.
  Scene fault_free_scene = scene;
  fault_free_scene.estimator["fault_pl"] = 0;
  SweepResult ff;
  ASSERT_EQ(RunSweep(fault_free_scene, c, &ff), "");
  ASSERT_EQ(ff.rows.size(), r.rows.size());
  for (size_t i = 0; i < r.rows.size(); ++i)
    if (r.rows[i].has_covariance && ff.rows[i].has_covariance) {
      EXPECT_GE(r.rows[i].pl_pos_m, ff.rows[i].pl_pos_m - 1e-12);
      EXPECT_GE(r.rows[i].pl_att_deg, ff.rows[i].pl_att_deg - 1e-12);
    }
  for (const auto& row : r.rows) {
    if (row.status == FrameStatus::kLost) continue;
    EXPECT_TRUE(row.has_covariance) << row.detector << " " << row.frame;
    EXPECT_EQ(row.chi2_dof, 2 * row.n_matched - 6);
    EXPECT_GT(row.pl_pos_m, 2 * row.sigma.head<3>().maxCoeff()) << "PL beyond the sigmas";
    const double e = (row.estimate.Vector() - row.truth.Vector()).head<3>().norm();
    EXPECT_NEAR(row.pos_error_m, e, 1e-9);
    EXPECT_EQ(row.hmi, row.status == FrameStatus::kOk &&
                           (row.pos_error_m > row.pl_pos_m || row.att_error_deg > row.pl_att_deg));
    if (row.detector == "oracle") {
      EXPECT_EQ(row.sigma_px, 0.01);
      EXPECT_EQ(row.status, FrameStatus::kOk);
      EXPECT_FALSE(row.hmi);
    }
    if (row.detector == "oracle-int") {
      EXPECT_NEAR(row.sigma_px, 1 / std::sqrt(12.0), 1e-12);
    }
    if (row.detector == "harris") {
      EXPECT_EQ(row.sigma_px, 0.9) << "the scene's detector option";
    }
    if (row.detector == "fast") {
      EXPECT_EQ(row.sigma_px, DefaultSigmaPx("fast"));
    }
  }
  // The same frame, a noisier detector: a proportionally larger fault-free protection level.
  const auto at = [&](const std::string& d) {
    for (const auto& row : ff.rows)
      if (row.detector == d && row.frame == 0 && row.estimator == EstimatorKind::kMvrp) return row;
    ADD_FAILURE() << d;
    return FrameRow{};
  };
  EXPECT_NEAR(at("oracle-int").pl_pos_m / at("oracle").pl_pos_m, 28.87, 0.5);
  const auto summary = Summarize(r.rows);
  for (const auto& s : summary) {
    EXPECT_NEAR(s.share_ok + s.share_lost + s.share_diverged + s.share_unchecked +
                    s.share_inconsistent + s.share_unavailable,
                1.0, 1e-12)
        << s.detector;
    if (s.detector == "oracle") {
      EXPECT_EQ(s.ok, 3);
      EXPECT_GT(s.mean_pl_pos_m, 0);
    }
  }
  const std::string md = SummaryMarkdown(scene, r.rows);
  EXPECT_NE(md.find("## Integrity"), std::string::npos);
  EXPECT_NE(SummaryCsv(scene, r.rows).find(",mean_pl_pos_m,"), std::string::npos);
}

// With estimator.integrity: 0 (the paper's rule) the statuses are the paper's three, and the poses
// are the integrity rule's as long as that chain has excluded nothing and chained the same values.
TEST(Sweep, PaperRuleGivesThePapersStatuses) {
  Scene scene = Paper();
  SweepConfig c;
  c.detectors = {"harris", "fast"};
  ASSERT_EQ(ParseFrameRange("60:70", static_cast<int>(scene.trajectory.size()), &c.frames), "");
  SweepResult paper, integrity;
  ASSERT_EQ(RunSweep(scene, c, &integrity), "");
  scene.estimator["integrity"] = 0;
  ASSERT_EQ(RunSweep(scene, c, &paper), "");
  ASSERT_EQ(paper.rows.size(), integrity.rows.size());
  int unchecked = 0;
  std::map<std::string, bool> same_chain = {{"harris", true}, {"fast", true}};
  for (size_t i = 0; i < paper.rows.size(); ++i) {
    const auto& p = paper.rows[i];
    const auto& q = integrity.rows[i];
    EXPECT_TRUE(p.status == FrameStatus::kOk || p.status == FrameStatus::kLost ||
                p.status == FrameStatus::kDiverged)
        << ToString(p.status);
    EXPECT_TRUE(p.excluded.empty());
    if (q.estimator == EstimatorKind::kMvrp &&
        (!q.excluded.empty() || q.status == FrameStatus::kInconsistent))
      same_chain[q.detector] = false;
    if (same_chain[q.detector] && q.excluded.empty()) {
      EXPECT_LT((p.estimate.Vector() - q.estimate.Vector()).norm(), 1e-9)
          << p.detector << " " << p.frame;
    }
    unchecked += q.status == FrameStatus::kUnchecked;
    if (q.status == FrameStatus::kUnchecked) {
      EXPECT_EQ(p.status, FrameStatus::kOk) << "the paper's rule trusts 3 pairs";
    }
  }
  EXPECT_GT(unchecked, 0) << "fast's three nearly collinear pairs at frame 68";
}

TEST(Sweep, SameSceneAndSeedSameResults) {
  Scene scene = Paper();
  scene.render.sensor.noise_sigma = 1.5;
  SweepConfig c;
  c.detectors = {"harris", "fast"};
  c.frames = {0, 10, 20};
  SweepResult a, b, other;
  ASSERT_EQ(RunSweep(scene, c, &a), "");
  ASSERT_EQ(RunSweep(scene, c, &b), "");
  EXPECT_EQ(WithoutTimings(FramesCsv(a.rows)), WithoutTimings(FramesCsv(b.rows)));
  EXPECT_EQ(a.truth_csv, b.truth_csv);
  scene.sensor_seed += 1;
  scene.prior.seed += 1;
  ASSERT_EQ(RunSweep(scene, c, &other), "");
  EXPECT_NE(WithoutTimings(FramesCsv(a.rows)), WithoutTimings(FramesCsv(other.rows)));
}

// --jobs: the chains on several threads while the next frames render give the same rows, in the
// same order, as one thread (frames beyond one render block, more chains than threads).
TEST(Sweep, JobsDoNotChangeTheResults) {
  Scene scene = Paper();
  scene.render.sensor.noise_sigma = 1.5;
  SweepConfig c;
  c.detectors = {"harris", "fast", "susan+subpix", "oracle", "fast9-cv"};
  ASSERT_EQ(ParseFrameRange("0:70:3", static_cast<int>(scene.trajectory.size()), &c.frames), "");
  SweepResult one, three;
  c.jobs = 1;
  ASSERT_EQ(RunSweep(scene, c, &one), "");
  c.jobs = 3;
  ASSERT_EQ(RunSweep(scene, c, &three), "");
  ASSERT_EQ(one.rows.size(), c.frames.size() * 5 * 2);
  EXPECT_EQ(WithoutTimings(FramesCsv(one.rows)), WithoutTimings(FramesCsv(three.rows)));
  EXPECT_EQ(one.truth_csv, three.truth_csv);
  c.jobs = 0;
  EXPECT_NE(RunSweep(scene, c, &three), "");
}

// Issue 22 item 1: harris, harris+subpix and harris+fit share one base detection per frame. Each
// chain's rows are those it gives alone (where it detects for itself), timings aside, with
// per-detector option overrides that make two bases differ (not shared) and two agree (shared).
TEST(Sweep, SharedBaseDetectionGivesEachChainsRowsAlone) {
  Scene scene = Paper();
  scene.render.sensor.noise_sigma = 1.5;
  scene.detectors["fast+fit"]["threshold"] = 30;  // another base than fast's: not shared
  SweepConfig together;
  together.detectors = {"harris", "harris+subpix", "harris+fit", "fast", "fast+fit", "oracle"};
  ASSERT_EQ(ParseFrameRange("0:70:7", static_cast<int>(scene.trajectory.size()), &together.frames),
            "");
  SweepResult all;
  ASSERT_EQ(RunSweep(scene, together, &all), "");
  const size_t n = together.detectors.size();
  for (size_t d = 0; d < n; ++d) {
    SweepConfig alone = together;
    alone.detectors = {together.detectors[d]};
    SweepResult one;
    ASSERT_EQ(RunSweep(scene, alone, &one), "");
    std::vector<FrameRow> mine;
    for (const FrameRow& r : all.rows)
      if (r.detector == together.detectors[d]) mine.push_back(r);
    EXPECT_EQ(WithoutTimings(FramesCsv(mine)), WithoutTimings(FramesCsv(one.rows)))
        << together.detectors[d];
  }
}

TEST(Sweep, SummaryHasThePapersRowsAndOneRowPerDetectorAndEstimator) {
  const Scene scene = Paper();
  SweepConfig c;
  c.detectors = {"oracle", "harris"};
  c.frames = {0, 1};
  SweepResult r;
  ASSERT_EQ(RunSweep(scene, c, &r), "");
  const auto s = Summarize(r.rows);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].frames, 2);
  EXPECT_NEAR(s[0].mean_abs_error.norm(), 0.0, 1e-5);
  const std::string csv = SummaryCsv(scene, r.rows);
  EXPECT_NE(csv.find("\nharris,paper,71,93.4000,,,0.9000,0.01000,0.25000"), std::string::npos)
      << csv;
  const std::string md = SummaryMarkdown(scene, r.rows);
  EXPECT_NE(md.find("Table 2"), std::string::npos);
  EXPECT_NE(md.find("| fast | paper | 1.72 |"), std::string::npos);
  const std::string tum = TumTrajectory(r.rows, "");
  EXPECT_NE(
      tum.find(
          "\n0 0.000000 80.000000 60.000000 0.000000000 0.000000000 0.000000000 1.000000000\n"),
      std::string::npos)
      << tum;
  EXPECT_EQ(std::count(tum.begin(), tum.end(), '\n'), 3);
}

// Frames 35 m apart are beyond the capture range of §4.2's matching: the chain reports `lost` and
// carries its estimate forward instead of returning a wrong pose as `ok`.
TEST(Sweep, AJumpBeyondTheCaptureRangeIsLostNotOk) {
  const Scene scene = Paper();
  SweepConfig c;
  c.detectors = {"oracle"};
  c.frames = {0, 70};
  SweepResult r;
  ASSERT_EQ(RunSweep(scene, c, &r), "");
  for (const auto& row : r.rows) {
    if (row.frame != 70) continue;
    const double err = (row.estimate.Vector() - row.truth.Vector()).head<3>().norm();
    if (row.status == FrameStatus::kOk)
      EXPECT_LT(err, 0.01) << ToString(row.estimator);
    else
      EXPECT_GT(err, 10.0) << "carried forward";
  }
}

int RunCli(const std::string& args, std::string* err) {
  const char* exe = std::getenv("MVRP_EXE");
  const fs::path e = fs::temp_directory_path() / ("mvrp_sweep_err_" + std::to_string(::getpid()));
  const int rc =
      std::system((std::string(exe) + " " + args + " >/dev/null 2>" + e.string()).c_str());
  std::ifstream in(e);
  std::getline(in, *err);
  fs::remove(e);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(SweepCli, WritesEveryOutputAndRefusesAnExistingDirectory) {
  if (!std::getenv("MVRP_EXE")) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  const fs::path dir = fs::temp_directory_path() / ("mvrp_sweep_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string err;
  ASSERT_EQ(
      RunCli("sweep --quiet --frames 0,70 --detectors fast,oracle --out " + dir.string(), &err), 0)
      << err;
  for (const char* f : {"frames.csv", "truth.csv", "scene.json", "summary.csv", "summary.md",
                        "errors.png", "errors_x.png", "errors_phi.png", "trajectory_truth.tum",
                        "trajectory_fast.tum", "trajectory_oracle.tum"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream js(dir / "scene.json");
  std::string json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"git_commit\""), std::string::npos);
  EXPECT_NE(json.find("\"command_line\": \""), std::string::npos);
  EXPECT_NE(json.find("\"mvrp_version\""), std::string::npos);
  EXPECT_EQ(RunCli("sweep --quiet --frames 0 --out " + dir.string(), &err), 2);
  EXPECT_NE(err.find("--force"), std::string::npos) << err;
  EXPECT_EQ(
      RunCli("sweep --quiet --frames 0 --detectors fast --force --no-plots --out " + dir.string(),
             &err),
      0)
      << err;
  EXPECT_FALSE(fs::exists(dir / "errors.png")) << "--force replaced the directory";
  EXPECT_EQ(RunCli("sweep --quiet --detectors nope --out " + (dir / "x").string(), &err), 2);
  EXPECT_NE(err.find("unknown detector 'nope'"), std::string::npos) << err;
  // Never over the working directory or a parent of it, even with --force; one-line CLI errors.
  EXPECT_EQ(RunCli("sweep --quiet --frames 0 --force --out .", &err), 2);
  EXPECT_NE(err.find("refusing to write results over the working directory"), std::string::npos)
      << err;
  EXPECT_EQ(RunCli("sweep --quiet --frames 0 --force --out ..", &err), 2);
  EXPECT_EQ(RunCli("sweep --quiet --seed -3 --out " + (dir / "y").string(), &err), 2);
  EXPECT_EQ(
      err,
      "mvrp: --seed: expected a non-negative whole number of at most 18 digits, got '-3' (see "
      "mvrp --help)");
  EXPECT_EQ(RunCli("sweep --quiet --frames '' --out " + (dir / "y").string(), &err), 2);
  EXPECT_NE(err.find("--frames : empty"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "y"));
  // Nothing but the result directory is left beside it (no staging leftovers).
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().find("." + dir.filename().string() + ".partial"),
              std::string::npos);
  fs::remove_all(dir);
}

// The chain counts the frames since its initial value was trusted: after a lost frame the
// position bound is twice as wide, so the chain accepts the receiver having moved on.
TEST(DetectorChain, CountsFramesSinceTrustedAcrossLostFrames) {
  Scene scene = Paper();
  scene.estimator["diverged_step_m"] = 1.0;
  const Pose p0 = scene.trajectory[0];
  Pose p1 = p0;
  p1.y -= 1.5;  // 1.5 m on: beyond one frame's bound, within two
  std::string err;
  auto truth_at = [&](const Pose& p, bool visible) {
    SourceFrame f;
    f.truth = FrameTruth(scene, p);
    for (auto& b : f.truth) b.visible = b.visible && visible;
    return f;
  };
  auto chain = DetectorChain::Create(scene, "oracle", p0, &err);
  ASSERT_TRUE(chain) << err;
  EXPECT_EQ(chain->Step(truth_at(p0, true)).mvrp.status, FrameStatus::kOk);
  EXPECT_EQ(chain->Step(truth_at(p0, false)).mvrp.status, FrameStatus::kLost);
  const auto& f = chain->Step(truth_at(p1, true));
  EXPECT_EQ(f.mvrp.status, FrameStatus::kOk) << "two frames since the last trusted estimate";
  EXPECT_LT((f.mvrp.pose.Vector() - p1.Vector()).norm(), 1e-5);
  // Without the lost frame in between, the same jump is one frame's: diverged.
  auto direct = DetectorChain::Create(scene, "oracle", p0, &err);
  ASSERT_TRUE(direct) << err;
  direct->Step(truth_at(p0, true));
  EXPECT_EQ(direct->Step(truth_at(p1, true)).mvrp.status, FrameStatus::kDiverged);
}

// SIGINT in the middle of a sweep: the run stops, says so, and leaves no staging directory.
TEST(SweepCli, AnInterruptedSweepLeavesNothing) {
  const char* exe = std::getenv("MVRP_EXE");
  if (!exe) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  const fs::path dir = fs::temp_directory_path() / ("mvrp_sweep_int_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = std::string(MVRP_SOURCE_DIR) + "/scenes/turbulent_flight.yaml";
  const int rc = std::system(("timeout -s INT 1 " + std::string(exe) + " sweep " + scene +
                              " --quiet --no-plots --detectors all --out " + (dir / "r").string() +
                              " 2>" + (dir / "err").string())
                                 .c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  std::ifstream in(dir / "err");
  std::string line;
  std::getline(in, line);
  if (WEXITSTATUS(rc) != 0) {
    EXPECT_NE(line.find("interrupted"), std::string::npos) << line;
    EXPECT_FALSE(fs::exists(dir / "r"));
  }
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos)
        << e.path().filename();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mvrp
