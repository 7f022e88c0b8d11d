// The scene loader: the paper scene, the three trajectory forms, and every kind of bad input.
#include "sim/scene/scene.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/scene/truth.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;

const std::string kPaper = std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml";

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mvrp_scene_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // A valid minimal scene with `extra` appended (and `replace` substituted for the trajectory).
  std::string Minimal(
      const std::string& extra = "",
      const std::string& trajectory = "trajectory:\n  poses:\n    - [0, 80, 60, 0, 0, 0]\n") {
    return "camera:\n  width: 512\n  height: 384\n  hfov_deg: 55\n"
           "beacons:\n  - [0, 15.79, -1.83]\n  - [2.69, 6.75, 0.11]\n  - [-2.69, 6.75, 0.11]\n" +
           trajectory + extra;
  }
  std::string Error(const std::string& text) {
    Scene s;
    return LoadScene(Write("s.yaml", text), &s);
  }
  fs::path dir_;
};

TEST(PaperScene, ResolvesTheSetUpOfSection51) {
  Scene s;
  ASSERT_EQ(LoadScene(kPaper, &s), "");
  EXPECT_EQ(s.intrinsics.width, 512);
  EXPECT_EQ(s.intrinsics.height, 384);
  EXPECT_EQ(s.intrinsics.cx, 256);
  EXPECT_EQ(s.intrinsics.cy, 192);
  EXPECT_EQ(s.pitch_deg, 38);
  ASSERT_EQ(s.beacons.size(), 7u);
  EXPECT_EQ(s.beacons[3], Eigen::Vector3d(16.12, -6.98, -0.94));
  ASSERT_EQ(s.trajectory.size(), 71u);
  EXPECT_EQ(s.trajectory.front().Vector(), Pose({0, 80, 60, 0, 0, 0}).Vector());
  EXPECT_EQ(s.trajectory.back().Vector(), Pose({0, 45, 25, 0, 0, 0}).Vector());
  EXPECT_NEAR(s.trajectory[1].y, 79.5, 1e-12);
  EXPECT_NEAR(s.trajectory[1].z, 59.5, 1e-12);
  EXPECT_EQ(s.estimator.at("t1_px"), 5);
  EXPECT_EQ(s.estimator.at("t2_percent"), 50);
  EXPECT_TRUE(fs::exists(s.render.mesh)) << s.render.mesh;
}

TEST(PaperScene, EveryBeaconStaysInsideTheImageAlongTheTrajectory) {
  Scene s;
  ASSERT_EQ(LoadScene(kPaper, &s), "");
  for (size_t f = 0; f < s.trajectory.size(); ++f) {
    const auto truth = FrameTruth(s, s.trajectory[f]);
    for (size_t b = 0; b < truth.size(); ++b) {
      EXPECT_TRUE(truth[b].in_view) << "frame " << f << " beacon " << b;
      // Margin for the detectors' borders (radius 3 circles, 5x5 windows).
      EXPECT_GT(truth[b].uv.x(), 20);
      EXPECT_LT(truth[b].uv.x(), 512 - 20);
      EXPECT_GT(truth[b].uv.y(), 20);
      EXPECT_LT(truth[b].uv.y(), 384 - 20);
    }
  }
}

TEST(ShippedScenes, EveryFileLoadsAndKeepsItsBeaconsInView) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(MVRP_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".yaml") continue;
    Scene s;
    ASSERT_EQ(LoadScene(e.path().string(), &s), "") << e.path();
    EXPECT_GE(s.trajectory.size(), 2u) << e.path();
    for (size_t f = 0; f < s.trajectory.size(); ++f)
      for (const auto& t : FrameTruth(s, s.trajectory[f]))
        EXPECT_TRUE(t.in_view) << e.path() << " frame " << f;
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(PaperScene, JsonHasTheRequiredKeys) {
  Scene s;
  ASSERT_EQ(LoadScene(kPaper, &s), "");
  const std::string j = SceneToJson(s);
  for (const char* key : {"\"width\": 512", "\"height\": 384", "\"fx\":", "\"fy\":", "\"cx\": 256",
                          "\"cy\": 192", "\"pitch_deg\": 38", "\"beacons\": [[0, 15.79, -1.83]",
                          "\"trajectory\": [", "[0, 45, 25, 0, 0, 0]"})
    EXPECT_NE(j.find(key), std::string::npos) << key;
}

