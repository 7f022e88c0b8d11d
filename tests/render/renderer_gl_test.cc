// The renderer on llvmpipe (OSMesa): geometry exact to the imaging model, occlusion, determinism,
// orientation, depth.
#include "render/renderer.h"

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "sim/scene/scene.h"
#include "sim/scene/scene_renderer.h"
#include "sim/scene/truth.h"
#include "vision/v_channel.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;
const std::string kPaper = std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml";

Scene PaperScene() {
  Scene s;
  EXPECT_EQ(LoadScene(kPaper, &s), "");
  return s;
}

// Intensity centroid of the beacon light alone: the frame with beacons minus the same frame
// without, summed over the three channels, in a window around `guess`.
Eigen::Vector2d LightCentroid(const cv::Mat& with, const cv::Mat& without,
                              const Eigen::Vector2d& guess, int half = 7, double* mass = nullptr) {
  double sw = 0, su = 0, sv = 0;
  const int u0 = static_cast<int>(std::lround(guess.x())),
            v0 = static_cast<int>(std::lround(guess.y()));
  for (int v = std::max(0, v0 - half); v <= std::min(with.rows - 1, v0 + half); ++v)
    for (int u = std::max(0, u0 - half); u <= std::min(with.cols - 1, u0 + half); ++u) {
      double w = 0;
      for (int k = 0; k < 3; ++k) w += with.at<cv::Vec3b>(v, u)[k] - without.at<cv::Vec3b>(v, u)[k];
      sw += w;
      su += w * u;
      sv += w * v;
    }
  if (mass) *mass = sw;
  return sw > 0 ? Eigen::Vector2d(su / sw, sv / sw) : Eigen::Vector2d(-1, -1);
}

// Two renderers of the same scene, one without the beacon lights: their difference is the lights.
// (A SceneRenderer keeps a pointer to its scene: both scenes live here.)
struct LitAndUnlit {
  Scene scene, dark;
  std::unique_ptr<SceneRenderer> lit, unlit;
  std::string error;
  explicit LitAndUnlit(const Scene& s) : scene(s), dark(s) {
    dark.render.draw_beacons = false;
    lit = SceneRenderer::Create(scene, &error);
    if (lit) unlit = SceneRenderer::Create(dark, &error);
  }
  bool ok() const { return lit && unlit; }
};

class RendererGl : public ::testing::TestWithParam<int> {};

// For several poses, with and without MSAA: each visible beacon's light centroid lies within
// 0.1 px of its truth projection (the imaging model of estimator/, as `mvrp truth` prints it).
TEST_P(RendererGl, BeaconCentroidsMatchTruthProjection) {
  Scene scene = PaperScene();
  scene.render.msaa_samples = GetParam();
  scene.render.beacon.intensity = 0.5;  // no clipping at 255, so the centroid is the geometry's
  scene.render.sensor.noise_sigma = 0;
  LitAndUnlit r(scene);
  ASSERT_TRUE(r.ok()) << r.error;
  auto& lit = r.lit;
  auto& unlit = r.unlit;
  const std::vector<Pose> poses = {{0, 80, 60, 0, 0, 0},   {0, 45, 25, 0, 0, 0},
                                   {1.2, 62, 42, 6, 0, 0}, {-0.8, 58, 38, 0, 4, 0},
                                   {0.5, 66, 47, 0, 0, 8}, {2, 55, 36, -5, 3, -6}};
  int checked = 0;
  for (size_t p = 0; p < poses.size(); ++p) {
    RenderedFrame a, b;
    lit->Render(static_cast<int>(p), poses[p], &a);
    unlit->Render(static_cast<int>(p), poses[p], &b);
    const auto truth = FrameTruth(scene, poses[p], &a.beacon_visible);
    for (size_t i = 0; i < truth.size(); ++i) {
      EXPECT_NEAR((a.beacon_uv[i] - truth[i].uv).norm(), 0.0, 1e-9)
          << "renderer and imaging model agree";
      if (!truth[i].visible) continue;
      double mass = 0;
      const Eigen::Vector2d c = LightCentroid(a.rgb, b.rgb, truth[i].uv, 7, &mass);
      ASSERT_GT(mass, 50) << "pose " << p << " beacon " << i + 1 << " is drawn";
      EXPECT_LT((c - truth[i].uv).norm(), 0.1)
          << "pose " << p << " beacon " << i + 1 << " centroid " << c.transpose() << " truth "
          << truth[i].uv.transpose();
      ++checked;
    }
  }
  EXPECT_GE(checked, 35);
}

