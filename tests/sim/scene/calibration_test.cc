// Camera calibration files (sim/calibration.h): OpenCV FileStorage and ROS camera_info give the
// same camera; bad files are one located line.
#include "sim/scene/calibration.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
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

// Found by tests/fuzz/fuzz_calibration (seeds corpus/fuzz_calibration/regress_*.yaml): an OpenCV
// file whose top level is a sequence made cv::FileStorage::operator[] throw (assert isMap()) out
// of ReadCalibration, ending the process, as did the std::length_error OpenCV's parser throws on
// an indented line starting with ':'; some layouts made OpenCV's parser loop forever; a ROS value
// holding a line break, or a yaml-cpp message holding the byte it choked on, was quoted raw, so the
// error was two lines; an opencv-matrix of "cols: 2000000000" made OpenCV allocate 16 GB. Each is
// now one located line.
TEST_F(CameraCalibration, MalformedFilesGiveOneLineNotACrash) {
  const auto err = [&](const std::string& name, const std::string& text) {
    const std::string p = Write(name, text);
    Calibration c;
    const std::string e = ReadCalibration(p, &c);
    EXPECT_EQ(e.rfind(p + ":", 0), 0u) << e;
    EXPECT_EQ(e.find_first_of("\r\n"), std::string::npos) << e;
    Intrinsics k;
    EXPECT_EQ(LoadCameraCalibration(p, &k), e);
    return e.substr(std::min(e.size(), p.size() + 1));
  };
  const std::string first_key =
      "expected the first key (image_width, image_height, camera_matrix or "
      "distortion_coefficients) at the start of its line: the top level is a block map, got ";
  EXPECT_EQ(err("cv_seq.yaml", "%YAML:1.0\n- 1\n"), "2:1: " + first_key + "'- 1'");
  EXPECT_EQ(err("cv_dash.yaml", "%YAML:1.0\n--2\n"), "2:1: " + first_key + "'--2'");
  // OpenCV's parser throws std::length_error on an indented line starting with ':'.
  EXPECT_EQ(
      err("cv_empty_key.yaml", "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   : d\n"),
      "4:4: expected a key before ':' (an OpenCV FileStorage YAML file has no empty keys), got "
      "'   : d'");
  // ... and loops forever when, after the top-level map, it lands on a '-' that does not start
  // "---": after an indented top level that ends at "----", or after "...". (Each ran forever.)
  EXPECT_EQ(err("cv_hang_indented.yaml", "%YAML:1.0\n M: 1\n----\n#\n"),
            "2:2: " + first_key + "' M: 1'");
  EXPECT_EQ(err("cv_hang_dots.yaml", "%YAML:1.0\nimage_width: 1\n...\n-\n#\n"),
            "4:1: expected nothing but comments after '...' (the end of the document), got '-'");
  EXPECT_EQ(err("cv_two_docs.yaml", "%YAML:1.0\n---\nimage_width: 1\n---\n- 1\n"),
            "4:1: expected '---' alone on its line, once, before the first key (one document), got "
            "'---'");
  // cv::read allocates rows x cols before reading the data: 16 GB for this 300-byte file. The size
  // is checked first.
  std::string wide;
  {
    std::ifstream in(std::string(MVRP_SOURCE_DIR) + "/scenes/cameras/wide_angle_opencv.yaml");
    wide.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t cols = wide.find("cols: 5");
  ASSERT_NE(cols, std::string::npos);
  EXPECT_EQ(err("cv_huge.yaml", wide.replace(cols, 7, "cols: 2000000000")),
            "12:1: distortion_coefficients: cols: expected a whole number in 1..14");
  EXPECT_NE(err("cv_sizes.yaml",
                "%YAML:1.0\nimage_width: 64\nimage_height: 48\ncamera_matrix: !!opencv-nd-matrix\n"
                "  sizes: [3, 3]\n  dt: d\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n")
                .find("camera_matrix: expected a 2-D opencv-matrix"),
            std::string::npos);
  // Matrices that are not matrices: OpenCV's own asserts become the key's error.
  EXPECT_NE(
      err("cv_seq_k.yaml", "%YAML:1.0\nimage_width: 64\nimage_height: 48\ncamera_matrix: [1, 2]\n")
          .find("camera_matrix: expected"),
      std::string::npos);
  // yaml-cpp reads "\xff\0" as UTF-16 and reports the line break as an "unknown escape
  // character", raw, in its message.
  EXPECT_EQ(err("ros_utf16.yaml", std::string("\xff\0\n", 3)),
            "2:1: malformed YAML: unknown escape character: \\x0a");
  EXPECT_EQ(err("ros_nl_width.yaml", "image_width: \"a\\nb\"\n"),
            "1:14: image_width: expected a positive whole number of pixels, got 'a\\x0ab'");
  EXPECT_NE(err("ros_nl_model.yaml",
                "image_width: 640\nimage_height: 480\ncamera_matrix: {data: [500, 0, 320, 0, 500, "
                "240, 0, 0, 1]}\ndistortion_model: \"x\\ny\"\n")
                .find("distortion_model: expected plumb_bob or rational_polynomial, got 'x\\x0ay'"),
            std::string::npos);
}

// Issue 21 item 7: `mvrp run --calibration` (ReadCalibration) and `camera.calibration` in a scene
// (LoadCameraCalibration) refuse the same cameras, each with one line naming the key: non-finite
// or absurd numbers, a camera outside the scene's camera ranges, and lenses that fold over.
TEST_F(CameraCalibration, OneCheckForTheRunAndTheScene) {
  const auto opencv = [&](const std::string& name, double fx, double cx,
                          const std::vector<double>& d) {
    const std::string p = (dir_ / name).string();
    cv::FileStorage fs(p, cv::FileStorage::WRITE);
    fs << "image_width" << 512 << "image_height" << 384;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, 491.8, 192, 0, 0, 1);
    fs << "distortion_coefficients" << cv::Mat(d, true).reshape(1, 1);
    return p;
  };
  struct Case {
    std::string name;
    double fx, cx;
    std::vector<double> d;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"inf_fx.yaml", INFINITY, 256, {0, 0, 0, 0, 0}, "camera_matrix: fx: expected a focal length"},
      {"big_fx.yaml", 1e300, 256, {0, 0, 0, 0, 0}, "camera_matrix: fx: expected a focal length"},
      {"tiny_fx.yaml", 1e-300, 256, {0, 0, 0, 0, 0}, "camera_matrix: fx: expected a focal length"},
      {"far_cx.yaml",
       491.8,
       5000,
       {0, 0, 0, 0, 0},
       "camera_matrix: cx: expected a principal point"},
      {"big_k.yaml", 491.8, 256, {1e300, 0, 0, 0, 0}, "coefficient 1: expected a finite number"},
      {"inf_k.yaml", 491.8, 256, {0, INFINITY, 0, 0, 0}, "coefficient 2: expected a finite number"},
      // k1 = -0.8 with the paper's 55-degree lens: r (1 - 0.8 r^2) turns back at r = 0.645, 211 px
      // from the centre, inside the 320 px to the corners.
      {"fold_08.yaml", 491.8, 256, {-0.8, 0, 0, 0, 0}, "folds over"},
      {"fold_2.yaml", 491.8, 256, {-2, 0, 0, 0, 0}, "folds over"},
      // The rational model (8 coefficients), which only `mvrp run` takes, is checked too.
      {"fold_rational.yaml", 491.8, 256, {0, 0, 0, 0, 0, 2.5, 0, 0}, "folds over"},
  };
  for (const Case& c : cases) {
    const std::string p = opencv(c.name, c.fx, c.cx, c.d);
    Calibration cal;
    const std::string run = ReadCalibration(p, &cal);
    EXPECT_NE(run.find(c.expect), std::string::npos) << c.name << ": " << run;
    EXPECT_EQ(run.rfind(p + ":", 0), 0u) << run;
    EXPECT_EQ(run.find('\n'), std::string::npos) << run;
    Intrinsics k;
    const std::string scene = LoadCameraCalibration(p, &k);
    EXPECT_NE(scene.find(c.expect), std::string::npos) << c.name << ": " << scene;
  }
  // The shipped wide-angle lens (k1 = -0.3, k2 = 0.1) and a plain pinhole pass both.
  Calibration cal;
  EXPECT_EQ(ReadCalibration(std::string(MVRP_SOURCE_DIR) + "/scenes/cameras/wide_angle_opencv.yaml",
                            &cal),
            "");
  EXPECT_EQ(ReadCalibration(opencv("pinhole.yaml", 491.8, 256, {0, 0, 0, 0, 0}), &cal), "");
}

