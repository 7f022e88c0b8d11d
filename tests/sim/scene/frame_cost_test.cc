// What a frame costs (sim/scene/frame_cost.h, issue 21 item 15): large frames are announced and
// frames that cannot fit in memory are refused before anything is drawn.
#include "sim/scene/frame_cost.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace mvrp {
namespace {

Scene Paper() {
  Scene s;
  EXPECT_EQ(LoadScene(std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml", &s), "");
  return s;
}

double MemTotal() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  in >> key >> kb;
  return key == "MemTotal:" ? kb * 1024 : 0;
}

TEST(FrameCost, ThePapersFrameIsQuietAndLargeFramesAreAnnounced) {
  Scene s = Paper();
  EXPECT_EQ(FrameCostWarning(s), "");
  EXPECT_EQ(CheckFrameCostFits(s), "");
  // MSAA 2 costs what MSAA 4 does (llvmpipe allocates 4 samples); MSAA 1 none of it.
  Scene m2 = s, m1 = s;
  m2.render.msaa_samples = 2;
  m1.render.msaa_samples = 1;
  EXPECT_EQ(EstimateFrameCost(m2).bytes, EstimateFrameCost(s).bytes);
  EXPECT_LT(EstimateFrameCost(m1).bytes, EstimateFrameCost(s).bytes);
  Scene big = s;
  big.intrinsics = Intrinsics::FromHorizontalFov(8192, 8192, 55);
  big.render.msaa_samples = 1;
  const std::string w = FrameCostWarning(big);
  EXPECT_NE(w.find("8192x8192 frames need about 5.7 GB of memory"), std::string::npos) << w;
  // 16384 rolling-shutter bands: about 1.4 ms each.
  Scene bands = s;
  bands.render.rolling_shutter.readout_s = 0.02;
  bands.render.rolling_shutter.bands = 16384;
  EXPECT_GT(EstimateFrameCost(bands).seconds, 20);
  EXPECT_NE(FrameCostWarning(bands), "");
}

TEST(FrameCost, FramesBeyondThisMachinesMemoryAreRefused) {
  const double total = MemTotal();
  if (total <= 0) GTEST_SKIP() << "no /proc/meminfo";
  Scene s = Paper();
  // A square image whose estimate is twice the machine's memory (not a loadable scene: the loader
  // caps the samples; the check itself is what is tested).
  int side = 1024;
  while (true) {
    s.intrinsics = Intrinsics::FromHorizontalFov(side, side, 55);
    if (EstimateFrameCost(s).bytes > 2 * total) break;
    side *= 2;
  }
  const std::string e = CheckFrameCostFits(s);
  EXPECT_NE(e.find("more than this machine's"), std::string::npos) << e;
  EXPECT_NE(e.find("camera: " + std::to_string(side) + "x" + std::to_string(side)),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace mvrp
