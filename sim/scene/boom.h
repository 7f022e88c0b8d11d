// The tanker's refuelling boom: an articulated chain of glTF nodes in assets/tanker.glb (boom >
// boom_telescope > boom_nozzle, vertices in the tanker frame at the rest pose, pitch 30 deg below
// the -Y axis from the pivot), moved here and drawn by the renderer as separate parts.
//
// Pose: pitch (deg below horizontal, about X_T through the pivot), roll (deg, lateral swing about
// Y_T through the pivot, positive toward +X_T), extension (m, the telescope and nozzle slide out
// along the boom axis): the axis is (sin p sin r, -cos p, -sin p cos r). The boom part is
// T(pivot) Ry(-roll) Rx(pitch - rest) T(-pivot);
// the telescope and nozzle add T(extension * rest axis) before it. By default (`follow`) the
// boom operator aims the boom at the receiver's receptacle (a point in the UAV frame) and extends
// it toward it, within the limits; otherwise the pose runs linearly from `from` to `to` over the
// trajectory's frames.
//
// Truth: a beacon is hidden by the boom when the segment from the camera centre to the beacon
// crosses one of the boom parts' triangles (Moller-Trumbore), computed from the geometry, never
// from pixels; the renderer is told (RenderView::beacon_occluded) and does not draw it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "render/mesh.h"

namespace mvrp {

struct BoomPose {
  double pitch_deg = 30, roll_deg = 0, extension_m = 0;
};

struct BoomOptions {
  bool enabled = false;  // a `boom:` section in the scene turns it on
  bool follow = true;    // aim at the receptacle; false: from -> to over the frames
  Eigen::Vector3d receptacle_uav{0, 2.0, 0.6};  // UAV frame, metres
  BoomPose from, to;
  double min_pitch_deg = 0, max_pitch_deg = 80, max_roll_deg = 25, max_extension_m = 6;
};

// The glTF node names of the parts, in the renderer's part order.
const std::array<const char*, 3>& BoomPartNames();
constexpr double kBoomRestPitchDeg = 30.0, kBoomLengthM = 15.0;
const Eigen::Vector3d& BoomPivotTanker();  // (0, -24, 1.3)

// The boom pose at frame `index` of `frames`, the tanker at uav_from_tanker (for `follow`).
BoomPose BoomPoseAt(const BoomOptions& o, int index, int frames,
                    const Eigen::Matrix4d& uav_from_tanker);

// tanker_from_rest of each part (BoomPartNames order).
std::vector<Eigen::Matrix4d> BoomTransforms(const BoomPose& p);

// For each beacon (tanker frame): true when the boom parts (rest-pose meshes moved by
// `transforms`) cross the segment from the camera centre to it.
std::vector<bool> BeaconsBehindBoom(const std::vector<MeshData>& parts,
                                    const std::vector<Eigen::Matrix4d>& transforms,
                                    const Eigen::Matrix4d& camera_from_tanker,
                                    const std::vector<Eigen::Vector3d>& beacons);

}  // namespace mvrp
