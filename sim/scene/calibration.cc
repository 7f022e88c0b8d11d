#include "sim/scene/calibration.h"
#include "util/format.h"
#include "util/input_file.h"
#include "util/text.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "sim/scene/scene.h"

namespace mvrp {
namespace {

// Where `key:` starts a line (after indentation) in text; (1, 1) when it does not.
std::pair<int, int> KeyPosition(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t a = line.find_first_not_of(" \t");
    if (a != std::string::npos && line.compare(a, key.size() + 1, key + ":") == 0)
      return {n, static_cast<int>(a) + 1};
  }
  return {1, 1};
}

bool ValidDistortionCount(size_t n) {
  return n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14;
}

// K's layout: fx 0 cx / 0 fy cy / 0 0 1. "" or what is wrong.
std::string FromMatrix(const double* m, int width, int height, Intrinsics* k) {
  if (m[1] != 0 || m[3] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1)
    return "expected [fx, 0, cx, 0, fy, cy, 0, 0, 1] (no skew)";
  k->width = width;
  k->height = height;
  k->fx = m[0];
  k->fy = m[4];
  k->cx = m[2];
  k->cy = m[5];
  return k->Check();
}

// OpenCV 4.6's YAML parser (persistence_yml.cpp) hangs or throws on layouts no OpenCV-written
// file has, so those are refused here first, each with its line: "" or the error.
//  - When the top-level collection ends, YAMLParser::parse skips 3 characters as if they were
//    "---" or "...", and loops forever when it then finds a '-' that does not start "---"
//    (" M: 1\n----\n#", "M: 1\n...\n-\n#"). A top level that is one block map starting at the
//    line's start ends only at "..." or the end of the file; with nothing but comments after it,
//    nothing is skipped blindly.
//  - parseKey scans back from the ':' of an indented line that starts with one ("   : d") past
//    the line's start and throws std::length_error building a key of negative length.
std::string CheckOpenCvLayout(const std::string& path, const std::string& text) {
  bool content = false, ended = false;
  return ForEachLine(text, [&](int ln, std::string_view line) {
    const size_t a = line.find_first_not_of(' ');
    if (ln == 1 || a == std::string_view::npos || line[a] == '#') return std::string();
    const auto bad = [&](const std::string& what) {
      return Located(path, ln, static_cast<int>(a) + 1,
                     what + ", got '" + ShownText(std::string(line)) + "'");
    };
    const std::string_view rest = line.substr(a);
    if (ended) return bad("expected nothing but comments after '...' (the end of the document)");
    if (rest.substr(0, 3) == "---") {
      const size_t b = rest.find_first_not_of(' ', 3);
      if (content || (b != std::string_view::npos && rest[b] != '#'))
        return bad("expected '---' alone on its line, once, before the first key (one document)");
      return std::string();
    }
    if (rest[0] == '%' && !content) return std::string();  // a directive
    if (rest[0] == ':')
      return bad("expected a key before ':' (an OpenCV FileStorage YAML file has no empty keys)");
    if (rest.substr(0, 3) == "..." && a == 0 && content) {
      ended = true;
      return std::string();
    }
    if (!content &&
        (a != 0 || !(std::isalnum(static_cast<unsigned char>(rest[0])) || rest[0] == '_')))
      return bad(
          "expected the first key (image_width, image_height, camera_matrix or "
          "distortion_coefficients) at the start of its line: the top level is a block map");
    content = true;
    return std::string();
  });
}

// "" when n is absent or an opencv-matrix of rows x cols <= max_values, else what is wrong.
// cv::read allocates rows x cols before it looks at the data, so "cols: 2000000000" in a 300-byte
// file would allocate gigabytes; "sizes" (an n-D matrix) is refused for the same reason.
std::string CheckOpenCvMatrixNode(const cv::FileNode& n, int max_values) {
  if (n.empty()) return "";
  if (!n.isMap()) return "expected an opencv-matrix (a map of rows, cols, dt and data)";
  if (!n["sizes"].empty()) return "expected a 2-D opencv-matrix (rows and cols, not sizes)";
  int dims[2] = {0, 0};
  const char* dim_keys[2] = {"rows", "cols"};
  for (int i = 0; i < 2; ++i) {
    const cv::FileNode v = n[dim_keys[i]];
    if (!v.isInt() || static_cast<int>(v) < 1 || static_cast<int>(v) > max_values)
      return std::string(dim_keys[i]) + ": expected a whole number in 1.." +
             std::to_string(max_values);
    dims[i] = static_cast<int>(v);
  }
  if (dims[0] * dims[1] > max_values)
    return "expected at most " + std::to_string(max_values) + " values, got rows " +
           std::to_string(dims[0]) + " x cols " + std::to_string(dims[1]);
  if (!n["data"].isSeq()) return "expected a data list";
  return "";
}

// May throw cv::Exception: OpenCV asserts on much of what it does not expect (FileNode::operator[]
// on a node that is not a map, cv::read of a matrix that is not one), so the caller catches it.
std::string ReadOpenCvCalibrationOrThrow(const std::string& path, const std::string& text,
                                         Calibration* out) {
  auto fail = [&](const std::string& key, const std::string& what) {
    const auto [l, c] = KeyPosition(text, key);
    return Located(path, l, c, key + ": " + what);
  };
  cv::FileStorage fs;
  if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY))
    return Located(path, 1, 1, "expected an OpenCV FileStorage YAML file (cannot open it)");
  // Kept though CheckOpenCvLayout already asks for a block map: fs[key] asserts isMap().
  if (!fs.root().isMap())
    return Located(path, 1, 1,
                   "expected an OpenCV FileStorage YAML file whose top level is a map of "
                   "image_width, image_height, camera_matrix and distortion_coefficients");
  int size[2] = {0, 0};
  const char* size_keys[2] = {"image_width", "image_height"};
  for (int i = 0; i < 2; ++i) {
    const cv::FileNode n = fs[size_keys[i]];
    if (n.empty()) return fail(size_keys[i], "expected a whole number of pixels (required)");
    if (!n.isInt() || static_cast<int>(n) <= 0)
      return fail(size_keys[i], "expected a positive whole number of pixels");
    size[i] = static_cast<int>(n);
  }
  cv::Mat k, d;
  for (const auto& [key, m] : {std::pair{"camera_matrix", &k}, {"distortion_coefficients", &d}})
    try {
      const cv::FileNode n = fs[key];
      if (std::string e = CheckOpenCvMatrixNode(n, std::strcmp(key, "camera_matrix") == 0 ? 9 : 14);
          !e.empty())
        return fail(key, e);
      n >> *m;
    } catch (const cv::Exception&) {
      return fail(key, "expected an opencv-matrix of finite numbers");
    }
  if (k.empty() || k.total() != 9 || k.channels() != 1)
    return fail("camera_matrix", "expected a 3x3 opencv-matrix (required)");
  k.convertTo(k, CV_64F);
  k = k.reshape(1, 1).clone();
  if (std::string e = FromMatrix(k.ptr<double>(), size[0], size[1], &out->intrinsics); !e.empty())
    return fail("camera_matrix", e);
  if (!d.empty()) {
    if (d.channels() != 1 || !ValidDistortionCount(d.total()))
      return fail("distortion_coefficients",
                  "expected 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(d.total()));
    d.convertTo(d, CV_64F);
    d = d.reshape(1, 1).clone();
    out->distortion.assign(d.ptr<double>(), d.ptr<double>() + d.total());
  }
  out->format = "opencv";
  return "";
}