// The fold check against an independent computation: for a purely radial lens, r (1 + k1 r^2)
// grows while 1 + 3 k1 r^2 > 0, i.e. up to r* = 1/sqrt(-3 k1); the image needs 1.2 x its corner
// radius. Lenses just inside and just outside that bound are told apart.
TEST(LensFold, AgreesWithTheRadialMapsTurningPoint) {
  Calibration c;
  c.intrinsics.width = 512;
  c.intrinsics.height = 384;
  c.intrinsics.fx = c.intrinsics.fy = 491.8;
  c.intrinsics.cx = 256;
  c.intrinsics.cy = 192;
  const double corner = std::hypot(256.5 / 491.8, 192.5 / 491.8);
  // The distorted radius at the turning point must reach 1.2 x corner: r*(1 + k1 r*^2) = 2/3 r*.
  // So the largest k1 magnitude that passes solves (2/3) / sqrt(-3 k1) = 1.2 corner.
  const double k_edge = -std::pow(2.0 / 3.0 / (1.2 * corner), 2) / 3.0;
  c.distortion = {k_edge * 0.97, 0, 0, 0, 0};
  EXPECT_EQ(CheckLensDoesNotFold(c), "");
  c.distortion = {k_edge * 1.03, 0, 0, 0, 0};
  EXPECT_NE(CheckLensDoesNotFold(c).find("folds over"), std::string::npos);
}

// Issue 21 item 11: the calibration is read through the one bounded reader: a FIFO, a device, a
// directory or a huge sparse file is refused before it is read (no hang, no gigabytes).
TEST_F(CameraCalibration, SpecialAndHugeFilesAreRefusedUnread) {
  Calibration cal;
  const std::string fifo = (dir_ / "fifo.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(ReadCalibration(fifo, &cal),
            fifo + ": cannot read the calibration file (it is not a regular file (a FIFO))");
  EXPECT_EQ(ReadCalibration("/dev/zero", &cal),
            "/dev/zero: cannot read the calibration file (it is not a regular file (a character "
            "device))");
  EXPECT_EQ(ReadCalibration(dir_.string(), &cal),
            dir_.string() + ": cannot read the calibration file (it is a directory)");
  const std::string sparse = (dir_ / "sparse.yaml").string();
  { std::ofstream(sparse).close(); }
  fs::resize_file(sparse, std::uintmax_t{1} << 30);
  EXPECT_NE(ReadCalibration(sparse, &cal).find("more than the 1 MiB limit"), std::string::npos);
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
