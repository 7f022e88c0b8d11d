// Unbounded or wrong input (issue 10, items 7-15): special and oversized files, the frame cap,
// steps that overshoot, physical ranges, writers that must not truncate, YAML and CSV syntax, sizes
// the GL cannot allocate, the Mesa environment, and how error messages show what they echo.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/gl_context.h"
#include "sim/pipeline/sweep.h"
#include "sim/report/frames.h"
#include "sim/report/summary.h"
#include "sim/scene/scene.h"
#include "sim/scene/truth.h"
#include "util/text.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;

class InputLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mvrp_input_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // A valid scene (9 lines before the trajectory) with `extra` appended.
  static std::string Minimal(
      const std::string& extra = "",
      const std::string& trajectory = "trajectory:\n  poses:\n    - [0, 80, 60, 0, 0, 0]\n") {
    return "camera:\n  width: 512\n  height: 384\n  hfov_deg: 55\n"
           "beacons:\n  - [0, 15.79, -1.83]\n  - [2.69, 6.75, 0.11]\n  - [-2.69, 6.75, 0.11]\n" +
           trajectory + extra;
  }
  std::string Error(const std::string& text, const std::vector<std::string>& sets = {}) {
    Scene s;
    return LoadScene(Write("s.yaml", text), &s, sets);
  }
  // Runs the mvrp executable; the exit status (-1 when it was killed by a signal) and stderr.
  int Run(const std::string& args, std::string* err, const std::string& env = "") {
    const char* exe = std::getenv("MVRP_EXE");
    const std::string e = (dir_ / "stderr.txt").string();
    const int rc = std::system((env + " " + exe + " " + args + " >/dev/null 2>" + e).c_str());
    std::ifstream in(e);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  static std::string Segment(int steps) {
    return "    - {from: [0, 80, 60, 0, 0, 0], to: [0, 45, 25, 0, 0, 0], step: [0, " +
           std::to_string(-35.0 / steps) + ", " + std::to_string(-35.0 / steps) + ", 0, 0, 0]}\n";
  }
  fs::path dir_;
};

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

// Item 7: input files are regular files of bounded size, checked before they are read.
TEST_F(InputLimits, InputFilesMustBeRegularFilesOfBoundedSize) {
  const std::string fifo = (dir_ / "t.csv").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_HAS(Error(Minimal("", "trajectory:\n  csv: t.csv\n")),
             "s.yaml:10:8: trajectory.csv: expected a readable CSV file (a regular file of at most "
             "256 MiB), got '" +
                 fifo + "': it is not a regular file (a FIFO)");
  EXPECT_HAS(Error(Minimal("", "trajectory:\n  csv: /dev/null\n")),
             "it is not a regular file (a character device)");
  // Sparse files: the size is refused from stat, before a byte is read.
  fs::resize_file(Write("big.csv", ""), 300u << 20);
  EXPECT_HAS(Error(Minimal("", "trajectory:\n  csv: big.csv\n")),
             "it is 300 MiB, more than the 256 MiB limit");
  Scene s;
  const std::string scene_fifo = (dir_ / "scene.yaml").string();
  ASSERT_EQ(::mkfifo(scene_fifo.c_str(), 0600), 0);
  EXPECT_EQ(LoadScene(scene_fifo, &s),
            scene_fifo + ": cannot open scene file (it is not a regular file (a FIFO))");
  const std::string big = Write("big.yaml", Minimal());
  fs::resize_file(big, 17u << 20);
  EXPECT_EQ(LoadScene(big, &s),
            big +
                ": cannot open scene file (it is 17 MiB, more than the 16 MiB limit for this "
                "input)");
}