std::string ReadOpenCvCalibration(const std::string& path, const std::string& text,
                                  Calibration* out) {
  if (std::string e = CheckOpenCvLayout(path, text); !e.empty()) return e;
  try {
    return ReadOpenCvCalibrationOrThrow(path, text, out);
  } catch (const cv::Exception& e) {
    return Located(
        path, 1, 1,
        "expected an OpenCV FileStorage YAML file (" + ShownText(OneLine(e.what()), 300) + ")");
  } catch (const std::exception& e) {  // from inside OpenCV's parser (std::length_error, ...)
    return Located(path, 1, 1,
                   "expected an OpenCV FileStorage YAML file (OpenCV's parser failed: " +
                       ShownText(OneLine(e.what()), 300) + ")");
  }
}

std::string ReadRosCalibration(const std::string& path, const std::string& text, Calibration* out) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    return Located(path, e.mark.line + 1, e.mark.column + 1,
                   "malformed YAML: " + ShownText(e.msg, 200));
  } catch (const YAML::Exception& e) {
    return path + ": cannot read (" + ShownText(e.msg, 200) + ")";
  }
  auto at = [&](const YAML::Node& n, const std::string& key, const std::string& what) {
    const YAML::Mark m = n.IsDefined() && !n.IsNull() ? n.Mark() : root.Mark();
    return Located(path, std::max(0, m.line) + 1, std::max(0, m.column) + 1, key + ": " + what);
  };
  if (!root.IsMap())
    return Located(path, 1, 1,
                   "expected a camera calibration (OpenCV FileStorage YAML or ROS camera_info)");
  int size[2] = {0, 0};
  const char* size_keys[2] = {"image_width", "image_height"};
  for (int i = 0; i < 2; ++i) {
    const YAML::Node n = root[size_keys[i]];
    if (!n) return at(n, size_keys[i], "expected a whole number of pixels (required)");
    try {
      size[i] = n.as<int>();
    } catch (const YAML::Exception&) {
      size[i] = 0;
    }
    if (size[i] <= 0)
      return at(n, size_keys[i],
                "expected a positive whole number of pixels, got '" +
                    (n.IsScalar() ? ShownText(n.Scalar()) : std::string("?")) + "'");
  }
  auto numbers = [&](const YAML::Node& n, const std::string& key, std::vector<double>* v) {
    if (!n || !n.IsMap() || !n["data"] || !n["data"].IsSequence())
      return at(n, key, "expected a map with a data list");
    for (const auto& x : n["data"]) {
      try {
        v->push_back(x.as<double>());
      } catch (const YAML::Exception&) {
        return at(x, key + ".data", "expected numbers");
      }
      if (!std::isfinite(v->back())) return at(x, key + ".data", "expected finite numbers");
    }
    return std::string();
  };
  std::vector<double> k, d;
  const YAML::Node kn = root["camera_matrix"];
  if (!kn)
    return at(kn, "camera_matrix", "expected {rows: 3, cols: 3, data: [9 values]} (required)");
  if (std::string e = numbers(kn, "camera_matrix", &k); !e.empty()) return e;
  if (k.size() != 9)
    return at(kn, "camera_matrix", "expected 9 values, got " + std::to_string(k.size()));
  if (std::string e = FromMatrix(k.data(), size[0], size[1], &out->intrinsics); !e.empty())
    return at(kn, "camera_matrix", e);
  std::string model = "plumb_bob";
  if (const YAML::Node m = root["distortion_model"]) {
    model = m.IsScalar() ? m.Scalar() : "";
    if (model != "plumb_bob" && model != "rational_polynomial")
      return at(m, "distortion_model",
                "expected plumb_bob or rational_polynomial, got '" + ShownText(model) + "'");
  }
  if (const YAML::Node dn = root["distortion_coefficients"]) {
    if (std::string e = numbers(dn, "distortion_coefficients", &d); !e.empty()) return e;
    const size_t want = model == "plumb_bob" ? 5 : 8;
    if (!d.empty() && d.size() != want)
      return at(dn, "distortion_coefficients",
                "expected " + std::to_string(want) + " values for " + model + ", got " +
                    std::to_string(d.size()));
  }
  out->distortion = d;
  out->format = "ros";
  return "";
}
}  // namespace

