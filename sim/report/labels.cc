#include "sim/report/labels.h"
#include "util/text.h"

#include <Eigen/Geometry>
#include <cstdio>
#include <opencv2/core/persistence.hpp>

namespace mvrp {
namespace {

std::string Num(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v + 0.0);
  return b;
}

}  // namespace

std::string FrameLabelJson(const Scene& scene, int frame, const std::string& image,
                           const Pose& truth, const std::vector<BeaconTruth>& beacons) {
  const Eigen::Matrix4d c_from_t = CameraFromTanker(truth, scene.pitch_deg);
  Eigen::Quaterniond q(Eigen::Matrix3d(c_from_t.block<3, 3>(0, 0)));
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one sign: w >= 0
  const Eigen::Vector3d t = c_from_t.block<3, 1>(0, 3);
  std::string o = "{\n  \"frame\": " + std::to_string(frame) +
                  ",\n  \"image\": " + JsonString(image) + ",\n  \"pose\": {";
  const char* names[6] = {"x", "y", "z", "psi", "theta", "phi"};
  const auto v = truth.Vector();
  for (int i = 0; i < 6; ++i)
    o += std::string(i ? ", " : "") + "\"" + names[i] + "\": " + Num("%.6f", v[i]);
  o += "},\n  \"q_camera_from_tanker\": [" + Num("%.9f", q.w()) + ", " + Num("%.9f", q.x()) + ", " +
       Num("%.9f", q.y()) + ", " + Num("%.9f", q.z()) + "],\n  \"t_camera_from_tanker\": [" +
       Num("%.6f", t.x()) + ", " + Num("%.6f", t.y()) + ", " + Num("%.6f", t.z()) +
       "],\n  \"beacons\": [";
  for (size_t b = 0; b < beacons.size(); ++b) {
    const auto& bt = beacons[b];
    o += std::string(b ? "," : "") + "\n    {\"id\": " + std::to_string(b) +
         ", \"u\": " + Num("%.6f", bt.uv.x()) + ", \"v\": " + Num("%.6f", bt.uv.y()) +
         ", \"depth\": " + Num("%.6f", bt.depth) +
         ", \"in_view\": " + (bt.in_view ? "true" : "false") +
         ", \"visible\": " + (bt.visible ? "true" : "false") + "}";
  }
  o += "\n  ]\n}\n";
  return o;
}

namespace {

// OpenCV's order: k1, k2, p1, p2, k3 (the lens the frames were rendered through).
std::vector<double> DistortionCoefficients(const Intrinsics& k) {
  const Distortion& d = k.distortion;
  return {d.k1, d.k2, d.p1, d.p2, d.k3};
}

std::string JsonList(const std::vector<double>& v) {
  std::string o = "[";
  for (size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + Num("%.17g", v[i]);
  return o + "]";
}

}  // namespace

std::string CameraJson(const Scene& scene) {
  const Intrinsics& k = scene.intrinsics;
  const std::string dist = JsonList(DistortionCoefficients(k));
  const std::string matrix = "[[" + Num("%.17g", k.fx) + ", 0, " + Num("%.17g", k.cx) + "], [0, " +
                             Num("%.17g", k.fy) + ", " + Num("%.17g", k.cy) + "], [0, 0, 1]]";
  std::string o =
      "{\n  \"width\": " + std::to_string(k.width) +
      ",\n  \"height\": " + std::to_string(k.height) + ",\n  \"fx\": " + Num("%.17g", k.fx) +
      ",\n  \"fy\": " + Num("%.17g", k.fy) + ",\n  \"cx\": " + Num("%.17g", k.cx) +
      ",\n  \"cy\": " + Num("%.17g", k.cy) + ",\n  \"camera_matrix\": " + matrix +
      ",\n  \"distortion_coefficients\": " + dist +
      ",\n  \"pitch_deg\": " + Num("%.6f", scene.pitch_deg) + ",\n  \"beacons_tanker\": [";
  for (size_t b = 0; b < scene.beacons.size(); ++b)
    o += std::string(b ? ", " : "") + "[" + Num("%.6f", scene.beacons[b].x()) + ", " +
         Num("%.6f", scene.beacons[b].y()) + ", " + Num("%.6f", scene.beacons[b].z()) + "]";
  o += "],\n  \"Nu\": " + std::to_string(k.width) + ",\n  \"Nv\": " + std::to_string(k.height) +
       ",\n  \"cameraMatrix\": " + matrix + ",\n  \"distCoeffs\": " + dist + "\n}\n";
  return o;
}

std::string CameraOpenCvYaml(const Scene& scene) {
  const Intrinsics& k = scene.intrinsics;
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << k.width << "image_height" << k.height;
  fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  fs << "distortion_coefficients" << cv::Mat(DistortionCoefficients(k), true).reshape(1, 1);
  return fs.releaseAndGetString();
}

}  // namespace mvrp
