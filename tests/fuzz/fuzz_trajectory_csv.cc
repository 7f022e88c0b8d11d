// libFuzzer target: the trajectory CSV reader, through mvrp::LoadScene.
//
// Input: the bytes of traj.csv, referenced by a fixed minimal scene (`trajectory: {csv:
// traj.csv}`) in a temporary directory. Any input must give a trajectory or an error message.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/scene/scene.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

const std::string& ScenePath() {
  static const std::string path = [] {
    const std::string p = mvrp_fuzz::TempDir() + "/scene.yaml";
    const std::string yaml =
        "camera: {width: 64, height: 48, hfov_deg: 55}\n"
        "beacons: [[0, 1, 0], [1, 0, 0], [0, 0, 1]]\n"
        "trajectory: {csv: traj.csv}\n";
    mvrp_fuzz::WriteFile(p, yaml.data(), yaml.size());
    std::atexit([] { unlink(ScenePath().c_str()); });
    return p;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string& scene_path = ScenePath();
  const std::string csv = mvrp_fuzz::TempDir() + "/traj.csv";
  mvrp_fuzz::WriteFile(csv, data, size);
  mvrp::Scene scene;
  (void)mvrp::LoadScene(scene_path, &scene);
  unlink(csv.c_str());
  return 0;
}
