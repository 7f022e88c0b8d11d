#include "sim/recorded.h"
#include "sim/format.h"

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
#include "sim/calibration.h"
#include "sim/output.h"
#include "sim/truth.h"
#include "vision/detector.h"
#include "vision/v_channel.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool ParseNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(*v);
}

class FolderSource : public FrameSource {
 public:
  explicit FolderSource(std::vector<fs::path> paths) : paths_(std::move(paths)) {}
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

class VideoSource : public FrameSource {
 public:
  VideoSource(std::string name, cv::VideoCapture cap)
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

// Drops the named columns of a CSV.
std::string DropColumns(const std::string& csv, const std::vector<std::string>& names) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  for (bool header = true; std::getline(in, line); header = false) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (header)
      for (const auto& x : f)
        keep.push_back(std::find(names.begin(), names.end(), x) == names.end());
    std::string o;
    for (size_t i = 0; i < f.size(); ++i)
      if (i >= keep.size() || keep[i]) o += (o.empty() ? "" : ",") + f[i];
    out += o + "\n";
  }
  return out;
}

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

std::unique_ptr<FrameSource> FrameSource::Open(const std::string& path, std::string* error) {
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
    return std::make_unique<FolderSource>(std::move(paths));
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
  return std::make_unique<VideoSource>(fs::path(path).filename().string(), std::move(cap));
}

std::string RunRecorded(const Scene& scene, FrameSource* source, const RecordedConfig& config,
                        const std::function<void(const RecordedFrame&)>& report,
                        RecordedResult* result) {
  *result = RecordedResult();
  const bool has_truth = !config.truth.empty();
  const bool rendered = !config.visible.empty();
  const MvrpOptions options = EstimatorOptions(scene);
  std::vector<std::unique_ptr<DetectorChain>> chains;
  std::vector<std::unique_ptr<Detector>> detectors;
  for (const auto& name : config.detectors) {
    std::string err, bad_key;
    detectors.push_back(CreateDetector(name, DetectorParamsFor(scene, name), &err, &bad_key));
    if (!detectors.back())
      return "detector " + name + ": " + (bad_key.empty() ? "" : bad_key + ": ") + err;
    chains.push_back(DetectorChain::CreateExternal(scene, name, config.prior));
  }
  if (has_truth) result->truth_csv = TruthCsvHeader(rendered ? "visible" : "in_view");
  const int w = config.calibration.intrinsics.width, h = config.calibration.intrinsics.height;
  cv::Mat rgb;
  std::vector<FeaturePoint> points;
  std::vector<Eigen::Vector2d> uv;
  const std::vector<Eigen::Vector2d> none;
  RecordedFrame rf;
  for (rf.frame = 0; source->Next(&rgb, &rf.name, &rf.bad); ++rf.frame) {
    if (Interrupted()) return "interrupted (nothing written)";
    if (rf.bad.empty() && (rgb.cols != w || rgb.rows != h))
      rf.bad = std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) + " pixels, expected " +
               std::to_string(w) + "x" + std::to_string(h) + " (the calibration's)";
    FrameInput in;
    in.frame = rf.frame;
    if (has_truth) {
      if (rf.frame >= static_cast<int>(config.truth.size()))
        return "--truth: no pose for frame " + std::to_string(rf.frame) + " (" + rf.name + ")";
      in.truth_pose = config.truth[rf.frame];
      const auto vis = config.visible.find(rf.frame);
      if (rendered && vis == config.visible.end())
        return "--visibility: no rows for frame " + std::to_string(rf.frame) + " (" + rf.name + ")";
      in.truth = FrameTruth(scene, in.truth_pose, rendered ? &vis->second : nullptr);
      in.crb = CrbUnitSigma(scene, in.truth_pose, in.truth);
    } else {
      in.truth.assign(scene.beacons.size(), BeaconTruth());
    }
    result->frames.push_back(rf);
    if (!rf.bad.empty()) {
      ++result->bad;
      if (report) report(rf);
      for (auto& c : chains) c->StepPoints(none, in.truth);  // carried forward as a lost frame
      continue;
    }
    VChannel(rgb, &in.v);
    for (size_t c = 0; c < chains.size(); ++c) {
      const auto t0 = Clock::now();
      detectors[c]->Detect(in.v, &points);
      uv.clear();
      for (const auto& p : points) uv.emplace_back(p.pt.x, p.pt.y);
      UndistortToPinhole(config.calibration, &uv);
      const double t_fe = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      AppendFrameRows(in, *chains[c], chains[c]->StepPoints(uv, in.truth, t_fe), options,
                      &result->rows);
    }
    if (has_truth) result->truth_csv += TruthCsvRows(rf.frame, in.truth, rendered);
  }
  return "";
}

std::string EstimatesCsv(const std::vector<FrameRow>& rows) {
  return DropColumns(FramesCsv(rows),
                     {"x", "y", "z", "psi", "theta", "phi", "n_visible", "n_miss"});
}

std::string InputsCsv(const std::vector<RecordedFrame>& frames) {
  std::string out = "frame,image,read,reason\n";
  for (const auto& f : frames) {
    std::string reason = f.bad;
    std::replace(reason.begin(), reason.end(), ',', ';');
    out += std::to_string(f.frame) + "," + f.name + "," + (f.bad.empty() ? "1" : "0") + "," +
           reason + "\n";
  }
  return out;
}

}  // namespace mvrp
