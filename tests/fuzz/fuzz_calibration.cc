// libFuzzer target: the camera calibration reader (mvrp::ReadCalibration), both formats: an
// input starting "%YAML:" goes through OpenCV's FileStorage, any other through yaml-cpp as a ROS
// camera_info. Any input must give a calibration that passes mvrp::CheckCalibration (and can
// undistort points) or a one-line error naming the file, never a crash, a leak, a hang or a huge
// allocation.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/scene/calibration.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = mvrp_fuzz::TempDir() + "/camera.yaml";
  mvrp_fuzz::WriteFile(path, data, size);
  mvrp::Calibration c;
  const std::string err = mvrp::ReadCalibration(path, &c);
  if (err.empty()) {
    // What was accepted is a usable camera: the one check passes again, and points undistort.
    if (!mvrp::CheckCalibration(c).empty()) std::abort();
    std::vector<Eigen::Vector2d> pts = {{0.5 * c.intrinsics.width, 0.5 * c.intrinsics.height},
                                        {0, 0}};
    mvrp::UndistortToPinhole(c, &pts);
  } else if (err.find('\n') != std::string::npos || err.rfind(path, 0) != 0) {
    std::abort();  // one line, naming the file
  }
  mvrp::Intrinsics k;
  (void)mvrp::LoadCameraCalibration(path, &k);  // the scene's path through the same reader
  unlink(path.c_str());
  return 0;
}