INSTANTIATE_TEST_SUITE_P(Msaa, RendererGl, ::testing::Values(0, 4));

// Lens distortion (issue 12): the distorted image is resampled from a pinhole render, and each
// light's centroid still lies within 0.1 px of the distorted truth projection, for a strong
// barrel lens (k1 = -0.3) and a pincushion lens with decentring.
TEST(RendererGlLens, DistortedBeaconCentroidsMatchTruthProjection) {
  for (const Distortion& d :
       {Distortion{-0.3, 0.1, 0, 0, 0}, Distortion{0.15, 0, 0.004, -0.003, 0}}) {
    Scene scene = PaperScene();
    scene.intrinsics.distortion = d;
    ASSERT_EQ(scene.intrinsics.Check(), "");
    scene.render.beacon.intensity = 0.5;
    scene.render.sensor.noise_sigma = 0;
    LitAndUnlit r(scene);
    ASSERT_TRUE(r.ok()) << r.error;
    int checked = 0;
    double worst = 0;
    const std::vector<Pose> poses = {
        {0, 80, 60, 0, 0, 0}, {0, 45, 25, 0, 0, 0}, {2, 55, 36, -5, 3, -6}, {-3, 50, 30, 8, 2, 5}};
    for (size_t p = 0; p < poses.size(); ++p) {
      RenderedFrame a, b;
      r.lit->Render(static_cast<int>(p), poses[p], &a);
      r.unlit->Render(static_cast<int>(p), poses[p], &b);
      ASSERT_EQ(a.rgb.cols, scene.intrinsics.width);
      ASSERT_EQ(a.rgb.rows, scene.intrinsics.height);
      ASSERT_EQ(a.depth.size(), a.rgb.size());
      const auto truth = FrameTruth(scene, poses[p], &a.beacon_visible);
      for (size_t i = 0; i < truth.size(); ++i) {
        if (!truth[i].visible) continue;
        double mass = 0;
        const Eigen::Vector2d c = LightCentroid(a.rgb, b.rgb, truth[i].uv, 7, &mass);
        ASSERT_GT(mass, 50) << "pose " << p << " beacon " << i + 1 << " is drawn";
        worst = std::max(worst, (c - truth[i].uv).norm());
        EXPECT_LT((c - truth[i].uv).norm(), 0.1)
            << "k1 " << d.k1 << " pose " << p << " beacon " << i + 1 << " centroid "
            << c.transpose() << " truth " << truth[i].uv.transpose();
        ++checked;
      }
    }
    EXPECT_GE(checked, 20);
    RecordProperty("worst_px_k1_" + std::to_string(d.k1), std::to_string(worst));
  }
  // The same scene without the lens gives other pixels (the lens is really in the image).
  Scene plain = PaperScene(), lens = PaperScene();
  lens.intrinsics.distortion.k1 = -0.3;
  lens.intrinsics.distortion.k2 = 0.1;
  std::string e;
  auto rp = SceneRenderer::Create(plain, &e), rl = SceneRenderer::Create(lens, &e);
  ASSERT_TRUE(rp && rl) << e;
  RenderedFrame fp, fl;
  rp->Render(0, plain.trajectory[35], &fp);
  rl->Render(0, lens.trajectory[35], &fl);
  EXPECT_GT(cv::norm(fp.rgb, fl.rgb, cv::NORM_L1), 1e5);
}

