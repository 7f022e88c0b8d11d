#include "sim/pipeline/recorded.h"

#include "util/format.h"
#include "vision/point_uncertainty.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "estimator/mvrp.h"
#include "sim/pipeline/scoring.h"
#include "sim/scene/calibration.h"
#include "sim/scene/truth.h"
#include "util/output.h"
#include "vision/detector.h"
#include "vision/v_channel.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;

bool ParseNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(*v);
}

class FolderReader : public ImageReader {
 public:
  explicit FolderReader(std::vector<fs::path> paths) : paths_(std::move(paths)) {}
  bool Next(cv::Mat* rgb, std::string* name, std::string* bad) override {
    if (next_ >= paths_.size()) return false;
    const fs::path& p = paths_[next_++];
    *name = p.filename().string();
    bad->clear();
    cv::Mat bgr;
    try {
      bgr = cv::imread(p.string(), cv::IMREAD_COLOR);
    } catch (const cv::Exception&) {
      bgr.release();
    }
    if (bgr.empty()) {
      *bad = "cannot read the image (missing, empty or not a PNG/JPEG)";
      rgb->release();
      return true;
    }
    cv::cvtColor(bgr, *rgb, cv::COLOR_BGR2RGB);
    return true;
  }
  int Count() const override { return static_cast<int>(paths_.size()); }

 private:
  std::vector<fs::path> paths_;
  size_t next_ = 0;
};

class VideoReader : public ImageReader {
 public:
  VideoReader(std::string name, cv::VideoCapture cap)
      : name_(std::move(name)), cap_(std::move(cap)) {}
  bool Next(cv::Mat* rgb, std::string* name, std::string* bad) override {
    cv::Mat bgr;
    if (!cap_.read(bgr) || bgr.empty()) return false;
    *name = name_ + "#" + std::to_string(index_++);
    bad->clear();
    if (bgr.channels() == 1)
      cv::cvtColor(bgr, *rgb, cv::COLOR_GRAY2RGB);
    else
      cv::cvtColor(bgr, *rgb, cv::COLOR_BGR2RGB);
    return true;
  }
  int Count() const override { return -1; }

 private:
  std::string name_;
  cv::VideoCapture cap_;
  int index_ = 0;
};

}  // namespace

std::string ReadTruthPoses(const std::string& path, std::vector<Pose>* poses) {
  poses->clear();
  std::ifstream in(path);
  if (!in) return path + ": cannot read (" + std::strerror(errno) + ")";
  const bool tum = fs::path(path).extension() == ".tum";
  std::string line;
  for (int ln = 1; std::getline(in, line); ++ln) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos || line[a] == '#') continue;
    std::vector<std::pair<std::string, int>> f;  // field, column
    if (tum) {
      std::istringstream ss(line);
      for (std::string x; ss >> x;) f.push_back({x, static_cast<int>(line.find(x)) + 1});
    } else {
      size_t start = 0;
      while (true) {
        const size_t c = line.find(',', start);
        std::string x = line.substr(start, c == std::string::npos ? std::string::npos : c - start);
        const size_t b = x.find_first_not_of(" \t"), e = x.find_last_not_of(" \t");
        f.push_back({b == std::string::npos ? "" : x.substr(b, e - b + 1),
                     static_cast<int>(start + (b == std::string::npos ? 0 : b)) + 1});
        if (c == std::string::npos) break;
        start = c + 1;
      }
    }
    double v[8];
    const size_t want = tum ? 8 : 6;
    if (!tum && poses->empty() && !f.empty() && !ParseNumber(f[0].first, v)) continue;  // header
    if (f.size() != want)
      return Located(
          path, ln, 1,
          tum ? "expected 8 fields (t tx ty tz qx qy qz qw), got " + std::to_string(f.size())
              : "expected 6 columns (x,y,z,psi,theta,phi), got " + std::to_string(f.size()));
    const char* tum_keys[8] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    const char* csv_keys[6] = {"x", "y", "z", "psi", "theta", "phi"};
    for (size_t i = 0; i < want; ++i)
      if (!ParseNumber(f[i].first, &v[i]))
        return Located(path, ln, f[i].second,
                       std::string(tum ? tum_keys[i] : csv_keys[i]) +
                           ": expected a finite number, got '" + f[i].first + "'");
    if (!tum) {
      Eigen::Matrix<double, 6, 1> x;
      for (int i = 0; i < 6; ++i) x[i] = v[i];
      poses->push_back(Pose::FromVector(x));
      continue;
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::fabs(q.norm() - 1) > 1e-3)
      return Located(
          path, ln, f[4].second,
          "qx qy qz qw: expected a unit quaternion, got norm " + std::to_string(q.norm()));
    Eigen::Matrix4d uav_from_tanker = Eigen::Matrix4d::Identity();
    uav_from_tanker.block<3, 3>(0, 0) = q.normalized().toRotationMatrix();
    uav_from_tanker.block<3, 1>(0, 3) = Eigen::Vector3d(v[1], v[2], v[3]);
    poses->push_back(PoseFromUavFromTanker(uav_from_tanker));
  }
  if (poses->empty()) return path + ": expected at least one pose";
  return "";
}