// Item 8: the number of frames is capped (trajectory.max_frames), counted before frames are made.
TEST_F(InputLimits, FramesAreCappedByMaxFrames) {
  std::string ten = "trajectory:\n  segments:\n";
  for (int i = 0; i < 10; ++i) ten += Segment(20000);  // 10 x 20001 frames
  EXPECT_HAS(Error(Minimal("", ten)),
             "trajectory.segments: expected at most 100000 frames (trajectory.max_frames; raise "
             "it, up to 10000000, or thin the trajectory), got at least 100005 by "
             "trajectory.segments[4]");
  std::string small = "trajectory:\n  max_frames: 71\n  segments:\n" + Segment(70);
  Scene s;
  ASSERT_EQ(LoadScene(Write("ok.yaml", Minimal("", small)), &s), "");
  EXPECT_EQ(s.trajectory.size(), 71u);
  EXPECT_EQ(s.max_frames, 71);
  EXPECT_HAS(Error(Minimal("", small), {"trajectory.max_frames=70"}),
             "--set: trajectory.segments: expected at most 70 frames (trajectory.max_frames; raise "
             "it, up to 10000000, or thin the trajectory), got at least 71 by "
             "trajectory.segments[0]");
  EXPECT_HAS(Error(Minimal("",
                           "trajectory:\n  max_frames: 1\n  poses: [[0,80,60,0,0,0], "
                           "[0,79,59,0,0,0]]\n")),
             "trajectory.poses: expected at most 1 frames");
  Write("two.csv", "0,80,60,0,0,0\n0,79,59,0,0,0\n");
  EXPECT_HAS(Error(Minimal("", "trajectory:\n  max_frames: 1\n  csv: two.csv\n")),
             "two.csv:2: trajectory.csv: expected at most 1 frames");
  // --set raises the cap of a file that exceeds it on its own.
  std::string many = "trajectory:\n  max_frames: 50\n  segments:\n" + Segment(70);
  EXPECT_HAS(Error(Minimal("", many)), "expected at most 50 frames");
  EXPECT_EQ(Error(Minimal("", many), {"trajectory.max_frames=71"}), "");
  EXPECT_HAS(Error(Minimal("", small), {"trajectory.max_frames=1e12"}),
             "trajectory.max_frames: expected an integer in [1, 10000000], got '1e12'");
}

// Item 8: a long sweep says how long it will take before it starts.
TEST_F(InputLimits, LongSweepSaysHowLongItWillTake) {
  if (!std::getenv("MVRP_EXE")) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  const std::string scene =
      Write("long.yaml",
            Minimal("render: {mesh: none.glb}\n", "trajectory:\n  segments:\n" + Segment(2000)));
  std::string err;
  EXPECT_EQ(Run("sweep " + scene + " --no-plots --quiet --out " + (dir_ / "out").string(), &err),
            1);
  EXPECT_EQ(err.rfind("sweep: 2001 frames x 3 detectors, estimated ", 0), 0u) << err;
}

// Item 9: a step longer than the whole distance is an error, not a single frame at `to`.
TEST_F(InputLimits, StepThatOvershootsIsAnError) {
  EXPECT_HAS(
      Error(Minimal("",
                    "trajectory:\n  segments:\n    - {from: [0, 80, 60, 0, 0, 0], to: [0, 45, "
                    "25, 0, 0, 0], step: [0, -3000, -3000, 0, 0, 0]}\n")),
      "s.yaml:11:72: trajectory.segments[0].step[1]: expected a step no longer than the distance "
      "from `from` to `to` (35), got '-3000'");
  // A factor of 1e7: within the old whole-number tolerance of 0 steps, it became one frame at `to`.
  EXPECT_HAS(
      Error(Minimal("",
                    "trajectory:\n  segments:\n    - {from: [0, 80, 60, 0, 0, 0], to: [0, "
                    "79.999, 60, 0, 0, 0], step: [0, -10000, 0, 0, 0, 0]}\n")),
      "trajectory.segments[0].step[1]: expected a step no longer than the distance from `from` to "
      "`to` (0.001");
}

