#include "sim/scene/boom.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace mvrp {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Vector3d RestAxis() {
  return Eigen::Vector3d(0, -std::cos(kBoomRestPitchDeg * kDeg),
                         -std::sin(kBoomRestPitchDeg * kDeg));
}

// Moller-Trumbore: the parameter t in (0, 1) along o + t d where the segment crosses the triangle.
bool SegmentHitsTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-12) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0 || u + v > 1) return false;
  const double t = e2.dot(q) * inv;
  return t > 1e-9 && t < 1 - 1e-9;
}

}  // namespace

const std::array<const char*, 3>& BoomPartNames() {
  static const std::array<const char*, 3> names = {"boom", "boom_telescope", "boom_nozzle"};
  return names;
}

const Eigen::Vector3d& BoomPivotTanker() {
  static const Eigen::Vector3d pivot(0, -24.0, 1.3);
  return pivot;
}

BoomPose BoomPoseAt(const BoomOptions& o, int index, int frames,
                    const Eigen::Matrix4d& uav_from_tanker) {
  BoomPose p;
  if (o.follow) {
    // The receptacle in the tanker frame, seen from the pivot.
    const Eigen::Matrix3d r = uav_from_tanker.block<3, 3>(0, 0);
    const Eigen::Vector3d rec =
        r.transpose() * (o.receptacle_uav - uav_from_tanker.block<3, 1>(0, 3)) - BoomPivotTanker();
    // Axis (sin p sin r, -cos p, -sin p cos r) through the receptacle.
    p.pitch_deg = std::atan2(std::hypot(rec.x(), rec.z()), -rec.y()) / kDeg;
    p.roll_deg = std::atan2(rec.x(), -rec.z()) / kDeg;
    p.extension_m = rec.norm() - kBoomLengthM;
  } else {
    const double s = frames > 1 ? static_cast<double>(index) / (frames - 1) : 0.0;
    p.pitch_deg = o.from.pitch_deg + s * (o.to.pitch_deg - o.from.pitch_deg);
    p.roll_deg = o.from.roll_deg + s * (o.to.roll_deg - o.from.roll_deg);
    p.extension_m = o.from.extension_m + s * (o.to.extension_m - o.from.extension_m);
  }
  p.pitch_deg = std::clamp(p.pitch_deg, o.min_pitch_deg, o.max_pitch_deg);
  p.roll_deg = std::clamp(p.roll_deg, -o.max_roll_deg, o.max_roll_deg);
  p.extension_m = std::clamp(p.extension_m, 0.0, o.max_extension_m);
  return p;
}

std::vector<Eigen::Matrix4d> BoomTransforms(const BoomPose& p) {
  const Eigen::Vector3d& c = BoomPivotTanker();
  Eigen::Affine3d boom =
      Eigen::Translation3d(c) * Eigen::AngleAxisd(-p.roll_deg * kDeg, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd((p.pitch_deg - kBoomRestPitchDeg) * kDeg, Eigen::Vector3d::UnitX()) *
      Eigen::Translation3d(-c);
  const Eigen::Affine3d slid = boom * Eigen::Translation3d(p.extension_m * RestAxis());
  return {boom.matrix(), slid.matrix(), slid.matrix()};
}

std::vector<bool> BeaconsBehindBoom(const std::vector<MeshData>& parts,
                                    const std::vector<Eigen::Matrix4d>& transforms,
                                    const Eigen::Matrix4d& camera_from_tanker,
                                    const std::vector<Eigen::Vector3d>& beacons) {
  std::vector<bool> hidden(beacons.size(), false);
  const Eigen::Matrix3d r = camera_from_tanker.block<3, 3>(0, 0);
  const Eigen::Vector3d eye = -r.transpose() * camera_from_tanker.block<3, 1>(0, 3);
  std::vector<Eigen::Vector3d> v;
  for (size_t k = 0; k < parts.size() && k < transforms.size(); ++k) {
    const MeshData& m = parts[k];
    const Eigen::Matrix4d& t = transforms[k];
    v.resize(m.vertex_count());
    for (size_t i = 0; i < v.size(); ++i)
      v[i] = (t * Eigen::Vector4d(m.positions[3 * i], m.positions[3 * i + 1],
                                  m.positions[3 * i + 2], 1.0))
                 .head<3>();
    for (size_t b = 0; b < beacons.size(); ++b) {
      if (hidden[b]) continue;
      const Eigen::Vector3d d = beacons[b] - eye;
      for (size_t f = 0; f + 2 < m.indices.size() && !hidden[b]; f += 3)
        hidden[b] =
            SegmentHitsTriangle(eye, d, v[m.indices[f]], v[m.indices[f + 1]], v[m.indices[f + 2]]);
    }
  }
  return hidden;
}

}  // namespace mvrp
