// Labels for training a learned detector on the harness's frames (`mvrp render --all --labels`),
// in the spirit of the SPEED datasets (Kisantal et al., ESA's pose estimation challenge): per frame
// a JSON file with the pose and each beacon's pixel truth and visibility, and one camera JSON.
//
// frame_NNNN.json:
//   {"frame": N, "image": "frame_NNNN.png",
//    "pose": {"x":…, "y":…, "z":…, "psi":…, "theta":…, "phi":…},   tanker in the UAV frame, m and
//    deg "q_camera_from_tanker": [w, x, y, z], "t_camera_from_tanker": [x, y, z],   camera frame, m
//    "beacons": [{"id": 0, "u":…, "v":…, "depth":…, "in_view": true, "visible": true}, …]}
// camera.json: image size, K (fx, fy, cx, cy and the 3x3 matrix), the distortion coefficients
// (OpenCV's k1, k2, p1, p2, k3: the scene's lens, through which the frames were rendered; zeros for
// a pinhole camera), the pitch and the beacon layout; SPEED's key names
// (Nu, Nv, cameraMatrix, distCoeffs) are given beside the harness's; camera.yaml: the same as an
// OpenCV FileStorage calibration.
//
// Pixels follow OpenCV's convention (integer = pixel centre, estimator/imaging_model.h); "visible"
// is the renderer's depth test, "in_view" in front and inside the image (sim/truth.h).
#pragma once

#include <string>
#include <vector>

#include "sim/scene/scene.h"
#include "sim/scene/truth.h"

namespace mvrp {

std::string FrameLabelJson(const Scene& scene, int frame, const std::string& image,
                           const Pose& truth, const std::vector<BeaconTruth>& beacons);
std::string CameraJson(const Scene& scene);
// The same camera as an OpenCV FileStorage YAML calibration (image_width, image_height,
// camera_matrix, distortion_coefficients), which `mvrp run --calibration` reads.
std::string CameraOpenCvYaml(const Scene& scene);

}  // namespace mvrp
