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
// The estimator's camera is a pinhole (issue 12 will add distortion to the imaging model): with
// non-zero coefficients the detected points are undistorted to the pinhole K (cv::undistortPoints
// with P = K) before they reach the estimator; the detectors still see the distorted image.
//
// Truth poses (ReadTruthPoses): CSV rows x,y,z,psi,theta,phi (metres, degrees; the tanker in the
// UAV frame; an optional header) or TUM (`t tx ty tz qx qy qz qw`, as the sweep's trajectory_*.tum:
// the UAV-from-tanker rotation), one per frame in frame order.
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/calibration.h"
#include "sim/external.h"
#include "sim/sweep.h"

namespace mvrp {

// "" or a located error.
std::string ReadTruthPoses(const std::string& path, std::vector<Pose>* poses);

// Frames from a folder of images (*.png, *.jpg, *.jpeg, by name) or a video file (OpenCV).
class FrameSource {
 public:
  // nullptr and *error when the path is neither a folder with images nor a video OpenCV can open.
  static std::unique_ptr<FrameSource> Open(const std::string& path, std::string* error);
  virtual ~FrameSource() = default;
  // The next frame as RGB (CV_8UC3): true with *name; *rgb empty and *bad the reason when the
  // frame cannot be read (the run reports it and goes on). False at the end.
  virtual bool Next(cv::Mat* rgb, std::string* name, std::string* bad) = 0;
  // The number of frames when known in advance (a folder), else -1.
  virtual int Count() const = 0;
};

struct RecordedConfig {
  std::vector<std::string> detectors;  // built-in (vision registry) names
  Calibration calibration;
  std::vector<Pose> truth;  // per frame; empty: no truth
  Pose prior;               // the chain's initial value at the first frame
  Visibility visible;       // optional (a rendered truth.csv): occlusion for the truth
};

struct RecordedFrame {
  int frame = 0;
  std::string name;  // the image's file name, or "VIDEO#N"
  std::string bad;   // "" when read, else why it was skipped
};

struct RecordedResult {
  std::vector<FrameRow> rows;  // as the sweep's (truth columns zero without truth)
  std::vector<RecordedFrame> frames;
  std::string truth_csv;  // with truth
  int bad = 0;
};

// Runs the chains over the frames. Bad frames (unreadable, wrong size) are skipped, listed in
// result->frames with the reason and printed by `report` (may be empty); each chain carries its
// estimate over them as over a lost frame. "" or a one-line error (a scene the calibration's camera
// cannot hold, missing truth for a frame).
std::string RunRecorded(const Scene& scene, FrameSource* source, const RecordedConfig& config,
                        const std::function<void(const RecordedFrame&)>& report,
                        RecordedResult* result);

// Without truth: frames.csv less the truth-dependent columns (x..phi, n_visible, n_miss).
std::string EstimatesCsv(const std::vector<FrameRow>& rows);
// frame,image,read (1, or 0 and the reason).
std::string InputsCsv(const std::vector<RecordedFrame>& frames);

}  // namespace mvrp
