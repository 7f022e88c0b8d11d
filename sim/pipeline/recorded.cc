#include "sim/pipeline/recorded.h"

#include "util/format.h"
#include "util/image_header.h"
#include "util/input_file.h"
#include "util/text.h"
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
#include <limits>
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
  FolderReader(std::vector<fs::path> paths, int width, int height)
      : paths_(std::move(paths)), width_(width), height_(height) {}
  bool Next(cv::Mat* rgb, std::string* name, std::string* bad) override {
    if (next_ >= paths_.size()) return false;
    const fs::path& p = paths_[next_++];
    *name = p.filename().string();
    bad->clear();
    rgb->release();
    // Read whole under a bound (a FIFO or a device among the images is refused, not waited on),
    // and the size its header declares checked before it is decoded: a small file that declares
    // 20000 x 20000 pixels never reaches the decoder.
    if (std::string e = ReadBoundedFile(p.string(), kMaxFrameFileBytes, &bytes_); !e.empty()) {
      *bad = "cannot read the image (" + e + ")";
      return true;
    }
    std::uint64_t w = 0, h = 0;
    if (!DeclaredImageSize(reinterpret_cast<const unsigned char*>(bytes_.data()), bytes_.size(), &w,
                           &h)) {
      *bad = "cannot read the image (not a PNG or JPEG file, or its header is cut short)";
      return true;
    }
    if (w != static_cast<std::uint64_t>(width_) || h != static_cast<std::uint64_t>(height_)) {
      *bad = std::to_string(w) + "x" + std::to_string(h) + " pixels, expected " +
             std::to_string(width_) + "x" + std::to_string(height_) +
             " (the calibration's; not decoded)";
      return true;
    }
    cv::Mat bgr;
    try {
      bgr = cv::imdecode(cv::Mat(1, static_cast<int>(bytes_.size()), CV_8UC1, bytes_.data()),
                         cv::IMREAD_COLOR);
    } catch (const cv::Exception&) {
      bgr.release();
    }
    if (bgr.empty()) {
      *bad = "cannot read the image (a damaged PNG or JPEG file)";
      return true;
    }
    cv::cvtColor(bgr, *rgb, cv::COLOR_BGR2RGB);
    return true;
  }
  int Count() const override { return static_cast<int>(paths_.size()); }

 private:
  std::vector<fs::path> paths_;
  int width_, height_;
  size_t next_ = 0;
  std::string bytes_;
};

class VideoReader : public ImageReader {
 public:
  VideoReader(std::string path, cv::VideoCapture cap)
      : path_(std::move(path)),
        name_(fs::path(path_).filename().string()),
        cap_(std::move(cap)),
        declared_(static_cast<long>(cap_.get(cv::CAP_PROP_FRAME_COUNT))) {}
  bool Next(cv::Mat* rgb, std::string* name, std::string* bad) override {
    cv::Mat bgr;
    bool ok = false;
    try {
      ok = cap_.read(bgr) && !bgr.empty();
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok) {
      // A container that declares more frames than could be decoded is damaged or cut short:
      // say so once (the frames that were read are still the run's).
      if (!warned_ && declared_ > 0 && index_ < declared_) {
        warned_ = true;
        std::fprintf(stderr,
                     "mvrp run: warning: %s: %d frames decoded, but the video declares %ld (a "
                     "truncated or damaged file?)\n",
                     path_.c_str(), index_, declared_);
      }
      return false;
    }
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
  std::string path_, name_;
  cv::VideoCapture cap_;
  long declared_ = 0;
  int index_ = 0;
  bool warned_ = false;
};

}  // namespace

std::string ReadTruthPoses(const std::string& path, std::vector<Pose>* poses) {
  poses->clear();
  const bool tum = fs::path(path).extension() == ".tum";
  std::string err = ForEachInputLine(path, kMaxCsvFileBytes, [&](int ln, std::string_view view) {
    const std::string line(view);
    const size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos || line[a] == '#') return std::string();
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
    if (!tum && poses->empty() && !f.empty() && !ParseNumber(f[0].first, v))
      return std::string();  // a header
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
                           ": expected a finite number, got '" + ShownText(f[i].first) + "'");
    if (poses->size() >= static_cast<size_t>(kMaxTruthPoses))
      return Located(path, ln, 1,
                     "more than " + std::to_string(kMaxTruthPoses) +
                         " poses (the most a truth "
                         "file may hold)");
    for (size_t i = tum ? 1 : 0; i < (tum ? 4u : 6u); ++i) {
      const bool angle = !tum && i >= 3;
      const double lim = angle ? kMaxAngleDeg : kMaxTranslationM;
      if (!(std::fabs(v[i]) <= lim))
        return Located(
            path, ln, f[i].second,
            std::string(tum ? tum_keys[i] : csv_keys[i]) + ": expected " +
                (angle ? "an angle within ±360 degrees" : "a translation within ±10000 m") +
                ", got '" + ShownText(f[i].first) + "'");
    }
    if (!tum) {
      Eigen::Matrix<double, 6, 1> x;
      for (int i = 0; i < 6; ++i) x[i] = v[i];
      poses->push_back(Pose::FromVector(x));
      return std::string();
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
    return std::string();
  });
  if (!err.empty()) return err;
  if (poses->empty()) return path + ": expected at least one pose";
  return "";
}

std::unique_ptr<ImageReader> ImageReader::Open(const std::string& path, int width, int height,
                                               std::string* error) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<fs::path> paths;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") paths.push_back(e.path());
      if (paths.size() > static_cast<size_t>(kMaxRecordedFrames)) {
        *error = path + ": more than " + std::to_string(kMaxRecordedFrames) +
                 " images (the most one run takes)";
        return nullptr;
      }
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
    return std::make_unique<FolderReader>(std::move(paths), width, height);
  }
  if (std::string e = CheckInputFile(path, std::numeric_limits<std::uintmax_t>::max());
      !e.empty()) {
    *error = path + ": expected a folder of images or a video file (" + e + ")";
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
  // The frame size the container declares, checked before any frame is decoded.
  const int w = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
  const int h = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (w > 0 && h > 0 && (w != width || h != height)) {
    *error = path + ": its frames are " + std::to_string(w) + "x" + std::to_string(h) +
             " pixels, expected " + std::to_string(width) + "x" + std::to_string(height) +
             " (the calibration's)";
    return nullptr;
  }
  return std::make_unique<VideoReader>(path, std::move(cap));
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
