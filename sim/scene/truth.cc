#include "sim/scene/truth.h"

#include <cstdio>

#include "sim/scene/scene.h"
#include "util/format.h"

namespace mvrp {

std::vector<BeaconTruth> FrameTruth(const Scene& scene, const Pose& truth,
                                    const std::vector<bool>* rendered_visible) {
  const Eigen::Matrix4d c_from_t = CameraFromTanker(truth, scene.pitch_deg);
  std::vector<BeaconTruth> out;
  out.reserve(scene.beacons.size());
  for (const auto& b : scene.beacons) {
    const Projection p = Project(scene.intrinsics, c_from_t, b);
    BeaconTruth t;
    t.uv = p.uv;
    t.depth = p.depth;
    t.in_view = p.in_image;
    t.visible = t.in_view && (!rendered_visible || (*rendered_visible)[out.size()]);
    out.push_back(t);
  }
  return out;
}

std::string TruthCsvHeader(const std::string& visible_column) {
  return "frame,beacon,u,v,depth," + visible_column + "\n";
}

std::string TruthCsvRows(int frame, const std::vector<BeaconTruth>& truth, bool use_visible) {
  std::string out;
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto& t = truth[i];
    AppendFormat(&out, "%d,%zu,%.4f,%.4f,%.4f,%d\n", frame, i, t.uv.x(), t.uv.y(), t.depth,
                 (use_visible ? t.visible : t.in_view) ? 1 : 0);
  }
  return out;
}

}  // namespace mvrp
