#include "estimator/lm_pose.h"

#include <ceres/ceres.h>

#include <cmath>
#include <limits>
#include <memory>

namespace mvrp {
namespace {

// Reprojection residual of one beacon (§4.1, §4.3). With params = (x, y, z, psi, theta, phi)
// (metres, radians) and the beacon FP_T in the tanker frame,
//     p_C = M(params) FP_T = M_e Rx(alpha)^T (t + Rz(psi) Rx(theta) Ry(phi) FP_T),
//     r   = ( fx x_C / z_C + u0 - u_E ,  fy y_C / z_C + v0 - v_E ),
// where (u_E, v_E) is the matched extracted point (with lens distortion, the normalised point is
// distorted before K: PixelFromCamera). Undefined (returns false) for z_C <= 0.
struct ReprojectionError {
  ReprojectionError(const Intrinsics& K, double pitch_rad, const Eigen::Vector3d& p_tanker,
                    const Eigen::Vector2d& observed, const Eigen::Matrix2d* whitening = nullptr)
      : K(K), pitch_rad(pitch_rad), p_t(p_tanker), uv(observed), weighted(whitening != nullptr) {
    if (whitening) w = *whitening;
  }

  template <typename T>
  bool operator()(const T* const params, T* residuals) const {
    const T point[3] = {T(p_t.x()), T(p_t.y()), T(p_t.z())};
    T p_c[3];
    CameraFromTankerPoint(params, pitch_rad, point, p_c);
    if (!(p_c[2] > T(kMinDepth))) return false;
    T px[2];
    PixelFromCamera(K, p_c, px);
    residuals[0] = px[0] - T(uv.x());
    residuals[1] = px[1] - T(uv.y());
    if (weighted) {
      const T r0 = residuals[0], r1 = residuals[1];
      residuals[0] = T(w(0, 0)) * r0 + T(w(0, 1)) * r1;
      residuals[1] = T(w(1, 0)) * r0 + T(w(1, 1)) * r1;
    }
    return true;
  }

  static ceres::CostFunction* Create(const Intrinsics& K, double pitch_rad,
                                     const Eigen::Vector3d& p_tanker,
                                     const Eigen::Vector2d& observed,
                                     const Eigen::Matrix2d* whitening = nullptr) {
    return new ceres::AutoDiffCostFunction<ReprojectionError, 2, 6>(
        new ReprojectionError(K, pitch_rad, p_tanker, observed, whitening));
  }

  static constexpr double kMinDepth = 1e-6;  // metres
  Intrinsics K;
  double pitch_rad;
  Eigen::Vector3d p_t;
  Eigen::Vector2d uv;
  bool weighted = false;
  Eigen::Matrix2d w = Eigen::Matrix2d::Identity();
};

}  // namespace

bool SolveLmPose(const Intrinsics& K, double pitch_deg,
                 const std::vector<Eigen::Vector3d>& beacons_tanker,
                 const std::vector<Eigen::Vector2d>& extracted, const std::vector<Match>& pairs,
                 const Pose& initial, const LmPoseOptions& options, Pose* pose,
                 LmPoseSummary* summary, const PointWhitenings* whitenings) {
  LmPoseSummary local;
  LmPoseSummary& s = summary ? *summary : local;
  s = LmPoseSummary{};
  if (pairs.size() < 3) {
    s.message = "fewer than 3 pairs";
    return false;
  }
  const double pitch_rad = DegToRad(pitch_deg);
  Eigen::Matrix<double, 6, 1> params = initial.Params();

  ceres::Problem::Options problem_options;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  for (const Match& m : pairs) {
    problem.AddResidualBlock(
        ReprojectionError::Create(K, pitch_rad, beacons_tanker.at(m.beacon), extracted.at(m.point),
                                  whitenings ? &whitenings->at(m.point) : nullptr),
        nullptr, params.data());
  }

  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_QR;
  o.num_threads = 1;
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;

  ceres::Solver::Summary summary_ceres;
  ceres::Solve(o, &problem, &summary_ceres);
  s.iterations = summary_ceres.num_successful_steps + summary_ceres.num_unsuccessful_steps;
  s.initial_cost = summary_ceres.initial_cost;
  s.final_cost = summary_ceres.final_cost;
  s.message = summary_ceres.message;
  s.converged = summary_ceres.termination_type == ceres::CONVERGENCE;
  s.usable = summary_ceres.IsSolutionUsable() && params.allFinite();
  if (!s.usable) return false;
  *pose = Pose::FromParams(params);
  return true;
}

bool ProjectionJacobian(const Intrinsics& K, double pitch_deg,
                        const std::vector<Eigen::Vector3d>& beacons_tanker, const Pose& pose,
                        Eigen::Matrix<double, Eigen::Dynamic, 6>* jacobian) {
  const double pitch_rad = DegToRad(pitch_deg);
  const Eigen::Matrix<double, 6, 1> params = pose.Params();
  const double* parameter_blocks[1] = {params.data()};
  jacobian->resize(2 * static_cast<int>(beacons_tanker.size()), 6);
  for (size_t i = 0; i < beacons_tanker.size(); ++i) {
    std::unique_ptr<ceres::CostFunction> f(
        ReprojectionError::Create(K, pitch_rad, beacons_tanker[i], Eigen::Vector2d::Zero()));
    double residuals[2];
    Eigen::Matrix<double, 2, 6, Eigen::RowMajor> J;
    double* jacobians[1] = {J.data()};
    if (!f->Evaluate(parameter_blocks, residuals, jacobians)) return false;
    jacobian->block<2, 6>(2 * static_cast<int>(i), 0) = J;
  }
  return true;
}

double ReprojectionRms(const Intrinsics& K, double pitch_deg,
                       const std::vector<Eigen::Vector3d>& beacons_tanker,
                       const std::vector<Eigen::Vector2d>& extracted,
                       const std::vector<Match>& pairs, const Pose& pose) {
  if (pairs.empty()) return 0;
  const Eigen::Matrix4d camera_from_tanker = CameraFromTanker(pose, pitch_deg);
  double sum = 0;
  for (const Match& m : pairs) {
    const Projection p = Project(K, camera_from_tanker, beacons_tanker.at(m.beacon));
    if (!p.in_front) return std::numeric_limits<double>::infinity();
    sum += (p.uv - extracted.at(m.point)).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(pairs.size()));
}

}  // namespace mvrp