bool Calibration::HasDistortion() const {
  return std::any_of(distortion.begin(), distortion.end(), [](double d) { return d != 0; });
}

std::string ReadCalibration(const std::string& path, Calibration* out) {
  *out = Calibration();
  std::string text;
  if (std::string e = ReadBoundedFile(path, kMaxCalibrationBytes, &text); !e.empty())
    return path + ": cannot read the calibration file (" + e + ")";
  const bool opencv = text.rfind("%YAML:", 0) == 0;
  std::string e =
      opencv ? ReadOpenCvCalibration(path, text, out) : ReadRosCalibration(path, text, out);
  if (e.empty()) e = CheckCalibration(*out);
  if (!e.empty() && e.rfind(path, 0) != 0) {
    // CheckCalibration's "KEY: ...", located at the key.
    const std::string key = e.substr(0, e.find(':'));
    const auto [l, c] = KeyPosition(text, key);
    e = Located(path, l, c, e);
  }
  if (!e.empty()) *out = Calibration();
  return e;
}

std::string CheckCalibration(const Calibration& c) {
  const Intrinsics& k = c.intrinsics;
  const auto num = [](double v) { return Format("%.10g", v); };
  for (const auto& [key, v] : {std::pair{"image_width", k.width}, {"image_height", k.height}})
    if (v < 1 || v > kMaxImageSide)
      return std::string(key) + ": expected a positive whole number of at most " +
             std::to_string(kMaxImageSide) + " pixels, got " + std::to_string(v);
  const std::string focal =
      "a focal length in [" + num(kMinFocalPx) + ", " + num(kMaxFocalPx) + "] pixels";
  for (const auto& [name, v] : {std::pair{"fx", k.fx}, {"fy", k.fy}})
    if (!(v >= kMinFocalPx && v <= kMaxFocalPx))
      return std::string("camera_matrix: ") + name + ": expected " + focal + ", got " + num(v);
  if (!(k.cx >= -k.width && k.cx <= 2.0 * k.width))
    return "camera_matrix: cx: expected a principal point in [-width, 2 width] = [" +
           num(-k.width) + ", " + num(2.0 * k.width) + "] pixels, got " + num(k.cx);
  if (!(k.cy >= -k.height && k.cy <= 2.0 * k.height))
    return "camera_matrix: cy: expected a principal point in [-height, 2 height] = [" +
           num(-k.height) + ", " + num(2.0 * k.height) + "] pixels, got " + num(k.cy);
  for (size_t i = 0; i < c.distortion.size(); ++i)
    if (!(std::fabs(c.distortion[i]) <= kMaxDistortionCoefficient))
      return "distortion_coefficients: coefficient " + std::to_string(i + 1) +
             ": expected a finite number within ±" + num(kMaxDistortionCoefficient) + ", got " +
             num(c.distortion[i]);
  return CheckLensDoesNotFold(c);
}