// Item 10: every number has a physical range.
TEST_F(InputLimits, AbsurdValuesAreOutOfRange) {
  const std::string m = Minimal();
  EXPECT_HAS(Error(m, {"camera.cx=1e308"}),
             "camera.cx: expected a principal point in [-width, 2 width] = [-512, 1024] pixels");
  EXPECT_HAS(Error(m, {"camera.cy=-1e308"}), "camera.cy: expected a principal point");
  const std::string f =
      "camera: {width: 512, height: 384, fx: 500, fy: 500}\n" + m.substr(m.find("beacons:"));
  EXPECT_HAS(Error(f, {"camera.fx=1e-9"}),
             "camera.fx: expected a positive focal length in [1, 1000000] pixels, got '1e-9'");
  EXPECT_HAS(Error(f, {"camera.fy=1e308"}), "camera.fy: expected a positive focal length");
  EXPECT_HAS(Error(m, {"camera.hfov_deg=1e-5"}), "camera.hfov_deg: expected a field of view that");
  EXPECT_HAS(Error(m, {"beacons=[[0, 0, 1e300], [1, 0, 0], [0, 1, 0]]"}),
             "beacons[0][2]: expected a coordinate within ±1000 m, got '1e300'");
  EXPECT_HAS(Error(m, {"trajectory.poses=[[1e300, 80, 60, 0, 0, 0]]"}),
             "trajectory.poses[0][0]: expected a translation within ±10000 m, got '1e300'");
  EXPECT_HAS(Error(m, {"trajectory.poses=[[0, 80, 60, 0, 400, 0]]"}),
             "trajectory.poses[0][4]: expected an angle within ±360 degrees, got '400'");
  EXPECT_HAS(Error(m, {"prior.sigma=[1e308, 1, 1, 1, 1, 1]"}),
             "prior.sigma[0]: expected a standard deviation in [0, 1000] m, got '1e308'");
  EXPECT_HAS(Error(m, {"prior.sigma=[1, 1, 1, 200, 1, 1]"}),
             "prior.sigma[3]: expected a standard deviation in [0, 180] degrees, got '200'");
  EXPECT_HAS(Error(m, {"render.sun_color=[1e300, 1, 1]"}),
             "render.sun_color[0]: expected a colour component in [0, 1000], got '1e300'");
  Write("far.csv", "0,80,60,0,0,0\n0,1e300,60,0,0,0\n");
  EXPECT_HAS(Error(Minimal("", "trajectory:\n  csv: far.csv\n")),
             "far.csv:2:3: trajectory.csv: expected a translation within ±10000 m, got '1e300'");
}

// Item 10: writers grow their lines; a fixed buffer no longer cuts them.
TEST(Writers, LongLinesAreWrittenWhole) {
  FrameRow r;
  r.detector = std::string(300, 'd');
  r.estimator = EstimatorKind::kMvrp;
  r.status = FrameStatus::kOk;
  r.truth = Pose{1, 2, 3, 0, 0, 0};
  r.estimate = Pose{1e300, 2, 3, 0, 0, 0};
  const std::string tum = TumTrajectory({r}, r.detector, EstimatorKind::kMvrp);
  const std::string line = tum.substr(tum.find('\n') + 1);
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n');
  std::istringstream fields(line);
  std::string field;
  int n = 0;
  while (fields >> field) ++n;
  EXPECT_EQ(n, 8) << line;
  const std::string csv = FramesCsv({r});
  const std::string row = csv.substr(csv.find('\n') + 1);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','),
            std::count(csv.begin(), csv.begin() + csv.find('\n'), ','))
      << row;
  EXPECT_EQ(row.back(), '\n');
  BeaconTruth t;
  t.uv = Eigen::Vector2d(1e300, 1e300);
  const std::string truth = TruthCsvRows(0, {t}, false);
  EXPECT_EQ(std::count(truth.begin(), truth.end(), ','), 5) << truth;
  EXPECT_EQ(truth.back(), '\n');
}

