// The scene loader's impairment keys (render.haze, glare, vignetting, bloom, auto_exposure,
// motion_blur, jpeg_quality, frame_rate_hz, lights, beacon_faults): defaults off, ranges checked,
// errors naming the file, line:column and key.
#include <gtest/gtest.h>

#include "sim/scene/scene.h"

namespace mvrp {
namespace {

const std::string kPaper = std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml";

std::string Error(const std::string& assignment) {
  Scene s;
  return LoadScene(kPaper, &s, {assignment});
}

TEST(ImpairmentScene, DefaultsAreOff) {
  Scene s;
  ASSERT_EQ(LoadScene(kPaper, &s), "");
  const RenderOptions& r = s.render;
  EXPECT_EQ(r.haze.visibility_m, 0);
  EXPECT_EQ(r.glare.veil + r.glare.sun_radiance + r.glare.flare, 0);
  EXPECT_EQ(r.vignetting.strength, 0);
  EXPECT_EQ(r.bloom.spill, 0);
  EXPECT_FALSE(r.auto_exposure.enabled);
  EXPECT_EQ(r.motion_blur.exposure_s, 0);
  EXPECT_EQ(r.jpeg_quality, 0);
  EXPECT_EQ(r.rolling_shutter.readout_s, 0);
  EXPECT_TRUE(r.lights.empty());
  EXPECT_TRUE(r.beacon_faults.empty());
}

TEST(ImpairmentScene, OutOfRangeValuesNameTheirKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render.motion_blur={exposure_s: 0.01, samples: 4}", "render.motion_blur.samples"},
      {"render.motion_blur={exposure_s: 0.5}", "render.motion_blur.exposure_s"},
      {"render.jpeg_quality=101", "render.jpeg_quality"},
      {"render.rolling_shutter={readout_s: 0.1}", "render.rolling_shutter.readout_s"},
      {"render.rolling_shutter={readout_s: 0.01, bands: 385}", "render.rolling_shutter.bands"},
      {"render.bloom={spill: 1.5}", "render.bloom.spill"},
      {"render.vignetting={strength: -0.1}", "render.vignetting.strength"},
      {"render.haze={visibility_m: -1}", "render.haze.visibility_m"},
      {"render.glare={halo_deg: 0}", "render.glare.halo_deg"},
      {"render.auto_exposure={min_gain: 2, max_gain: 1}", "render.auto_exposure.max_gain"},
      {"render.lights=[{color: [1, 0, 0]}]", "render.lights[0].position"},
      {"render.lights=[{position: [0, 0, 0], flash_hz: -1}]", "render.lights[0].flash_hz"},
      {"render.beacon_faults=[{beacon: 7}]", "render.beacon_faults[0].beacon"},
      {"render.beacon_faults=[{beacon: 1, mode: broken}]", "render.beacon_faults[0].mode"},
      {"render.haze={visibility: 100}", "render.haze.visibility"},
  };
  for (const auto& [assignment, key] : cases) {
    const std::string e = Error(assignment);
    EXPECT_NE(e.find(key), std::string::npos) << assignment << " -> " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(ImpairmentScene, ValuesAreRead) {
  Scene s;
  ASSERT_EQ(LoadScene(kPaper, &s,
                      {"render.beacon_faults=[{beacon: 3, mode: flicker, flicker_hz: 2, depth: "
                       "0.5}]",
                       "render.lights=[{position: [1, 2, 3], flash_hz: 1.2}]"}),
            "");
  ASSERT_EQ(s.render.beacon_faults.size(), 1u);
  EXPECT_EQ(s.render.beacon_faults[0].beacon, 3);
  EXPECT_FALSE(s.render.beacon_faults[0].failed);
  EXPECT_EQ(s.render.beacon_faults[0].depth, 0.5);
  ASSERT_EQ(s.render.lights.size(), 1u);
  EXPECT_EQ(s.render.lights[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.render.lights[0].flash_hz, 1.2);
}

}  // namespace
}  // namespace mvrp