std::string CheckLensDoesNotFold(const Calibration& c) {
  if (!c.HasDistortion()) return "";
  const Intrinsics& k = c.intrinsics;
  // How far the image reaches from the principal point (its farthest corner), normalised.
  double reach = 0;
  for (double u : {-0.5, k.width - 0.5})
    for (double v : {-0.5, k.height - 0.5})
      reach = std::max(reach, std::hypot((u - k.cx) / k.fx, (v - k.cy) / k.fy));
  const double need = 1.2 * reach;  // 20 % beyond, as CheckDistortion
  // Along rays from the principal point, the distorted point must move away from it until it is
  // `need` away; a lens whose map turns back first folds over inside the image.
  constexpr int kRays = 32, kSteps = 4000;
  const double r_max = 20.0 * std::max(need, 1e-3);  // undistorted radius: about 87 degrees
  std::vector<cv::Point3d> rays;
  rays.reserve(static_cast<size_t>(kRays) * kSteps);
  for (int a = 0; a < kRays; ++a) {
    const double th = 2 * M_PI * (a + 0.5) / kRays;
    for (int i = 1; i <= kSteps; ++i) {
      // Finer steps near the centre, where the image is: r grows quadratically in i.
      const double t = static_cast<double>(i) / kSteps, r = r_max * t * t;
      rays.emplace_back(r * std::cos(th), r * std::sin(th), 1.0);
    }
  }
  std::vector<cv::Point2d> image;
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  try {
    cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), identity, c.distortion, image);
  } catch (const cv::Exception&) {
    return "distortion_coefficients: expected coefficients OpenCV can project with";
  }
  for (int a = 0; a < kRays; ++a) {
    double prev = 0;
    bool reached = false;
    for (int i = 0; i < kSteps && !reached; ++i) {
      const cv::Point2d& p = image[static_cast<size_t>(a) * kSteps + i];
      const double d = std::hypot(p.x, p.y);
      if (!std::isfinite(d) || d <= prev) {
        const double th = 2 * M_PI * (a + 0.5) / kRays;
        return Format(
            "distortion_coefficients: expected a lens whose image grows outward across the image, "
            "but toward %.0f degrees its distorted radius stops growing at %.0f px from the "
            "principal point, inside the %.0f px the image reaches (the lens folds over)",
            th * 180 / M_PI, prev * k.fx, reach * k.fx);
      }
      prev = d;
      reached = d >= need;
    }
    if (!reached)
      return Format(
          "distortion_coefficients: expected a lens that covers the image, but toward %.0f "
          "degrees even a ray 87 degrees off axis lands %.0f px from the principal point, inside "
          "the %.0f px the image reaches",
          (2 * M_PI * (a + 0.5) / kRays) * 180 / M_PI, prev * k.fx, reach * k.fx);
  }
  return "";
}

void UndistortToPinhole(const Calibration& c, std::vector<Eigen::Vector2d>* points) {
  if (!c.HasDistortion() || points->empty()) return;
  std::vector<cv::Point2d> in, out;
  for (const auto& p : *points) in.emplace_back(p.x(), p.y());
  cv::Mat K = (cv::Mat_<double>(3, 3) << c.intrinsics.fx, 0, c.intrinsics.cx, 0, c.intrinsics.fy,
               c.intrinsics.cy, 0, 0, 1);
  // OpenCV's default is 5 fixed-point iterations (~0.005 px off at the corners of a strong lens);
  // iterate to convergence instead.
  cv::undistortPoints(
      in, out, K, c.distortion, cv::noArray(), K,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  for (size_t i = 0; i < out.size(); ++i) (*points)[i] = Eigen::Vector2d(out[i].x, out[i].y);
}

std::string LoadCameraCalibration(const std::string& path, Intrinsics* K) {
  Calibration c;
  if (std::string e = ReadCalibration(path, &c); !e.empty()) return e;
  for (size_t i = 5; i < c.distortion.size(); ++i)
    if (c.distortion[i] != 0)
      return path + ": distortion_coefficients: coefficient " + std::to_string(i + 1) +
             " is not 0 (the imaging model has k1, k2, p1, p2, k3)";
  Intrinsics out = c.intrinsics;
  double* coef[5] = {&out.distortion.k1, &out.distortion.k2, &out.distortion.p1, &out.distortion.p2,
                     &out.distortion.k3};
  for (size_t i = 0; i < c.distortion.size() && i < 5; ++i) *coef[i] = c.distortion[i];
  if (std::string e = out.Check(); !e.empty()) return path + ": " + e;
  *K = out;
  return "";
}

}  // namespace mvrp