// Item 11: coincident beacons, a second document, invalid UTF-8, CSV headers and hex numbers.
TEST_F(InputLimits, AmbiguousInputIsRejected) {
  const std::string m = Minimal();
  EXPECT_HAS(Error(m, {"beacons=[[0, 0, 0], [1, 0, 0], [0.0001, 0, 0]]"}),
             "beacons[2]: expected a beacon at least 1 mm from every other, got the position of "
             "beacons[0]");
  EXPECT_HAS(Error(m + "---\nname: other\n"),
             "s.yaml:12:1: a second YAML document (after ---): a scene file holds exactly one");
  EXPECT_HAS(Error(m + "name: \xff\xfe\n"),
             "s.yaml:12:7: name: expected UTF-8 text, got '\\xff\\xfe'");
  EXPECT_EQ(JsonString("a\xff\x7f\xc3\xa9"), "\"a\\ufffd\\u007f\xc3\xa9\"");
  EXPECT_TRUE(IsUtf8("\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80"));
  EXPECT_FALSE(IsUtf8("\xc0\xaf"));                   // overlong
  EXPECT_FALSE(IsUtf8("\xed\xa0\x80"));               // surrogate
  EXPECT_FALSE(IsUtf8("\xe2\x82"));                   // cut short
  Write("h.csv", "0,80,60,0,0,0x\n0,79,59,0,0,0\n");  // not a header: a row that fails to parse
  EXPECT_HAS(Error(Minimal("", "trajectory:\n  csv: h.csv\n")),
             "h.csv:1:13: trajectory.csv: expected a finite number, got '0x'");
  Write("hex.csv", "0x10,80,60,0,0,0\n");
  EXPECT_HAS(Error(Minimal("", "trajectory:\n  csv: hex.csv\n")),
             "hex.csv:1:1: trajectory.csv: expected a finite number, got '0x10'");
  EXPECT_HAS(Error(m, {"trajectory.poses=[[0x10, 80, 60, 0, 0, 0]]"}),
             "trajectory.poses[0][0]: expected a number, got '0x10'");
  Write("ok.csv", "x, y, z, psi, theta, phi\n0,80,60,0,0,0\n");
  Scene s;
  ASSERT_EQ(LoadScene(Write("ok.yaml", Minimal("", "trajectory:\n  csv: ok.csv\n")), &s), "");
  EXPECT_EQ(s.trajectory.size(), 1u);
  double v = 0;
  for (const char* bad : {"0x10", "inf", "nan", " 1", "1 ", "1e", ".", "+", "1e999", ""})
    EXPECT_FALSE(ParseDecimal(bad, &v)) << bad;
  for (const char* good : {"1", "-2.5", ".5", "3.", "+3e-2", "1E5"})
    EXPECT_TRUE(ParseDecimal(good, &v)) << good;
}

// Item 13: sizes the GL cannot allocate are refused at load time, naming file, line and key.
TEST_F(InputLimits, ImageSizesAreBoundedAtLoadTime) {
  EXPECT_HAS(
      Error(Minimal("render: {msaa_samples: 4}\n"), {"camera.width=8000", "camera.height=8000"}),
      "--set: camera.width: expected width * height * max(1, msaa_samples) of at most "
      "67108864 samples");
  const std::string big = "camera:\n  width: 8000\n  height: 8000\n  hfov_deg: 55\n" +
                          Minimal().substr(Minimal().find("beacons:")) +
                          "render: {msaa_samples: 4}\n";
  EXPECT_HAS(Error(big), "s.yaml:2:10: camera.width: expected width * height");
  EXPECT_HAS(Error(Minimal(), {"camera.height=16385"}),
             "camera.height: expected a positive integer of at most 16384, got '16385'");
}

// Item 13: mesh errors name the scene key that pointed at the mesh; GL limits name theirs.
TEST_F(InputLimits, RenderErrorsNameTheSceneKey) {
  if (!std::getenv("MVRP_EXE")) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  const std::string fifo = (dir_ / "mesh.glb").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string scene = Write("m.yaml", Minimal("render:\n  mesh: mesh.glb\n"));
  std::string err;
  EXPECT_EQ(Run("render " + scene + " --frame 0 --out " + (dir_ / "x.png").string(), &err), 1);
  EXPECT_HAS(err, scene + ":13:9: render.mesh: " + fifo +
                      ": cannot open glTF file (it is not a regular file (a FIFO))");
  // softpipe offers no multisampling: the scene's msaa_samples is named.
  const std::string paper = std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml";
  EXPECT_EQ(Run("render " + paper + " --set render.msaa_samples=4 --frame 0 --out " +
                    (dir_ / "y.png").string(),
                &err, "GALLIUM_DRIVER=softpipe"),
            1);
  EXPECT_HAS(err, "--set: render.msaa_samples: expected at most 1 (GL_MAX_SAMPLES of softpipe");
}