std::unique_ptr<ImageReader> ImageReader::Open(const std::string& path, std::string* error) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<fs::path> paths;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") paths.push_back(e.path());
    }
    if (ec) {
      *error = path + ": cannot list (" + ec.message() + ")";
      return nullptr;
    }
    if (paths.empty()) {
      *error = path + ": expected a folder with *.png, *.jpg or *.jpeg images, found none";
      return nullptr;
    }
    std::sort(paths.begin(), paths.end(),
              [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
    return std::make_unique<FolderReader>(std::move(paths));
  }
  if (!fs::is_regular_file(path, ec)) {
    *error = path + ": expected a folder of images or a video file (it does not exist)";
    return nullptr;
  }
  cv::VideoCapture cap;
  try {
    cap.open(path);
  } catch (const cv::Exception&) {
  }
  if (!cap.isOpened()) {
    *error = path + ": expected a video file OpenCV can read";
    return nullptr;
  }
  return std::make_unique<VideoReader>(fs::path(path).filename().string(), std::move(cap));
}

RecordedSource::RecordedSource(const Scene& scene, ImageReader* reader,
                               const RecordedConfig& config, std::string description)
    : scene_(scene), reader_(reader), config_(config), description_(std::move(description)) {}

bool RecordedSource::Next(SourceFrame* f, std::string* error) {
  if (Interrupted()) {
    *error = "interrupted (nothing written)";
    return false;
  }
  if (!reader_->Next(&rgb_, &f->name, &f->bad)) return false;
  f->index = next_++;
  f->time_s = f->index / scene_.render.frame_rate_hz;
  f->has_points = false;
  const int w = config_.calibration.intrinsics.width, h = config_.calibration.intrinsics.height;
  if (f->bad.empty() && (rgb_.cols != w || rgb_.rows != h))
    f->bad = std::to_string(rgb_.cols) + "x" + std::to_string(rgb_.rows) + " pixels, expected " +
             std::to_string(w) + "x" + std::to_string(h) + " (the calibration's)";
  f->has_truth = HasTruth();
  f->truth_pose = Pose();
  f->crb.setZero();
  if (f->has_truth) {
    if (f->index >= static_cast<int>(config_.truth.size())) {
      *error = "--truth: no pose for frame " + std::to_string(f->index) + " (" + f->name + ")";
      return false;
    }
    f->truth_pose = config_.truth[f->index];
    const auto vis = config_.visible.find(f->index);
    if (RenderedVisibility() && vis == config_.visible.end()) {
      *error = "--visibility: no rows for frame " + std::to_string(f->index) + " (" + f->name + ")";
      return false;
    }
    f->truth = FrameTruth(scene_, f->truth_pose, RenderedVisibility() ? &vis->second : nullptr);
    f->crb = CrbUnitSigma(scene_, f->truth_pose, f->truth);
  } else {
    f->truth.assign(scene_.beacons.size(), BeaconTruth());
  }
  f->noise_dn = -1;
  if (f->bad.empty()) {
    VChannel(rgb_, &f->v);
    f->noise_dn = ImageNoiseDn(f->v);
  }
  return true;
}

}  // namespace mvrp
