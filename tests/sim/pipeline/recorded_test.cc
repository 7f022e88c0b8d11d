// Recorded frames (issue 14 part 2): calibration files in both formats, undistortion to the pinhole
// K, truth poses from CSV and TUM, and bad frames skipped by name.
#include "sim/pipeline/recorded.h"
#include "sim/report/frames.h"
#include "sim/report/summary.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

namespace mvrp {
namespace {

namespace fs = std::filesystem;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("mvrp_recorded_" + name);
  std::ofstream(p) << text;
  return p.string();
}

const char* kRos =
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_name: cam\n"
    "camera_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [500, 0, 320.5, 0, 502, 240.25, 0, 0, 1]\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients:\n"
    "  rows: 1\n"
    "  cols: 5\n"
    "  data: [-0.2, 0.05, 0.001, -0.002, 0]\n";

TEST(Calibration, ReadsRosCameraInfo) {
  Calibration c;
  ASSERT_EQ(ReadCalibration(WriteTemp("ros.yaml", kRos), &c), "");
  EXPECT_EQ(c.format, "ros");
  EXPECT_EQ(c.intrinsics.width, 640);
  EXPECT_EQ(c.intrinsics.height, 480);
  EXPECT_EQ(c.intrinsics.fx, 500);
  EXPECT_EQ(c.intrinsics.fy, 502);
  EXPECT_EQ(c.intrinsics.cx, 320.5);
  EXPECT_EQ(c.intrinsics.cy, 240.25);
  EXPECT_EQ(c.distortion, (std::vector<double>{-0.2, 0.05, 0.001, -0.002, 0}));
  EXPECT_TRUE(c.HasDistortion());
}

TEST(Calibration, ReadsOpenCvFileStorage) {
  const std::string p = (fs::temp_directory_path() / "mvrp_recorded_cv.yaml").string();
  {
    cv::FileStorage fs(p, cv::FileStorage::WRITE);
    fs << "image_width" << 512 << "image_height" << 384;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 491.5, 0, 256, 0, 491.25, 192, 0, 0, 1);
    fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  }
  Calibration c;
  ASSERT_EQ(ReadCalibration(p, &c), "");
  EXPECT_EQ(c.format, "opencv");
  EXPECT_EQ(c.intrinsics.fx, 491.5);
  EXPECT_EQ(c.intrinsics.fy, 491.25);
  EXPECT_EQ(c.intrinsics.width, 512);
  EXPECT_FALSE(c.HasDistortion());
}

TEST(Calibration, ErrorsNameFileLineColumnAndKey) {
  Calibration c;
  std::string ros = kRos;
  ros.replace(ros.find("plumb_bob"), 9, "equidistant");
  const std::string a = WriteTemp("ros_bad_model.yaml", ros);
  EXPECT_EQ(ReadCalibration(a, &c),
            a + ":8:19: distortion_model: expected plumb_bob or rational_polynomial, got "
                "'equidistant'");
  ros = kRos;
  ros.replace(ros.find("502, 240.25"), 4, "0, 1,");
  const std::string b = WriteTemp("ros_bad_k.yaml", ros);
  EXPECT_NE(ReadCalibration(b, &c).find(b + ":5:3: camera_matrix: expected 9 values, got 10"),
            std::string::npos)
      << ReadCalibration(b, &c);
  const std::string d =
      WriteTemp("cv_no_k.yaml", "%YAML:1.0\n---\nimage_width: 10\nimage_height: 10\n");
  EXPECT_EQ(ReadCalibration(d, &c),
            d + ":1:1: camera_matrix: expected a 3x3 opencv-matrix (required)");
  const std::string e = WriteTemp("cv_bad_w.yaml", "%YAML:1.0\n---\nimage_width: -3\n");
  EXPECT_EQ(ReadCalibration(e, &c),
            e + ":3:1: image_width: expected a positive whole number of pixels");
}

// Points distorted by the calibration (cv::projectPoints) come back to their pinhole pixels.
TEST(Calibration, UndistortsToThePinholeK) {
  Calibration c;
  ASSERT_EQ(ReadCalibration(WriteTemp("ros2.yaml", kRos), &c), "");
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 500, 0, 320.5, 0, 502, 240.25, 0, 0, 1);
  std::vector<cv::Point3d> rays;
  std::vector<Eigen::Vector2d> pinhole;
  for (double x : {-0.5, -0.1, 0.0, 0.3, 0.55})
    for (double y : {-0.4, 0.0, 0.2, 0.45}) {
      rays.emplace_back(x, y, 1.0);
      pinhole.emplace_back(500 * x + 320.5, 502 * y + 240.25);
    }
  std::vector<cv::Point2d> distorted;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, c.distortion, distorted);
  std::vector<Eigen::Vector2d> pts;
  double moved = 0;
  for (size_t i = 0; i < distorted.size(); ++i) {
    pts.emplace_back(distorted[i].x, distorted[i].y);
    moved = std::max(moved, (pts.back() - pinhole[i]).norm());
  }
  EXPECT_GT(moved, 5.0);  // the distortion is not negligible
  UndistortToPinhole(c, &pts);
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_LT((pts[i] - pinhole[i]).norm(), 1e-3) << i;
}