TEST_F(SceneFiles, ExplicitFocalLengthsAndPrincipalPoint) {
  Scene s;
  const std::string p =
      Write("f.yaml",
            "camera: {width: 640, height: 480, fx: 600, fy: 610, cx: 320.5, "
            "cy: 240.25, pitch_deg: 30}\n"
            "beacons: [[0,0,0],[1,0,0],[0,1,0]]\ntrajectory: {poses: [[0,50,30,0,0,0]]}\n");
  ASSERT_EQ(LoadScene(p, &s), "");
  EXPECT_EQ(s.intrinsics.fx, 600);
  EXPECT_EQ(s.intrinsics.fy, 610);
  EXPECT_EQ(s.intrinsics.cx, 320.5);
  EXPECT_EQ(s.intrinsics.cy, 240.25);
  EXPECT_EQ(s.pitch_deg, 30);
}

TEST_F(SceneFiles, SeedsDefaultToTheMasterSeedUnlessGiven) {
  Scene a, b;
  ASSERT_EQ(LoadScene(Write("a.yaml", Minimal("seed: 42\n")), &a), "");
  EXPECT_EQ(a.seed, 42u);
  EXPECT_EQ(a.sensor_seed, 42u);
  EXPECT_EQ(a.prior.seed, 42u);
  ASSERT_EQ(LoadScene(Write("b.yaml",
                            Minimal("seed: 42\nprior: {seed: 3}\nrender: {sensor: {seed: 9}}\n")),
                      &b),
            "");
  EXPECT_EQ(b.sensor_seed, 9u);
  EXPECT_EQ(b.prior.seed, 3u);
  EXPECT_NE(Error(Minimal("render: {sensor: {seed: -1}}\n"))
                .find("render.sensor.seed: expected a non-negative integer seed"),
            std::string::npos);
}

TEST_F(SceneFiles, CsvTrajectoryRelativeToTheSceneFile) {
  Write("flight.csv", "x,y,z,psi,theta,phi\n0,80,60,0,0,0\n0.5,79,59,1,-1,2\n");
  Scene s;
  ASSERT_EQ(LoadScene(Write("c.yaml", Minimal("", "trajectory:\n  csv: flight.csv\n")), &s), "");
  ASSERT_EQ(s.trajectory.size(), 2u);
  EXPECT_EQ(s.trajectory[1].Vector(), Pose({0.5, 79, 59, 1, -1, 2}).Vector());
}

TEST_F(SceneFiles, SegmentsJoinWithoutRepeatingTheJoint) {
  Scene s;
  ASSERT_EQ(
      LoadScene(
          Write(
              "g.yaml",
              Minimal(
                  "",
                  "trajectory:\n  segments:\n"
                  "    - {from: [0,80,60,0,0,0], to: [0,79,59,0,0,0], step: [0,-0.5,-0.5,0,0,0]}\n"
                  "    - {from: [0,79,59,0,0,0], to: [0,79,59,0,0,4], step: [0,0,0,0,0,2]}\n")),
          &s),
      "");
  ASSERT_EQ(s.trajectory.size(), 5u);
  EXPECT_EQ(s.trajectory[4].phi, 4);
}