// Item 14: a Mesa environment that would crash libOSMesa is refused with a message.
TEST_F(InputLimits, MesaEnvironmentIsCheckedFirst) {
  struct Case {
    const char* var;
    const char* value;
    const char* message;
  };
  for (const Case& c :
       {Case{"GALLIUM_DRIVER", "bogus", "is not a driver of libOSMesa"},
        Case{"LP_NATIVE_VECTOR_WIDTH", "7", "expected 128 or 256"},
        Case{"MESA_GLSL_VERSION_OVERRIDE", "100", "expected 330 or higher"},
        Case{"MESA_GL_VERSION_OVERRIDE", "bogus", "expected 3.3 or higher"},
        Case{"MESA_EXTENSION_OVERRIDE", "-GL_ARB_framebuffer_object", "disables GL extensions"}}) {
    const char* old = std::getenv(c.var);
    const std::string saved = old ? old : "";
    ::setenv(c.var, c.value, 1);
    const std::string e = CheckOsMesaEnvironment();
    if (old)
      ::setenv(c.var, saved.c_str(), 1);
    else
      ::unsetenv(c.var);
    EXPECT_HAS(e, std::string(c.var) + "='" + c.value + "' ");
    EXPECT_HAS(e, c.message);
  }
  for (const char* d : {"llvmpipe", "softpipe"}) {
    ::setenv("GALLIUM_DRIVER", d, 1);
    EXPECT_EQ(CheckOsMesaEnvironment(), "") << d;
  }
  ::unsetenv("GALLIUM_DRIVER");
  if (!std::getenv("MVRP_EXE")) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  std::string err;
  EXPECT_EQ(
      Run("render --frame 0 --out " + (dir_ / "x.png").string(), &err, "GALLIUM_DRIVER=bogus"), 1);
  EXPECT_EQ(err,
            "mvrp render: OSMesa: GALLIUM_DRIVER='bogus' is not a driver of libOSMesa (expected "
            "llvmpipe or softpipe, or unset it)\n");
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

// Item 15: echoed values are cut and escaped; merge keys and unknown keys say "unknown key".
TEST_F(InputLimits, MessagesCutAndEscapeWhatTheyEcho) {
  Write("wide.csv", "0,80,60,0,0," + std::string(10 << 20, '7') + "x\n");
  const std::string wide = Error(Minimal("", "trajectory:\n  csv: wide.csv\n"));
  EXPECT_LT(wide.size(), 400u) << wide.substr(0, 400);
  EXPECT_HAS(wide, "...(10485761 bytes)");
  const std::string esc = Error(Minimal("\x1b[2Jcolour: red\n"));
  EXPECT_HAS(esc, "\\x1b[2Jcolour: unknown key");
  EXPECT_EQ(esc.find('\x1b'), std::string::npos);
  EXPECT_HAS(Error(Minimal("defaults: &d {t1_px: 3}\nestimator:\n  <<: *d\n")),
             "estimator.<<: unknown key (YAML merge keys are not supported; write the keys out)");
  EXPECT_HAS(Error(Minimal("estimator:\n  bogus: [1, 2]\n")),
             "s.yaml:13:3: estimator.bogus: unknown key (expected one of");
  EXPECT_HAS(Error(Minimal("detectors:\n  harris:\n    bogus: {a: 1}\n")),
             "s.yaml:14:5: detectors.harris.bogus: unknown key (expected one of");
  EXPECT_HAS(Error(Minimal(), {"estimator.max_iterations=3000000000"}),
             "estimator.max_iterations: expected an integer >= 1 for max_iterations, got "
             "3000000000");
  EXPECT_EQ(ShownText(std::string(100, 'a'), 10), "aaaaaaaaaa...(100 bytes)");
  EXPECT_EQ(ShownText("\xc3\xa9\x1b\x7f\xff\\"), "\xc3\xa9\\x1b\\x7f\\xff\\\\");
}

// Item 15: an unknown command is named as such.
TEST_F(InputLimits, UnknownCommandIsNamed) {
  if (!std::getenv("MVRP_EXE")) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  std::string err;
  EXPECT_EQ(Run("bogus", &err), 2);
  EXPECT_EQ(err,
            "mvrp: unknown command 'bogus' (expected one of scene, truth, render, sweep, estimate, "
            "run, compare, options, view; see mvrp --help)\n");
}

// Found by fuzz_scene: yaml-cpp's LoadAll never returns on this malformed file (it builds null
// documents without end); the loader parses two documents at most.
TEST(YamlDocuments, MalformedDocumentsEndTheLoad) {
  Scene s;
  const std::string e = LoadScene(
      std::string(MVRP_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_scene/regress_loadall_loop.yaml", &s);
  EXPECT_NE(e.find("a second YAML document"), std::string::npos) << e;
}

}  // namespace
}  // namespace mvrp