TEST(TruthPoses, TumOfTheSweepReadsBackAsTheSamePoses) {
  std::vector<FrameRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    rows[i].frame = i;
    rows[i].truth = Pose::FromVector(
        (Eigen::Matrix<double, 6, 1>() << 0.5 * i, 80 - i, 60, 2.5, -1.0 * i, 3).finished());
  }
  std::vector<Pose> poses;
  ASSERT_EQ(ReadTruthPoses(WriteTemp("t.tum", TumTrajectory(rows, "")), &poses), "");
  ASSERT_EQ(poses.size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_LT((poses[i].Vector() - rows[i].truth.Vector()).norm(), 1e-5) << i;
  const std::string bad = WriteTemp("bad.csv", "x,y,z,psi,theta,phi\n0,80,60,0,0\n");
  EXPECT_EQ(ReadTruthPoses(bad, &poses),
            bad + ":2:1: expected 6 columns (x,y,z,psi,theta,phi), got 5");
  const std::string bad2 = WriteTemp("bad2.csv", "0,80,60,0,zero,0\n");
  EXPECT_EQ(ReadTruthPoses(bad2, &poses),
            bad2 + ":1:11: theta: expected a finite number, got 'zero'");
}

TEST(ImageReader, FolderSkipsUnreadableImagesByName) {
  const fs::path dir = fs::temp_directory_path() / "mvrp_recorded_frames";
  fs::remove_all(dir);
  fs::create_directories(dir);
  cv::imwrite((dir / "a.png").string(), cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 2, 3)));
  std::ofstream(dir / "b.jpg") << "not a jpeg";
  std::ofstream(dir / "notes.txt") << "ignored";
  std::string err;
  auto src = ImageReader::Open(dir.string(), 6, 4, &err);
  ASSERT_TRUE(src) << err;
  EXPECT_EQ(src->Count(), 2);
  cv::Mat rgb;
  std::string name, bad;
  ASSERT_TRUE(src->Next(&rgb, &name, &bad));
  EXPECT_EQ(name, "a.png");
  EXPECT_EQ(bad, "");
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(3, 2, 1));  // RGB
  ASSERT_TRUE(src->Next(&rgb, &name, &bad));
  EXPECT_EQ(name, "b.jpg");
  EXPECT_NE(bad, "");
  EXPECT_FALSE(src->Next(&rgb, &name, &bad));
  EXPECT_FALSE(ImageReader::Open((dir / "none").string(), 6, 4, &err));
  EXPECT_NE(err.find("no such file"), std::string::npos) << err;
}

// Issue 21 items 11 and 13: a FIFO among the images is a bad frame, not a hang; a small PNG that
// declares 20000 x 20000 pixels is refused from its header, never decoded (2.4 GB otherwise).
TEST(ImageReader, FifosAndHugeDeclaredSizesAreBadFramesUnread) {
  const fs::path dir = fs::temp_directory_path() / "mvrp_recorded_special";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(::mkfifo((dir / "a_fifo.png").c_str(), 0600), 0);
  // A valid PNG header (signature, IHDR 20000 x 20000 RGB) with nothing after it.
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0d", 4) + "IHDR" +
         std::string("\0\0\x4e\x20\0\0\x4e\x20\x08\x02\0\0\0", 13) + std::string(4, '\0');
  std::ofstream(dir / "b_huge.png", std::ios::binary) << png;
  cv::imwrite((dir / "c_ok.png").string(), cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 2, 3)));
  std::string err;
  auto src = ImageReader::Open(dir.string(), 6, 4, &err);
  ASSERT_TRUE(src) << err;
  cv::Mat rgb;
  std::string name, bad;
  ASSERT_TRUE(src->Next(&rgb, &name, &bad));
  EXPECT_EQ(bad, "cannot read the image (it is not a regular file (a FIFO))");
  ASSERT_TRUE(src->Next(&rgb, &name, &bad));
  EXPECT_EQ(bad, "20000x20000 pixels, expected 6x4 (the calibration's; not decoded)");
  EXPECT_TRUE(rgb.empty());
  ASSERT_TRUE(src->Next(&rgb, &name, &bad));
  EXPECT_EQ(bad, "");
  EXPECT_EQ(rgb.size(), cv::Size(6, 4));
  EXPECT_FALSE(ImageReader::Open((dir / "a_fifo.png").string(), 6, 4, &err));
  EXPECT_NE(err.find("not a regular file (a FIFO)"), std::string::npos) << err;
  fs::remove_all(dir);
}

// Issue 21 item 11: truth through the bounded reader (a FIFO or /dev/zero is refused unread), with
// a scene's pose ranges.
TEST(TruthPoses, SpecialFilesAndAbsurdPosesAreRefused) {
  std::vector<Pose> poses;
  EXPECT_EQ(ReadTruthPoses("/dev/zero", &poses),
            "/dev/zero: cannot read (it is not a regular file (a character device))");
  const std::string far = WriteTemp("far.csv", "0,80,1e300,0,0,0\n");
  EXPECT_EQ(ReadTruthPoses(far, &poses),
            far + ":1:6: z: expected a translation within ±10000 m, got '1e300'");
  const std::string cr = WriteTemp("cr.csv", "x,y,z,psi,theta,phi\r0,80,60,0,0,0\r0,79,59,0,0,0\r");
  ASSERT_EQ(ReadTruthPoses(cr, &poses), "");
  EXPECT_EQ(poses.size(), 2u);
}

}  // namespace
}  // namespace mvrp
