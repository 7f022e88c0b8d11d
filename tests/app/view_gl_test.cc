// The live viewer (`mvrp view`, sim/viewer.h) end to end: its screenshot mode under xvfb-run
// draws the overlays where the points are and leaves the rest of the rendered frame alone; without
// a display it says so in one line and exits 1; bad input is refused before any window opens.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/frame_source.h"
#include "sim/report/overlay.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_renderer.h"
#include "sim/scene/truth.h"
#include "vision/v_channel.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;
const std::string kPaper = std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml";

std::string Exe() {
  const char* e = std::getenv("MVRP_EXE");
  return e ? e : std::string(MVRP_BINARY_DIR) + "/sim/mvrp";
}

bool HaveXvfbRun() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

// Runs a shell command line; the exit status, and stderr's lines in *err.
int RunShell(const std::string& cmd, std::vector<std::string>* err) {
  const fs::path e = fs::temp_directory_path() / ("mvrp_view_err_" + std::to_string(::getpid()));
  const int rc = std::system((cmd + " >/dev/null 2>" + e.string()).c_str());
  err->clear();
  std::ifstream in(e);
  for (std::string line; std::getline(in, line);) err->push_back(line);
  fs::remove(e);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

bool Is(const cv::Vec3b& p, const cv::Scalar& c) {
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
}

// Pixels of colour c within [r0, r1] pixels of the centre.
int CountNear(const cv::Mat& img, const Eigen::Vector2d& uv, double r0, double r1,
              const cv::Scalar& c) {
  int n = 0;
  const int R = static_cast<int>(std::ceil(r1));
  const int u0 = static_cast<int>(std::lround(uv.x())), v0 = static_cast<int>(std::lround(uv.y()));
  for (int dv = -R; dv <= R; ++dv)
    for (int du = -R; du <= R; ++du) {
      const int u = u0 + du, v = v0 + dv;
      const double d = std::hypot(du, dv);
      if (u < 0 || v < 0 || u >= img.cols || v >= img.rows || d < r0 || d > r1) continue;
      n += Is(img.at<cv::Vec3b>(v, u), c);
    }
  return n;
}

// A truth ring around every visible beacon's projection (below the text bar), in a colour the
// rendered frame itself does not have there.
void ExpectTruthRings(const cv::Mat& shot, const cv::Mat& reference,
                      const std::vector<BeaconTruth>& truth, const OverlayStyle& style) {
  const int bar = style.bar_height_px;
  int rings = 0;
  for (const auto& t : truth) {
    if (!t.visible || t.uv.y() < bar + style.ring_radius_px + 2) continue;
    ++rings;
    EXPECT_GT(
        CountNear(shot, t.uv, style.ring_radius_px - 1.5, style.ring_radius_px + 1.5, style.truth),
        8)
        << "no truth ring at " << t.uv.transpose();
    EXPECT_EQ(CountNear(reference, t.uv, 0, style.ring_radius_px + 1.5, style.truth), 0)
        << "the rendered frame has the ring colour itself";
  }
  EXPECT_GE(rings, 3);
}

// An extracted-point dot at (most of) the detected points.
void ExpectPointDots(const cv::Mat& shot, const std::vector<Eigen::Vector2d>& points,
                     const OverlayStyle& style) {
  const int bar = style.bar_height_px;
  int dots = 0, below_bar = 0;
  for (const auto& p : points) {
    if (p.y() < bar + 3) continue;
    ++below_bar;
    dots += CountNear(shot, p, 0, 1.5, style.extracted) > 0;
  }
  EXPECT_GT(below_bar, 0);
  EXPECT_GE(dots * 4, below_bar * 3) << dots << " of " << below_bar << " points have a dot";
}

// The dark bar with the text.
void ExpectTextBar(const cv::Mat& shot, const OverlayStyle& style) {
  const int bar = style.bar_height_px;
  int dark = 0;
  for (int v = 0; v < bar; ++v)
    for (int u = 0; u < shot.cols; ++u) dark += Is(shot.at<cv::Vec3b>(v, u), style.bar);
  EXPECT_GT(dark, bar * shot.cols / 2);
}

// Away from every point the rendered frame shows through unchanged.
void ExpectUnchangedAwayFromPoints(const cv::Mat& shot, const cv::Mat& reference,
                                   const std::vector<BeaconTruth>& truth,
                                   const std::vector<Eigen::Vector2d>& points,
                                   const OverlayStyle& style) {
  const int bar = style.bar_height_px;
  int far = 0, same = 0;
  for (int v = bar; v < shot.rows; ++v)
    for (int u = 0; u < shot.cols; ++u) {
      const Eigen::Vector2d q(u, v);
      bool near = false;
      for (const auto& t : truth) near = near || (t.in_view && (t.uv - q).norm() < 12);
      for (const auto& p : points) near = near || (p - q).norm() < 12;
      if (near) continue;
      ++far;
      const cv::Vec3b a = shot.at<cv::Vec3b>(v, u), b = reference.at<cv::Vec3b>(v, u);
      same +=
          std::abs(a[0] - b[0]) <= 2 && std::abs(a[1] - b[1]) <= 2 && std::abs(a[2] - b[2]) <= 2;
    }
  EXPECT_GT(far, shot.rows * shot.cols / 2);
  EXPECT_GE(same, 0.99 * far) << same << " of " << far << " far pixels keep the rendered colours";
}

TEST(ViewGl, ScreenshotsDrawTheOverlaysWhereThePointsAre) {
  if (!HaveXvfbRun()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = fs::temp_directory_path() / ("mvrp_view_gl_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<std::string> err;
  const std::vector<int> frames = {0, 20, 40};
  ASSERT_EQ(RunShell("xvfb-run -a " + Exe() + " view " + kPaper +
                         " --detector fast --frames 0,20,40"
                         " --screenshot " +
                         dir.string(),
                     &err),
            0)
      << Joined(err);

  // The same frames rendered off-screen (OSMesa) with their truth and the detector's points (a
  // detector sees one frame; only the estimate depends on the chain).
  Scene scene;
  ASSERT_EQ(LoadScene(kPaper, &scene), "");
  std::string e;
  auto renderer = SceneRenderer::Create(scene, &e);
  ASSERT_TRUE(renderer) << e;
  auto chain = DetectorChain::Create(scene, "fast", PriorPose(scene, scene.trajectory[0]), &e);
  ASSERT_TRUE(chain) << e;
  const OverlayStyle style;
  for (int f : frames) {
    SCOPED_TRACE("frame " + std::to_string(f));
    char name[32];
    std::snprintf(name, sizeof name, "view_%04d.png", f);
    const cv::Mat shot = cv::imread((dir / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(shot.empty()) << (dir / name);
    ASSERT_EQ(shot.cols, scene.intrinsics.width);
    ASSERT_EQ(shot.rows, scene.intrinsics.height);

    RenderedFrame rendered;
    renderer->Render(f, scene.trajectory[f], &rendered);
    SourceFrame in;
    in.index = f;
    in.truth = FrameTruth(scene, scene.trajectory[f], &rendered.beacon_visible);
    in.v = VChannel(rendered.rgb);
    const auto& truth = in.truth;
    const std::vector<Eigen::Vector2d> points = chain->Step(in).extracted;
    cv::Mat reference;
    cv::cvtColor(rendered.rgb, reference, cv::COLOR_RGB2BGR);

    ExpectTruthRings(shot, reference, truth, style);
    ExpectPointDots(shot, points, style);
    ExpectTextBar(shot, style);
    ExpectUnchangedAwayFromPoints(shot, reference, truth, points, style);
  }
  fs::remove_all(dir);
}

TEST(ViewGl, WithoutADisplayItSaysSoInOneLineAndExitsOne) {
  const fs::path dir =
      fs::temp_directory_path() / ("mvrp_view_nodisp_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<std::string> err;
  EXPECT_EQ(RunShell("env -u DISPLAY -u WAYLAND_DISPLAY " + Exe() +
                         " view --frames 0 --screenshot " + dir.string(),
                     &err),
            1);
  ASSERT_EQ(err.size(), 1u) << Joined(err);
  EXPECT_EQ(err[0].rfind("mvrp view: no display (set DISPLAY or use xvfb-run)", 0), 0u) << err[0];
  EXPECT_FALSE(fs::exists(dir));
  for (const auto& entry : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(entry.path().filename().string().find("." + dir.filename().string() + ".partial"),
              std::string::npos);
}

TEST(ViewGl, BadInputIsRefusedBeforeAnyWindow) {
  std::vector<std::string> err;
  const std::string nodisp = "env -u DISPLAY -u WAYLAND_DISPLAY " + Exe() + " view ";
  EXPECT_EQ(RunShell(nodisp + "--detector nope", &err), 2);
  ASSERT_EQ(err.size(), 1u) << Joined(err);
  EXPECT_NE(err[0].find("unknown detector 'nope'"), std::string::npos) << err[0];
  EXPECT_EQ(RunShell(nodisp + "--frames 0,80 --screenshot /nonexistent/x", &err), 2);
  ASSERT_EQ(err.size(), 1u) << Joined(err);
  EXPECT_NE(err[0].find("--frames 0,80: out of range"), std::string::npos) << err[0];
  EXPECT_EQ(RunShell(nodisp + "--frames 0", &err), 2);
  ASSERT_EQ(err.size(), 1u) << Joined(err);
  EXPECT_NE(err[0].find("--frames needs --screenshot"), std::string::npos) << err[0];
}

}  // namespace
}  // namespace mvrp