// Every `step`-th frame of the paper trajectory, with the tanker mesh `mesh` (relative to the
// source directory): each of the 7 beacons is visible, none hidden by the hull.
void ExpectAllBeaconsVisible(const std::string& mesh, size_t step) {
  Scene scene = PaperScene();
  scene.render.mesh = std::string(MVRP_SOURCE_DIR) + "/" + mesh;
  std::string err;
  auto r = SceneRenderer::Create(scene, &err);
  ASSERT_TRUE(r) << err;
  ASSERT_EQ(scene.beacons.size(), 7u);
  RenderedFrame f;
  for (size_t k = 0; k < scene.trajectory.size(); k += step) {
    r->Render(static_cast<int>(k), scene.trajectory[k], &f);
    for (size_t i = 0; i < scene.beacons.size(); ++i)
      EXPECT_TRUE(f.beacon_visible[i]) << mesh << " frame " << k << " beacon " << i + 1;
  }
}

TEST(RendererGlOcclusion, AllBeaconsVisibleAlongThePaperTrajectory) {
  ExpectAllBeaconsVisible("assets/tanker.glb", 5);
}

// The detailed asset (assets/make_tanker.py --detailed): its aerials, antennas and director-light
// housings hide no beacon on any frame.
TEST(RendererGlOcclusion, AllBeaconsVisibleWithTheDetailedTanker) {
  ExpectAllBeaconsVisible("assets/tanker_detailed.glb", 1);
}

TEST(RendererGlOcclusion, BeaconsBehindTheHullAreNotVisibleNorDrawn) {
  const Scene scene = PaperScene();
  LitAndUnlit r(scene);
  ASSERT_TRUE(r.ok()) << r.error;
  auto& lit = r.lit;
  auto& unlit = r.unlit;
  // Rolled 180°: the belly beacons face away from the camera, hidden by fuselage and wings.
  const Pose inverted{0, 70, 50, 0, 0, 180};
  RenderedFrame a, b;
  lit->Render(0, inverted, &a);
  unlit->Render(0, inverted, &b);
  const auto truth = FrameTruth(scene, inverted, &a.beacon_visible);
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_TRUE(truth[i].in_view) << "beacon " << i + 1 << " projects into the image";
    EXPECT_FALSE(truth[i].visible) << "beacon " << i + 1 << " is hidden";
  }
  cv::Mat diff;
  cv::absdiff(a.rgb, b.rgb, diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "hidden beacons are not drawn";
}

TEST(RendererGl, SameSeedSameBytesOtherSeedDiffers) {
  Scene scene = PaperScene();
  scene.render.sensor.noise_sigma = 2.0;
  std::string err;
  auto r1 = SceneRenderer::Create(scene, &err);
  ASSERT_TRUE(r1) << err;
  auto r2 = SceneRenderer::Create(scene, &err);
  ASSERT_TRUE(r2) << err;
  RenderedFrame a, b, c;
  r1->Render(10, scene.trajectory[10], &a);
  r2->Render(10, scene.trajectory[10], &b);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_EQ(0, std::memcmp(a.rgb.data, b.rgb.data, a.rgb.total() * a.rgb.elemSize()));
  EXPECT_EQ(0, std::memcmp(a.depth.data, b.depth.data, a.depth.total() * a.depth.elemSize()));
  Scene other = scene;
  other.sensor_seed = scene.sensor_seed + 1;
  auto r3 = SceneRenderer::Create(other, &err);
  ASSERT_TRUE(r3) << err;
  r3->Render(10, scene.trajectory[10], &c);
  EXPECT_NE(0, std::memcmp(a.rgb.data, c.rgb.data, a.rgb.total() * a.rgb.elemSize()));
  // The noise has the configured spread: a, c differ by two independent N(0, 2) draws.
  cv::Mat d;
  cv::Mat(a.rgb).convertTo(d, CV_32F);
  cv::Mat e;
  cv::Mat(c.rgb).convertTo(e, CV_32F);
  cv::Scalar mean, sd;
  cv::Mat diff = d - e;
  cv::meanStdDev(diff.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], 2.0 * std::sqrt(2.0), 0.3);
}

