#include "estimator/pnp.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

namespace mvrp {

bool SolvePnpPose(const Intrinsics& K, double pitch_deg,
                  const std::vector<Eigen::Vector3d>& beacons_tanker,
                  const std::vector<Eigen::Vector2d>& extracted, const std::vector<Match>& pairs,
                  const Pose& initial, Pose* pose) {
  if (pairs.size() < 3) return false;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const Match& m : pairs) {
    const Eigen::Vector3d& b = beacons_tanker.at(m.beacon);
    const Eigen::Vector2d& e = extracted.at(m.point);
    object.emplace_back(b.x(), b.y(), b.z());
    image.emplace_back(e.x(), e.y());
  }
  cv::Mat camera_matrix;
  cv::eigen2cv(K.K(), camera_matrix);
  const Eigen::Matrix4d guess = CameraFromTanker(initial, pitch_deg);
  cv::Mat R0, rvec, tvec;
  cv::eigen2cv(Eigen::Matrix3d(guess.block<3, 3>(0, 0)), R0);
  cv::Rodrigues(R0, rvec);
  cv::eigen2cv(Eigen::Vector3d(guess.block<3, 1>(0, 3)), tvec);

  bool ok = false;
  try {
    const Distortion& d = K.distortion;
    const cv::Mat dist = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
    ok = cv::solvePnP(object, image, camera_matrix,
                      d.IsZero() ? cv::noArray() : cv::InputArray(dist), rvec, tvec,
                      /*useExtrinsicGuess=*/true, cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception&) {
    return false;
  }
  if (!ok) return false;
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d R_e;
  Eigen::Vector3d t_e;
  cv::cv2eigen(R, R_e);
  cv::cv2eigen(tvec, t_e);
  if (!R_e.allFinite() || !t_e.allFinite()) return false;
  Eigen::Matrix4d camera_from_tanker = Eigen::Matrix4d::Identity();
  camera_from_tanker.block<3, 3>(0, 0) = R_e;
  camera_from_tanker.block<3, 1>(0, 3) = t_e;
  *pose = PoseFromCameraFromTanker(camera_from_tanker, pitch_deg);
  return true;
}

}  // namespace mvrp
