// The impairments through the whole renderer (llvmpipe): motion blur conserves each light's energy,
// haze pulls the hull toward the airlight and dims the lights by the transmittance, a strobe is lit
// at its rate, a failed beacon is neither drawn nor visible in the truth while a flickering one is,
// auto-exposure gives frame K the same bytes alone as in a run from frame 0, and a scene with all
// impairments gives the same bytes for the same seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/auto_exposure.h"
#include "render/haze.h"
#include "render/renderer.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_renderer.h"
#include "sim/scene/truth.h"

namespace mvrp {
namespace {

const std::string kPaper = std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml";

Scene Load(const std::string& file, const std::vector<std::string>& overrides = {}) {
  Scene s;
  EXPECT_EQ(LoadScene(file, &s, overrides), "");
  return s;
}

// Sum of (with - without) over all channels in a window, in DN.
double Mass(const cv::Mat& with, const cv::Mat& without, const Eigen::Vector2d& at, int half) {
  double m = 0;
  const int u0 = static_cast<int>(std::lround(at.x())), v0 = static_cast<int>(std::lround(at.y()));
  for (int v = std::max(0, v0 - half); v <= std::min(with.rows - 1, v0 + half); ++v)
    for (int u = std::max(0, u0 - half); u <= std::min(with.cols - 1, u0 + half); ++u)
      for (int k = 0; k < 3; ++k)
        m += double(with.at<cv::Vec3b>(v, u)[k]) - double(without.at<cv::Vec3b>(v, u)[k]);
  return m;
}

struct Frames {
  Scene lit, dark;
  std::unique_ptr<SceneRenderer> r_lit, r_dark;
  RenderedFrame f_lit, f_dark;
  explicit Frames(const Scene& s) : lit(s), dark(s) {
    dark.render.draw_beacons = false;
    std::string e;
    r_lit = SceneRenderer::Create(lit, &e);
    EXPECT_TRUE(r_lit) << e;
    r_dark = SceneRenderer::Create(dark, &e);
    EXPECT_TRUE(r_dark) << e;
  }
  void Render(int k) {
    r_lit->Render(k, lit.trajectory[k], &f_lit);
    r_dark->Render(k, dark.trajectory[k], &f_dark);
  }
};

TEST(ImpairmentsGl, MotionBlurConservesEachLightsEnergyAndSpreadsIt) {
  const std::vector<std::string> dim = {"render.beacon.intensity=0.3",
                                        "render.sensor.noise_sigma=0"};
  Frames sharp(Load(kPaper, dim));
  std::vector<std::string> blurred = dim;
  blurred.push_back("render.motion_blur.exposure_s=0.04");
  blurred.push_back("render.motion_blur.samples=9");
  Frames blur(Load(kPaper, blurred));
  ASSERT_TRUE(sharp.r_lit && blur.r_lit);
  const int k = 60;
  sharp.Render(k);
  blur.Render(k);
  int checked = 0;
  for (size_t b = 0; b < sharp.lit.beacons.size(); ++b) {
    if (!sharp.f_lit.beacon_visible[b]) continue;
    const Eigen::Vector2d uv = sharp.f_lit.beacon_uv[b];
    const double m_sharp = Mass(sharp.f_lit.rgb, sharp.f_dark.rgb, uv, 14);
    const double m_blur = Mass(blur.f_lit.rgb, blur.f_dark.rgb, uv, 14);
    EXPECT_NEAR(m_blur, m_sharp, 0.03 * m_sharp) << "beacon " << b;  // energy, within rounding
    ++checked;
  }
  EXPECT_GE(checked, 5);
  // The blur moved light: the images of the lights differ.
  EXPECT_GT(cv::norm(sharp.f_lit.rgb, blur.f_lit.rgb, cv::NORM_L1), 1000.0);
  // Sub-frame poses are symmetric about the centre pose.
  const auto poses = SubframePoses(blur.lit, k, blur.lit.trajectory[k]);
  ASSERT_EQ(poses.size(), 8u);
  EXPECT_NEAR(poses[0].y + poses[7].y, 2 * blur.lit.trajectory[k].y, 1e-9);
  EXPECT_GT(poses[0].y, poses[7].y);  // the trajectory closes in y: earlier is farther
}

TEST(ImpairmentsGl, HazePullsTheHullTowardTheAirlightAndDimsTheLights) {
  const std::vector<std::string> dim = {"render.beacon.intensity=0.3"};
  Frames clear(Load(kPaper, dim));
  std::vector<std::string> hazy = dim;
  hazy.push_back("render.haze.visibility_m=300");
  hazy.push_back("render.haze.color=[0.9, 0.9, 0.9]");
  Frames haze(Load(kPaper, hazy));
  const int k = 35;
  clear.Render(k);
  haze.Render(k);
  // Hull pixel: nearer to 0.9 * 255 with haze.
  const Eigen::Vector2d uv = clear.f_lit.beacon_uv[0];
  const int u = static_cast<int>(uv.x()), v = static_cast<int>(uv.y()) - 12;
  ASSERT_GT(clear.f_dark.depth.at<float>(v, u), 0.f);
  const double air = 0.9 * 255;
  EXPECT_LT(std::abs(haze.f_dark.rgb.at<cv::Vec3b>(v, u)[1] - air),
            0.5 * std::abs(clear.f_dark.rgb.at<cv::Vec3b>(v, u)[1] - air));
  // Beacon light scaled by the transmittance at its distance.
  const Eigen::Vector3d pc =
      CameraFromTanker(clear.lit.trajectory[k], clear.lit.pitch_deg).block<3, 4>(0, 0) *
      clear.lit.beacons[0].homogeneous();
  const double t = HazeTransmittance(haze.lit.render.haze, pc.norm());
  ASSERT_LT(t, 0.7);
  const double m_clear = Mass(clear.f_lit.rgb, clear.f_dark.rgb, uv, 8);
  EXPECT_NEAR(Mass(haze.f_lit.rgb, haze.f_dark.rgb, uv, 8), t * m_clear, 0.05 * m_clear);
}

TEST(ImpairmentsGl, AStrobeIsLitAtItsRate) {
  // Light near beacon 1 on the belly, 5 flashes per second of 0.03 s, 25 frames per second: lit in
  // every 5th frame only.
  Scene s = Load(kPaper, {"render.frame_rate_hz=25", "render.draw_beacons=true",
                          "render.lights=[{position: [0, 10, -1.86], color: [1, 0, 0], "
                          "flash_hz: 5, flash_s: 0.03}]"});
  Scene off = s;
  off.render.lights.clear();
  std::string e;
  auto r = SceneRenderer::Create(s, &e);
  auto r_off = SceneRenderer::Create(off, &e);
  ASSERT_TRUE(r && r_off) << e;
  RenderedFrame f, f_off;
  std::vector<int> lit;
  for (int k = 0; k < 25; ++k) {
    r->Render(k, s.trajectory[k], &f);
    r_off->Render(k, s.trajectory[k], &f_off);
    if (cv::norm(f.rgb, f_off.rgb, cv::NORM_L1) > 100) lit.push_back(k);
    // Distractors are in no truth: the beacons' visibility is unchanged.
    EXPECT_EQ(f.beacon_visible, f_off.beacon_visible);
  }
  EXPECT_EQ(lit, (std::vector<int>{0, 5, 10, 15, 20}));
}

TEST(ImpairmentsGl, AFailedBeaconIsInvisibleAndUndrawnAFlickeringOneIsVisible) {
  Scene s = Load(kPaper, {"render.beacon_faults=[{beacon: 2, mode: failed}, {beacon: 4, mode: "
                          "flicker, flicker_hz: 3, depth: 1}]",
                          "render.beacon.intensity=0.3"});
  Frames fr(s);
  Frames ok(Load(kPaper, {"render.beacon.intensity=0.3"}));
  double min_mass = 1e9, max_mass = 0;
  for (int k = 0; k < 10; ++k) {
    fr.Render(k);
    ok.Render(k);
    const auto truth = FrameTruth(s, s.trajectory[k], &fr.f_lit.beacon_visible);
    EXPECT_FALSE(truth[2].visible);
    EXPECT_TRUE(truth[4].visible);
    EXPECT_TRUE(ok.f_lit.beacon_visible[2]);
    EXPECT_NEAR(Mass(fr.f_lit.rgb, fr.f_dark.rgb, ok.f_lit.beacon_uv[2], 6), 0.0, 1e-9);
    const double m = Mass(fr.f_lit.rgb, fr.f_dark.rgb, ok.f_lit.beacon_uv[4], 6);
    min_mass = std::min(min_mass, m);
    max_mass = std::max(max_mass, m);
  }
  EXPECT_GT(max_mass, 3 * min_mass + 10);  // it flickers
}

TEST(ImpairmentsGl, AutoExposureFrameAloneEqualsItsPlaceInTheRun) {
  Scene s = Load(std::string(MVRP_SOURCE_DIR) + "/scenes/night.yaml");
  ASSERT_TRUE(s.render.auto_exposure.enabled);
  std::string e;
  auto seq = SceneRenderer::Create(s, &e);
  auto alone = SceneRenderer::Create(s, &e);
  ASSERT_TRUE(seq && alone) << e;
  RenderedFrame f, g;
  cv::Mat first, eighth;
  for (int k = 0; k <= 8; ++k) {
    seq->Render(k, s.trajectory[k], &f);
    if (k == 0) first = f.rgb.clone();
  }
  eighth = f.rgb.clone();
  alone->Render(8, s.trajectory[8], &g);
  EXPECT_EQ(cv::norm(g.rgb, eighth, cv::NORM_INF), 0.0);
  // Going back to frame 0 restarts the loop.
  alone->Render(0, s.trajectory[0], &g);
  EXPECT_EQ(cv::norm(g.rgb, first, cv::NORM_INF), 0.0);
  // The loop raised the gain in the dark: frame 8 is brighter than frame 0.
  EXPECT_GT(cv::mean(eighth)[1], cv::mean(first)[1] + 1);
}

// Issue 21 item 15: frame K's auto-exposure gain is settled over a window of W frames, so frame
// K costs at most W + 1 renders, not K + 1. Checked against the loop over the whole history,
// computed here from the metered levels with the documented formula: within 1e-6 relative (the
// bound is exp(-20) times the start's log error), and identical for K <= W, where the window is the
// whole history. Out of order equals in order, byte for byte.
TEST(ImpairmentsGl, AutoExposureSettlesOverAWindowNotTheWholeHistory) {
  // tau = 0.02 s at 25 Hz: W = ceil(20 * 0.02 * 25) = 10.
  Scene s = Load(std::string(MVRP_SOURCE_DIR) + "/scenes/night.yaml",
                 {"render.auto_exposure.time_constant_s=0.02"});
  const AutoExposureOptions& ae = s.render.auto_exposure;
  const double dt = 1.0 / s.render.frame_rate_hz;
  ASSERT_EQ(AutoExposureWindow(ae, dt), 10);
  std::string e;
  auto seq = SceneRenderer::Create(s, &e);
  ASSERT_TRUE(seq) << e;
  RenderedFrame f;
  std::vector<double> metered, used;
  std::vector<cv::Mat> images;
  for (int k = 0; k <= 30; ++k) {
    seq->Render(k, s.trajectory[k], &f);
    metered.push_back(f.metered);
    used.push_back(f.exposure_gain);
    images.push_back(f.rgb.clone());
  }
  EXPECT_EQ(seq->renders(), 31);  // in order: one render a frame
  // The whole history, from gain 1 at frame 0.
  const double a = 1 - std::exp(-dt / ae.time_constant_s);
  double g = 1, worst = 0;
  for (int k = 0; k <= 30; ++k) {
    if (k <= 10)
      EXPECT_EQ(used[k], g) << k;
    else
      worst = std::max(worst, std::fabs(used[k] / g - 1));
    const double level = std::max(s.render.sensor.exposure * metered[k], 1e-9);
    const double wanted = std::clamp(ae.target / level, ae.min_gain, ae.max_gain);
    g = std::clamp(std::exp(std::log(g) + a * (std::log(wanted) - std::log(g))), ae.min_gain,
                   ae.max_gain);
  }
  EXPECT_LT(worst, 1e-6);
  // Frame 30 alone: at most W + 1 = 11 renders, and its bytes.
  auto alone = SceneRenderer::Create(s, &e);
  ASSERT_TRUE(alone) << e;
  RenderedFrame h;
  alone->Render(30, s.trajectory[30], &h);
  EXPECT_LE(alone->renders(), 11);
  EXPECT_EQ(h.exposure_gain, used[30]);
  EXPECT_EQ(cv::norm(h.rgb, images[30], cv::NORM_INF), 0.0);
}

TEST(ImpairmentsGl, RealisticDaySameSeedSameBytesOtherSeedDiffers) {
  const std::string day = std::string(MVRP_SOURCE_DIR) + "/scenes/realistic_day.yaml";
  Scene a = Load(day), b = Load(day), c = Load(day, {"render.sensor.seed=99"});
  std::string e;
  auto ra = SceneRenderer::Create(a, &e), rb = SceneRenderer::Create(b, &e),
       rc = SceneRenderer::Create(c, &e);
  ASSERT_TRUE(ra && rb && rc) << e;
  RenderedFrame fa, fb, fc;
  ra->Render(3, a.trajectory[3], &fa);
  rb->Render(3, b.trajectory[3], &fb);
  rc->Render(3, c.trajectory[3], &fc);
  EXPECT_EQ(cv::norm(fa.rgb, fb.rgb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(fa.rgb, fc.rgb, cv::NORM_INF), 0.0);
}

// Centroid of (with - without) in a window, over the three channels.
Eigen::Vector2d Centroid(const cv::Mat& with, const cv::Mat& without, const Eigen::Vector2d& at,
                         int half) {
  double sw = 0, su = 0, sv = 0;
  const int u0 = static_cast<int>(std::lround(at.x())), v0 = static_cast<int>(std::lround(at.y()));
  for (int v = v0 - half; v <= v0 + half; ++v)
    for (int u = u0 - half; u <= u0 + half; ++u)
      for (int k = 0; k < 3; ++k) {
        const double w = double(with.at<cv::Vec3b>(v, u)[k]) - without.at<cv::Vec3b>(v, u)[k];
        sw += w, su += w * u, sv += w * v;
      }
  return {su / sw, sv / sw};
}

TEST(ImpairmentsGl, RollingShutterDrawsEachRowAtItsReadoutTime) {
  // The tanker yawing 4 degrees per frame (100 deg/s) at 25 frames/s.
  const int k = 5;
  Scene s = Load(kPaper, {"render.beacon.intensity=0.4", "render.rolling_shutter.readout_s=0.04",
                          "render.rolling_shutter.bands=384",
                          "trajectory={segments: [{from: [0, 60, 40, 0, 0, 0], to: [0, 60, 40, 40, "
                          "0, 0], step: [0, 0, 0, 4, 0, 0]}]}"});
  Frames fr(s);
  fr.Render(k);
  const auto bands = RollingShutterPoses(s, k, s.trajectory[k]);
  ASSERT_EQ(bands.size(), 384u);
  const Intrinsics& K = s.intrinsics;
  int checked = 0;
  double max_shift = 0;
  for (size_t b = 0; b < s.beacons.size(); ++b) {
    if (!fr.f_lit.beacon_visible[b]) continue;
    // The projection at the pose of the row it lands on (two fixed-point steps).
    Eigen::Vector2d uv = fr.f_lit.beacon_uv[b];
    for (int it = 0; it < 3; ++it) {
      const int row = std::clamp(static_cast<int>(std::lround(uv.y())), 0, K.height - 1);
      const Eigen::Vector3d pc =
          (CameraFromTanker(bands[row], s.pitch_deg) * s.beacons[b].homogeneous()).head<3>();
      uv = Eigen::Vector2d(K.fx * pc.x() / pc.z() + K.cx, K.fy * pc.y() / pc.z() + K.cy);
    }
    const Eigen::Vector2d c = Centroid(fr.f_lit.rgb, fr.f_dark.rgb, uv, 7);
    EXPECT_LT((c - uv).norm(), 0.2) << "beacon " << b;
    max_shift = std::max(max_shift, (uv - fr.f_lit.beacon_uv[b]).norm());
    ++checked;
  }
  EXPECT_GE(checked, 5);
  EXPECT_GT(max_shift, 1.0);  // rows far from the middle moved (the middle row is the frame's)
}

TEST(ImpairmentsGl, ABeaconBehindTheBoomIsInvisibleAndUndrawn) {
  Scene s = Load(std::string(MVRP_SOURCE_DIR) + "/scenes/contact_boom.yaml",
                 {"render.beacon.intensity=0.3"});
  ASSERT_TRUE(s.boom.enabled);
  Frames fr(s);
  int hidden = 0;
  for (int k = 0; k < static_cast<int>(s.trajectory.size()); ++k) {
    fr.Render(k);
    const auto truth = FrameTruth(s, s.trajectory[k], &fr.f_lit.beacon_visible);
    const Pose& pose = s.trajectory[k];
    const auto parts =
        BoomTransforms(BoomPoseAt(s.boom, k, s.trajectory.size(), UavFromTanker(pose)));
    for (size_t b = 0; b < s.beacons.size(); ++b) {
      if (!truth[b].in_view || truth[b].visible) continue;
      ++hidden;
      // Hidden by the boom (the hull hides none along this trajectory), and no light drawn.
      EXPECT_EQ(Mass(fr.f_lit.rgb, fr.f_dark.rgb, fr.f_lit.beacon_uv[b], 3), 0.0) << k;
    }
    (void)parts;
  }
  EXPECT_GE(hidden, 2);  // the scene's sweep of the boom crosses beacons
}

TEST(ImpairmentsGl, TheBoomAtRestRendersAsTheOnePieceTanker) {
  Scene flat = Load(kPaper), boom = Load(kPaper, {"boom.follow=false"});
  ASSERT_TRUE(boom.boom.enabled);
  std::string e;
  auto a = SceneRenderer::Create(flat, &e), b = SceneRenderer::Create(boom, &e);
  ASSERT_TRUE(a && b) << e;
  RenderedFrame fa, fb;
  for (int k : {0, 70}) {
    a->Render(k, flat.trajectory[k], &fa);
    b->Render(k, boom.trajectory[k], &fb);
    EXPECT_EQ(cv::norm(fa.rgb, fb.rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(fa.depth, fb.depth, cv::NORM_INF), 0.0);
  }
}

}  // namespace
}  // namespace mvrp