TEST(RendererGl, OrientationAtThePaperPoses) {
  const Scene scene = PaperScene();
  LitAndUnlit r(scene);
  ASSERT_TRUE(r.ok()) << r.error;
  auto& lit = r.lit;
  auto& unlit = r.unlit;
  for (int k : {0, 70}) {
    RenderedFrame a, b;
    lit->Render(k, scene.trajectory[k], &a);
    unlit->Render(k, scene.trajectory[k], &b);
    // Where the image shows the lights (guesses from truth, positions measured in the image).
    const auto truth = FrameTruth(scene, scene.trajectory[k], &a.beacon_visible);
    const Eigen::Vector2d b1 = LightCentroid(a.rgb, b.rgb, truth[0].uv);
    const Eigen::Vector2d b4 = LightCentroid(a.rgb, b.rgb, truth[3].uv);
    const Eigen::Vector2d b7 = LightCentroid(a.rgb, b.rgb, truth[6].uv);
    EXPECT_GT(b1.y(), b4.y()) << "nose beacon 1 below wing beacon 4, frame " << k;
    EXPECT_GT(b1.y(), b7.y()) << "nose beacon 1 below wing beacon 7, frame " << k;
    EXPECT_GT(b4.x(), scene.intrinsics.cx) << "beacon 4 right of centre, frame " << k;
    EXPECT_LT(b7.x(), scene.intrinsics.cx);
    // The V channel peaks at the lights (they are the brightest things in the frame).
    const cv::Mat v = VChannel(a.rgb);
    EXPECT_GE(v.at<uchar>(static_cast<int>(std::lround(truth[0].uv.y())),
                          static_cast<int>(std::lround(truth[0].uv.x()))),
              250);
  }
}

TEST(RendererGl, LinearDepthOfHullAndSky) {
  const Scene scene = PaperScene();
  std::string err;
  auto r = SceneRenderer::Create(scene, &err);
  ASSERT_TRUE(r) << err;
  RenderedFrame f;
  r->Render(0, scene.trajectory[0], &f);
  ASSERT_EQ(f.depth.type(), CV_32FC1);
  EXPECT_EQ(f.depth.at<float>(2, 2), 0.f) << "sky in the top-left corner";
  int on_hull = 0;
  for (size_t i = 0; i < scene.beacons.size(); ++i) {
    const int u = static_cast<int>(std::lround(f.beacon_uv[i].x()));
    const int v = static_cast<int>(std::lround(f.beacon_uv[i].y()));
    const float d = f.depth.at<float>(v, u);
    if (d == 0.f) continue;  // beacons 2 and 3 sit on the fuselage's limb: sky behind them
    ++on_hull;
    // The hull under each beacon lies just behind it (beacons sit 3 cm proud of the skin).
    EXPECT_NEAR(d, f.beacon_depth[i], 0.6) << "beacon " << i + 1;
    EXPECT_GT(d, f.beacon_depth[i] - kOcclusionToleranceM);
  }
  EXPECT_GE(on_hull, 5);
  EXPECT_NEAR(LinearDepth(0.0, 0.5, 5000.0), 0.5, 1e-9);
  EXPECT_EQ(LinearDepth(1.0, 0.5, 5000.0), 0.0);
}