// Each bad input names file, line:column, the key and what was expected.
TEST_F(SceneFiles, MalformedYaml) {
  const std::string e = Error("camera: [width: 3\n");
  EXPECT_NE(e.find("s.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST_F(SceneFiles, UnknownKeyAnywhere) {
  EXPECT_NE(Error(Minimal("colour: red\n")).find("s.yaml:12:1: colour: unknown key"),
            std::string::npos)
      << Error(Minimal("colour: red\n"));
  const std::string e = Error(Minimal("render:\n  sensor:\n    noise_sigmaa: 2\n"));
  EXPECT_NE(e.find("s.yaml:14:5: render.sensor.noise_sigmaa: unknown key"), std::string::npos) << e;
}

TEST_F(SceneFiles, WrongType) {
  const std::string e = Error(
      "camera:\n  width: wide\n  height: 384\n  hfov_deg: 55\nbeacons: [[0,0,0],[1,0,0],[0,1,0]]\n"
      "trajectory: {poses: [[0,50,30,0,0,0]]}\n");
  EXPECT_NE(e.find("s.yaml:2:10: camera.width: expected a number, got 'wide'"), std::string::npos)
      << e;
  const std::string b =
      Error(Minimal("", "trajectory:\n  poses:\n    - [0, 80, sixty, 0, 0, 0]\n"));
  EXPECT_NE(b.find("trajectory.poses[0][2]: expected a number, got 'sixty'"), std::string::npos)
      << b;
}

TEST_F(SceneFiles, MissingRequiredFields) {
  EXPECT_NE(Error("beacons: [[0,0,0],[1,0,0],[0,1,0]]\ntrajectory: {poses: [[0,50,30,0,0,0]]}\n")
                .find("camera: expected a camera section (required)"),
            std::string::npos);
  const std::string e = Error(
      "camera: {width: 512, hfov_deg: 55}\nbeacons: [[0,0,0],[1,0,0],[0,1,0]]\n"
      "trajectory: {poses: [[0,50,30,0,0,0]]}\n");
  EXPECT_NE(e.find("camera.height: expected a positive integer (required)"), std::string::npos)
      << e;
  EXPECT_NE(Error(Minimal("", "")).find("trajectory: expected a trajectory"), std::string::npos);
}

TEST_F(SceneFiles, OutOfRangeValues) {
  auto cam = [&](const std::string& c) {
    return Error("camera: {" + c +
                 "}\nbeacons: [[0,0,0],[1,0,0],[0,1,0]]\n"
                 "trajectory: {poses: [[0,50,30,0,0,0]]}\n");
  };
  EXPECT_NE(cam("width: 0, height: 384, hfov_deg: 55")
                .find("camera.width: expected a positive integer of at most 16384, got '0'"),
            std::string::npos);
  EXPECT_NE(cam("width: 512, height: -4, hfov_deg: 55")
                .find("camera.height: expected a positive integer"),
            std::string::npos);
  EXPECT_NE(cam("width: 512, height: 384, hfov_deg: 180")
                .find("camera.hfov_deg: expected a field of view in (0, 180)"),
            std::string::npos);
  EXPECT_NE(cam("width: 512, height: 384, fx: -3, fy: 4")
                .find("camera.fx: expected a positive focal length"),
            std::string::npos);
  EXPECT_NE(cam("width: 512, height: 384, hfov_deg: 55, fx: 3").find("exactly one of the two"),
            std::string::npos);
  EXPECT_NE(Error("camera: {width: 5, height: 5, hfov_deg: 50}\nbeacons: [[0,0,0],[1,0,0]]\n"
                  "trajectory: {poses: [[0,50,30,0,0,0]]}\n")
                .find("s.yaml:2:10: beacons: expected a list of at least 3 (at most 1000) beacons"),
            std::string::npos);
  EXPECT_NE(Error(Minimal("prior: {sigma: [1, 1, -1, 1, 1, 1]}\n"))
                .find("prior.sigma[2]: expected a standard deviation in [0, 1000] m, got '-1'"),
            std::string::npos);
}

TEST_F(SceneFiles, StepThatNeverReachesItsEnd) {
  const std::string e = Error(Minimal(
      "",
      "trajectory:\n  segments:\n    - from: [0, 80, 60, 0, 0, 0]\n      to: [0, 45, 25, 0, 0, 0]\n"
      "      step: [0, -0.3, -0.5, 0, 0, 0]\n"));
  EXPECT_NE(
      e.find("s.yaml:13:17: trajectory.segments[0].step[1]: expected a step that reaches `to` "
             "in a whole number of steps, got '-0.3'"),
      std::string::npos)
      << e;
  const std::string away = Error(Minimal("",
                                         "trajectory:\n  segments:\n    - {from: [0,80,60,0,0,0], "
                                         "to: [0,45,25,0,0,0], step: [0,0.5,0.5,0,0,0]}\n"));
  EXPECT_NE(away.find("step[1]: expected a step toward `to` (from 80 to 45), got '0.5'"),
            std::string::npos)
      << away;
}

TEST_F(SceneFiles, MissingCsvAndBadCsvRow) {
  const std::string e = Error(Minimal("", "trajectory:\n  csv: nowhere.csv\n"));
  EXPECT_NE(e.find("s.yaml:10:8: trajectory.csv: expected a readable CSV file"), std::string::npos)
      << e;
  Write("bad.csv", "0,80,60,0,0,0\n0,79,59,0,zero,0\n");
  const std::string b = Error(Minimal("", "trajectory:\n  csv: bad.csv\n"));
  EXPECT_NE(b.find("bad.csv:2:11: trajectory.csv: expected a finite number, got 'zero'"),
            std::string::npos)
      << b;
  Write("nan.csv", "0,80,60,0,0,0\n0,79,inf,0,0,0\n");
  const std::string n = Error(Minimal("", "trajectory:\n  csv: nan.csv\n"));
  EXPECT_NE(n.find("nan.csv:2:6: trajectory.csv: expected a finite number, got 'inf'"),
            std::string::npos)
      << n;
  Write("short.csv", "0,80,60,0,0\n");
  const std::string sh = Error(Minimal("", "trajectory:\n  csv: short.csv\n"));
  EXPECT_NE(sh.find("short.csv:1: trajectory.csv: expected 6 numbers x,y,z,psi,theta,phi, got 5"),
            std::string::npos)
      << sh;
}

TEST_F(SceneFiles, DuplicateKeysAreErrors) {
  const std::string e = Error("camera: {width: 512, height: 384, width: 100, hfov_deg: 55}\n");
  EXPECT_NE(e.find("s.yaml:1:35: camera.width: duplicate key"), std::string::npos) << e;
}

TEST_F(SceneFiles, DetectorBooleansAndUnknownDetectorParameters) {
  Scene s;
  ASSERT_EQ(
      LoadScene(Write("b.yaml", Minimal("detectors:\n  susan:\n    false_corner_tests: true\n")),
                &s),
      "");
  EXPECT_EQ(s.detectors.at("susan").at("false_corner_tests"), 1.0);
  const std::string e = Error(Minimal("detectors:\n  harris:\n    kk: 0.05\n"));
  EXPECT_NE(e.find("s.yaml:14:5: detectors.harris.kk:"), std::string::npos) << e;
  const std::string d = Error(Minimal("detectors:\n  harriss: {}\n"));
  EXPECT_NE(d.find("s.yaml:13:3: detectors.harriss: unknown detector"), std::string::npos) << d;
  const std::string o = Error(Minimal("estimator:\n  t1_pix: 4\n"));
  EXPECT_NE(o.find("s.yaml:13:3: estimator.t1_pix: unknown key"), std::string::npos) << o;
  const std::string r = Error(Minimal("estimator:\n  t1_px: -4\n"));
  EXPECT_NE(r.find("s.yaml:13:3: estimator.t1_px: expected"), std::string::npos) << r;
}

TEST_F(SceneFiles, ADirectoryIsNotASceneFile) {
  Scene s;
  EXPECT_NE(LoadScene(dir_.string(), &s).find("cannot open scene file (it is a directory)"),
            std::string::npos);
}

TEST_F(SceneFiles, OverridesSetValuesOnTopOfTheFile) {
  Scene s;
  ASSERT_EQ(LoadScene(kPaper, &s,
                      {"estimator.t1_px=3", "render.sensor.noise_sigma=2.5", "camera.hfov_deg=60",
                       "trajectory={poses: [[0, 60, 40, 0, 0, 5]]}", "detectors.harris.k=0.05"}),
            "");
  EXPECT_EQ(s.estimator.at("t1_px"), 3);
  EXPECT_EQ(s.estimator.at("t2_percent"), 50) << "the rest of the section stays";
  EXPECT_EQ(s.render.sensor.noise_sigma, 2.5);
  EXPECT_NEAR(s.intrinsics.fx, 256.0 / std::tan(30.0 * M_PI / 180), 1e-9);
  ASSERT_EQ(s.trajectory.size(), 1u);
  EXPECT_EQ(s.trajectory[0].phi, 5);
  EXPECT_EQ(s.detectors.at("harris").at("k"), 0.05);
}

TEST_F(SceneFiles, BadOverridesAreNamedAsSuch) {
  Scene s;
  EXPECT_EQ(LoadScene(kPaper, &s, {"estimator.t1_pix=3"})
                .rfind("--set: estimator.t1_pix: unknown key", 0),
            0u);
  EXPECT_EQ(LoadScene(kPaper, &s, {"estimator.t1_px=abc"}),
            "--set: estimator.t1_px: expected a number, got 'abc'");
  EXPECT_EQ(LoadScene(kPaper, &s, {"estimator"}),
            "--set estimator: expected KEY=VALUE, e.g. estimator.t1_px=3");
  EXPECT_EQ(LoadScene(kPaper, &s, {"camera.width.x=3"}),
            "--set camera.width.x=3: 'width' is not a section");
  EXPECT_NE(LoadScene(kPaper, &s, {"camera..width=3"}).find("empty component"), std::string::npos);
  // The file is checked on its own first: its errors keep their file and line.
  const std::string bad = Write("bad.yaml", Minimal("colour: red\n"));
  EXPECT_NE(LoadScene(bad, &s, {"estimator.t1_px=3"}).find("bad.yaml:12:1: colour: unknown key"),
            std::string::npos);
}

TEST_F(SceneFiles, OverridesLeaveAliasesAlone) {
  Scene s;
  const std::string p = Write("alias.yaml", Minimal("prior: &p {seed: 3}\nrender: {sensor: *p}\n"));
  ASSERT_EQ(LoadScene(p, &s, {"prior.seed=5"}), "");
  EXPECT_EQ(s.prior.seed, 5u);
  EXPECT_EQ(s.sensor_seed, 3u) << "the alias keeps the anchor's value";
  EXPECT_NE(LoadScene(p, &s, {"estimator.t1_px.=3"}).find("empty component"), std::string::npos);
  EXPECT_NE(LoadScene(p, &s, {"estimator.=3"}).find("empty component"), std::string::npos);
}

TEST_F(SceneFiles, MissingFile) {
  Scene s;
  EXPECT_NE(LoadScene((dir_ / "none.yaml").string(), &s).find("none.yaml: cannot open scene file"),
            std::string::npos);
}

TEST_F(SceneFiles, CommandLineExitsWithStatus2AndOneLine) {
  const char* exe = std::getenv("MVRP_EXE");
  if (!exe) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  const std::string bad = Write("bad.yaml", Minimal("colour: red\n"));
  const std::string err = (dir_ / "err.txt").string();
  for (const char* cmd : {"scene", "truth"}) {
    const int rc =
        std::system((std::string(exe) + " " + cmd + " " + bad + " >/dev/null 2>" + err).c_str());
    ASSERT_TRUE(WIFEXITED(rc));
    EXPECT_EQ(WEXITSTATUS(rc), 2);
    std::ifstream in(err);
    std::string line, rest;
    std::getline(in, line);
    EXPECT_NE(line.find("colour: unknown key"), std::string::npos) << line;
    EXPECT_FALSE(std::getline(in, rest)) << "one line only, got also: " << rest;
  }
}

TEST(TruthCli, DefaultSceneWorksWithoutArguments) {
  const char* exe = std::getenv("MVRP_EXE");
  if (!exe) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  FILE* p = ::popen((std::string(exe) + " truth").c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[256];
  int lines = 0;
  std::string header;
  while (std::fgets(buf, sizeof buf, p)) {
    if (lines == 0) header = buf;
    ++lines;
  }
  EXPECT_EQ(::pclose(p), 0);
  EXPECT_EQ(header, "frame,beacon,u,v,depth,in_view\n");
  EXPECT_EQ(lines, 1 + 71 * 7);
}

}  // namespace
}  // namespace mvrp
