#include "sim/calibration.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/scene.h"

namespace mvrp {
namespace {

// K and the coefficients into *K; `where` prefixes errors.
std::string Fill(const std::string& where, int width, int height, const std::vector<double>& k,
                 const std::vector<double>& d, Intrinsics* K) {
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
    return where + ": image_width, image_height: expected positive sizes of at most " +
           std::to_string(kMaxImageSide) + ", got " + std::to_string(width) + "x" +
           std::to_string(height);
  if (k.size() != 9) return where + ": camera_matrix: expected 3x3 values";
  for (double v : k)
    if (!std::isfinite(v)) return where + ": camera_matrix: expected finite values";
  if (!(k[0] > 0) || !(k[4] > 0) || k[1] != 0 || k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1)
    return where +
           ": camera_matrix: expected [fx, 0, cx; 0, fy, cy; 0, 0, 1] with fx, fy > 0 (no skew)";
  if (!d.empty() && d.size() != 4 && d.size() != 5 && d.size() != 8 && d.size() != 12 &&
      d.size() != 14)
    return where + ": distortion_coefficients: expected k1, k2, p1, p2[, k3, ...], got " +
           std::to_string(d.size()) + " values";
  for (size_t i = 5; i < d.size(); ++i)
    if (d[i] != 0)
      return where + ": distortion_coefficients: coefficient " + std::to_string(i + 1) +
             " is not 0 (only k1, k2, p1, p2, k3 are modelled)";
  Intrinsics out;
  out.width = width;
  out.height = height;
  out.fx = k[0];
  out.cx = k[2];
  out.fy = k[4];
  out.cy = k[5];
  double* coef[5] = {&out.distortion.k1, &out.distortion.k2, &out.distortion.p1, &out.distortion.p2,
                     &out.distortion.k3};
  for (size_t i = 0; i < d.size() && i < 5; ++i) {
    if (!std::isfinite(d[i])) return where + ": distortion_coefficients: expected finite values";
    *coef[i] = d[i];
  }
  if (std::string e = out.Check(); !e.empty()) return where + ": " + e;
  *K = out;
  return "";
}

std::string LoadOpenCv(const std::string& path, Intrinsics* K) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) return path + ": cannot read as an OpenCV FileStorage file";
    for (const char* key : {"image_width", "image_height", "camera_matrix"})
      if (fs[key].empty()) return path + ": " + key + ": missing (required)";
    const int w = static_cast<int>(fs["image_width"].real());
    const int h = static_cast<int>(fs["image_height"].real());
    cv::Mat km, dm;
    fs["camera_matrix"] >> km;
    if (!fs["distortion_coefficients"].empty()) fs["distortion_coefficients"] >> dm;
    if (km.empty() || km.total() != 9) return path + ": camera_matrix: expected a 3x3 matrix";
    km.convertTo(km, CV_64F);
    std::vector<double> k(km.begin<double>(), km.end<double>()), d;
    if (!dm.empty()) {
      dm.convertTo(dm, CV_64F);
      d.assign(dm.begin<double>(), dm.end<double>());
    }
    return Fill(path, w, h, k, d, K);
  } catch (const cv::Exception& e) {
    return path + ": not a valid OpenCV FileStorage file (" + e.msg + ")";
  }
}

std::vector<double> Data(const std::string& path, const YAML::Node& n, const char* key) {
  const YAML::Node data = n["data"];
  if (!n.IsMap() || !data || !data.IsSequence())
    throw std::runtime_error(path + ": " + key + ": expected {rows, cols, data: [...]}");
  std::vector<double> v;
  for (const auto& x : data) v.push_back(x.as<double>());
  return v;
}

std::string LoadRos(const std::string& path, const std::string& text, Intrinsics* K) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return path + ": expected a ROS camera_info map";
    for (const char* key : {"image_width", "image_height", "camera_matrix"})
      if (!root[key]) return path + ": " + key + ": missing (required)";
    if (root["distortion_model"]) {
      const std::string m = root["distortion_model"].as<std::string>();
      if (m != "plumb_bob" && m != "rational_polynomial")
        return path + ": distortion_model: expected plumb_bob (or rational_polynomial), got '" + m +
               "'";
    }
    std::vector<double> d;
    if (root["distortion_coefficients"])
      d = Data(path, root["distortion_coefficients"], "distortion_coefficients");
    return Fill(path, root["image_width"].as<int>(), root["image_height"].as<int>(),
                Data(path, root["camera_matrix"], "camera_matrix"), d, K);
  } catch (const YAML::Exception& e) {
    return path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
           ": not a valid camera_info file (" + e.msg + ")";
  } catch (const std::runtime_error& e) {
    return e.what();
  }
}

}  // namespace

std::string LoadCameraCalibration(const std::string& path, Intrinsics* K) {
  if (std::string e = CheckInputFile(path, kMaxCalibrationFileBytes); !e.empty())
    return path + ": cannot read the calibration file (" + e + ")";
  std::string text;
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return path + ": cannot read the calibration file";
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0 && text.size() <= kMaxCalibrationFileBytes)
      text.append(buf, n);
    std::fclose(f);
  }
  // OpenCV writes "%YAML:1.0" and !!opencv-matrix; ROS writes plain YAML with rows/cols/data.
  if (text.rfind("%YAML:1.0", 0) == 0 || text.find("!!opencv-matrix") != std::string::npos)
    return LoadOpenCv(path, K);
  return LoadRos(path, text, K);
}

}  // namespace mvrp
