// Camera calibration files (sim/calibration.h): OpenCV FileStorage and ROS camera_info give the
// same camera; bad files are one located line.
#include "sim/scene/calibration.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "sim/scene/scene.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;

class CameraCalibration : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mvrp_calib_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

TEST_F(CameraCalibration, OpenCvAndRosFormatsGiveTheSameCamera) {
  // Written by OpenCV itself.
  const std::string cvfile = (dir_ / "cv.yaml").string();
  {
    cv::FileStorage fs(cvfile, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 500, 0, 321.5, 0, 502, 239.25, 0, 0, 1);
    fs << "distortion_coefficients" << (cv::Mat_<double>(1, 5) << -0.2, 0.05, 0.001, -0.002, 0.01);
  }
  const std::string ros = Write("ros.yaml", R"(image_width: 640
image_height: 480
camera_name: receiver
camera_matrix:
  rows: 3
  cols: 3
  data: [500, 0, 321.5, 0, 502, 239.25, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.2, 0.05, 0.001, -0.002, 0.01]
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
)");
  Intrinsics a, b;
  ASSERT_EQ(LoadCameraCalibration(cvfile, &a), "");
  ASSERT_EQ(LoadCameraCalibration(ros, &b), "");
  for (const Intrinsics* k : {&a, &b}) {
    EXPECT_EQ(k->width, 640);
    EXPECT_EQ(k->height, 480);
    EXPECT_EQ(k->fx, 500);
    EXPECT_EQ(k->fy, 502);
    EXPECT_EQ(k->cx, 321.5);
    EXPECT_EQ(k->cy, 239.25);
    EXPECT_EQ(k->distortion.k1, -0.2);
    EXPECT_EQ(k->distortion.k2, 0.05);
    EXPECT_EQ(k->distortion.p1, 0.001);
    EXPECT_EQ(k->distortion.p2, -0.002);
    EXPECT_EQ(k->distortion.k3, 0.01);
  }
}

TEST_F(CameraCalibration, BadFilesAreOneLineNamingTheKey) {
  Intrinsics k;
  const auto err = [&](const std::string& name, const std::string& text) {
    const std::string e = LoadCameraCalibration(Write(name, text), &k);
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    return e;
  };
  EXPECT_NE(err("a.yaml", "image_width: 640\nimage_height: 480\n").find("camera_matrix: expected"),
            std::string::npos);
  EXPECT_NE(err("b.yaml",
                "image_width: 640\nimage_height: 480\ncamera_matrix: {data: [500, 3, 320, 0, 500, "
                "240, 0, 0, 1]}\n")
                .find("no skew"),
            std::string::npos);
  EXPECT_NE(err("c.yaml",
                "image_width: 640\nimage_height: 480\ncamera_matrix: {data: [500, 0, 320, 0, 500, "
                "240, 0, 0, 1]}\ndistortion_model: equidistant\n")
                .find("distortion_model: expected"),
            std::string::npos);
  EXPECT_NE(err("d.yaml",
                "image_width: 640\nimage_height: 480\ncamera_matrix: {data: [500, 0, 320, 0, 500, "
                "240, 0, 0, 1]}\ndistortion_coefficients: {data: [-0.95, 0, 0, 0, 0]}\n")
                .find("folds over"),
            std::string::npos);
  EXPECT_NE(LoadCameraCalibration((dir_ / "none.yaml").string(), &k).find("none.yaml"),
            std::string::npos);
}

TEST(CalibrationScene, TheWideAngleSceneReadsItsLensFromAnOpenCvFile) {
  Scene s;
  ASSERT_EQ(LoadScene(std::string(MVRP_SOURCE_DIR) + "/scenes/wide_angle_lens.yaml", &s), "");
  EXPECT_EQ(s.intrinsics.width, 512);
  EXPECT_EQ(s.intrinsics.distortion.k1, -0.3);
  EXPECT_EQ(s.intrinsics.distortion.k2, 0.1);
  EXPECT_NE(SceneToJson(s).find("\"k1\": -0.3"), std::string::npos);
  // A calibration file with another key beside it is refused (the file is the camera).
  Scene t;
  const std::string e = LoadScene(std::string(MVRP_SOURCE_DIR) + "/scenes/wide_angle_lens.yaml", &t,
                                  {"camera.width=640"});
  EXPECT_NE(e.find("camera.width: unknown key"), std::string::npos) << e;
}

}  // namespace
}  // namespace mvrp