// The CLI: missing OSMesa and unwritable outputs give one line, a non-zero exit, no files.
int RunCli(const std::string& cmd, std::string* err_line) {
  const fs::path err =
      fs::temp_directory_path() / ("mvrp_render_err_" + std::to_string(::getpid()));
  const int rc = std::system((cmd + " >/dev/null 2>" + err.string()).c_str());
  std::ifstream in(err);
  std::getline(in, *err_line);
  std::string more;
  EXPECT_FALSE(std::getline(in, more)) << "one line only: " << more;
  fs::remove(err);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(RenderCli, ErrorsAreOneLineAndLeaveNothing) {
  const char* exe = std::getenv("MVRP_EXE");
  if (!exe) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  const fs::path dir =
      fs::temp_directory_path() / ("mvrp_render_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string line;
  EXPECT_NE(RunCli("MVRP_OSMESA_LIBRARY=/nonexistent/libOSMesa.so " + std::string(exe) +
                       " render --frame 0 --out " + (dir / "a.png").string(),
                   &line),
            0);
  EXPECT_NE(line.find("OSMesa is not available"), std::string::npos) << line;
  EXPECT_NE(RunCli(std::string(exe) + " render --frame 0 --out /nonexistent/dir/a.png", &line), 0);
  EXPECT_NE(line.find("cannot write"), std::string::npos) << line;
  EXPECT_NE(
      RunCli(std::string(exe) + " render --frame 71 --out " + (dir / "a.png").string(), &line), 0);
  EXPECT_NE(line.find("frames 0..70"), std::string::npos) << line;
  // A scene whose mesh is broken.
  std::ofstream(dir / "junk.glb") << "junk";
  std::ifstream paper(kPaper);
  std::string text((std::istreambuf_iterator<char>(paper)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.rfind("\nrender:") + 1);  // the paper scene's own render section
  std::ofstream(dir / "s.yaml") << text << "render:\n  mesh: junk.glb\n";
  EXPECT_NE(RunCli(std::string(exe) + " render " + (dir / "s.yaml").string() + " --all --out " +
                       (dir / "frames").string(),
                   &line),
            0);
  EXPECT_NE(line.find("junk.glb: not a valid glTF 2.0 file"), std::string::npos) << line;
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"junk.glb", "s.yaml"})) << "nothing half-written";
  fs::remove_all(dir);
}

TEST(RenderCli, AllFramesWithTruthAndDepth) {
  const char* exe = std::getenv("MVRP_EXE");
  if (!exe) GTEST_SKIP() << "MVRP_EXE not set (run through ctest)";
  const fs::path dir =
      fs::temp_directory_path() / ("mvrp_render_all_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A three-frame scene keeps this quick.
  std::ifstream paper(kPaper);
  std::string text((std::istreambuf_iterator<char>(paper)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.find("trajectory:")) +
         "trajectory:\n  poses:\n    - [0, 80, 60, 0, 0, 0]\n    - [0, 60, 40, 0, 0, 0]\n"
         "    - [0, 45, 25, 0, 0, 0]\n" +
         text.substr(text.find("# GPS/INS"));
  text = text.substr(0, text.rfind("\nrender:") + 1);  // the paper scene's own render section
  std::ofstream(dir / "s.yaml") << text << "render:\n  mesh: " << MVRP_SOURCE_DIR
                                << "/assets/tanker.glb\n";
  std::string line;
  ASSERT_EQ(RunCli(std::string(exe) + " render " + (dir / "s.yaml").string() +
                       " --all --depth --out " + (dir / "out").string(),
                   &line),
            0)
      << line;
  for (const char* f : {"frame_0000.png", "frame_0002.png", "frame_0002_depth.png",
                        "frame_0002_depth.tiff", "truth.csv"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  // The 16-bit PNG saturates beyond 65.535 m; the float TIFF keeps metres exactly.
  const cv::Mat mm =
      cv::imread((dir / "out" / "frame_0002_depth.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat m =
      cv::imread((dir / "out" / "frame_0002_depth.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  ASSERT_EQ(m.type(), CV_32FC1);
  int hull = 0;
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) {
      const float d = m.at<float>(v, u);
      if (d <= 0) continue;
      ++hull;
      EXPECT_GT(d, 15.f);  // the boom is the nearest part, ~20 m
      EXPECT_LT(d, 80.f);
      EXPECT_NEAR(mm.at<uint16_t>(v, u), std::min(65535.0, std::round(d * 1000.0)), 1.0);
    }
  EXPECT_GT(hull, 1000) << "the tanker covers part of frame 2 (0, 45, 25)";
  std::ifstream truth(dir / "out" / "truth.csv");
  std::getline(truth, line);
  EXPECT_EQ(line, "frame,beacon,u,v,depth,visible");
  int rows = 0;
  while (std::getline(truth, line)) ++rows;
  EXPECT_EQ(rows, 3 * 7);
  // An existing non-empty DIR is refused without --force.
  EXPECT_NE(RunCli(std::string(exe) + " render " + (dir / "s.yaml").string() + " --all --out " +
                       (dir / "out").string(),
                   &line),
            0);
  EXPECT_NE(line.find("--force"), std::string::npos) << line;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mvrp
