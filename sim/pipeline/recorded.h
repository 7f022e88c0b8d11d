// Recorded frames (issue 14 part 2): `mvrp run` runs the pipeline on anyone's frames — a folder of
// images or a video — with a camera calibration, the scene's beacon layout, and optional truth.
//
// Calibration files (ReadCalibration), by content:
//   OpenCV FileStorage YAML (first line "%YAML:1.0", read with cv::FileStorage): image_width,
//     image_height, camera_matrix (3x3), distortion_coefficients (4, 5, 8, 12 or 14 values;
//     optional);
//   ROS camera_info YAML (read with yaml-cpp): image_width, image_height, camera_matrix {rows: 3,
//     cols: 3, data: [9]}, distortion_model (plumb_bob or rational_polynomial),
//     distortion_coefficients {data: [...]}; the other keys of camera_info (rectification_matrix,
//     ...) are ignored.
// With non-zero distortion coefficients the detected points are undistorted to the pinhole K
// (cv::undistortPoints with P = K, DetectorChain::CreateRecorded) before they reach the estimator;
// the detectors still see the distorted image.
//
// Truth poses (ReadTruthPoses): CSV rows x,y,z,psi,theta,phi (metres, degrees; the tanker in the
// UAV frame; an optional header) or TUM (`t tx ty tz qx qy qz qw`, as the sweep's trajectory_*.tum:
// the UAV-from-tanker rotation), one per frame in frame order.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/pipeline/external.h"
#include "sim/pipeline/frame_source.h"
#include "sim/scene/calibration.h"

namespace mvrp {

// "" or a located error. Lines may end in LF, CRLF or CR; translations within ±10 km and angles
// within ±360 degrees, as a scene's poses; at most kMaxTruthPoses poses.
constexpr int kMaxTruthPoses = 1 << 20;
constexpr std::uintmax_t kMaxFrameFileBytes = 256u << 20;  // one image of --images
constexpr int kMaxRecordedFrames = 1 << 20;                // images in one --images folder
std::string ReadTruthPoses(const std::string& path, std::vector<Pose>* poses);

// Images from a folder (*.png, *.jpg, *.jpeg, by name) or a video file (OpenCV).
class ImageReader {
 public:
  // nullptr and *error when the path is neither a folder with images nor a video OpenCV can open,
  // or a video whose declared frame size is not width x height (the calibration's). A folder's
  // image is read whole (at most kMaxFrameFileBytes, regular files only) and its header's size
  // checked against width x height before it is decoded; one that fails is a bad frame (a FIFO
  // among the images is not waited on). A video that ends before the frame count its container
  // declares warns once on stderr.
  static std::unique_ptr<ImageReader> Open(const std::string& path, int width, int height,
                                           std::string* error);
  virtual ~ImageReader() = default;
  // The next frame as RGB (CV_8UC3): true with *name; *rgb empty and *bad the reason when the
  // frame cannot be read (the run reports it and goes on). False at the end.
  virtual bool Next(cv::Mat* rgb, std::string* name, std::string* bad) = 0;
  // The number of frames when known in advance (a folder), else -1.
  virtual int Count() const = 0;
};

struct RecordedConfig {
  Calibration calibration;
  std::vector<Pose> truth;  // per frame; empty: no truth
  Visibility visible;       // optional (a rendered truth.csv): occlusion for the truth
};

// Recorded frames as a frame source (sim/pipeline/frame_source.h): each image's V channel, its
// file name and, with truth, the truth of its pose. A frame that cannot be read or has another size
// than the calibration's is yielded marked bad (with the reason), so the run reports it and goes
// on. Next fails with a one-line error when a truth pose or a visibility row is missing for a
// frame.
class RecordedSource : public FrameSource {
 public:
  // The scene, reader and config must outlive the source.
  RecordedSource(const Scene& scene, ImageReader* reader, const RecordedConfig& config,
                 std::string description);
  bool Next(SourceFrame* frame, std::string* error) override;
  int Count() const override { return reader_->Count(); }
  bool HasTruth() const override { return !config_.truth.empty(); }
  bool RenderedVisibility() const override { return !config_.visible.empty(); }
  std::string Description() const override { return description_; }

 private:
  const Scene& scene_;
  ImageReader* reader_;
  const RecordedConfig& config_;
  std::string description_;
  int next_ = 0;
  cv::Mat rgb_;
};

}  // namespace mvrp
