// The joint refinement of a calibration with Ceres, and its covariance. The only translation
// unit of the project that includes Ceres (its headers are slow to compile and it is linked by
// the stereo_calib target alone).
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <memory>

#include "calibrate_internal.hpp"

namespace stereo::internal {
namespace {

// r = observed - project(K, dist; R(aa) X + t): one corner in the left (or only) camera.
struct LeftCornerCost {
  LeftCornerCost(const Eigen::Vector3d& board_point, const Eigen::Vector2d& observed)
      : X(board_point), q(observed) {}

  template <typename T>
  bool operator()(const T* intrinsics, const T* camera_from_board, T* residual) const {
    const T point[3] = {T(X.x()), T(X.y()), T(X.z())};
    T in_camera[3];
    ceres::AngleAxisRotatePoint(camera_from_board, point, in_camera);
    for (int i = 0; i < 3; ++i) in_camera[i] += camera_from_board[3 + i];
    T pixel[2];
    ProjectThroughLens(intrinsics, in_camera, pixel);
    residual[0] = T(q.x()) - pixel[0];
    residual[1] = T(q.y()) - pixel[1];
    return true;
  }

  Eigen::Vector3d X;
  Eigen::Vector2d q;
};

// The same corner in the right camera: X_right = R_rl (R X + t) + t_rl.
struct RightCornerCost {
  RightCornerCost(const Eigen::Vector3d& board_point, const Eigen::Vector2d& observed)
      : X(board_point), q(observed) {}

  template <typename T>
  bool operator()(const T* intrinsics, const T* camera_from_board, const T* right_from_left,
                  T* residual) const {
    const T point[3] = {T(X.x()), T(X.y()), T(X.z())};
    T in_left[3], in_right[3];
    ceres::AngleAxisRotatePoint(camera_from_board, point, in_left);
    for (int i = 0; i < 3; ++i) in_left[i] += camera_from_board[3 + i];
    ceres::AngleAxisRotatePoint(right_from_left, in_left, in_right);
    for (int i = 0; i < 3; ++i) in_right[i] += right_from_left[3 + i];
    T pixel[2];
    ProjectThroughLens(intrinsics, in_right, pixel);
    residual[0] = T(q.x()) - pixel[0];
    residual[1] = T(q.y()) - pixel[1];
    return true;
  }

  Eigen::Vector3d X;
  Eigen::Vector2d q;
};

// r = pixel - (P X)_{0,1} / (P X)_2 for the row-major 3x4 matrix P.
struct ProjectionMatrixCost {
  ProjectionMatrixCost(const Eigen::Vector3d& point, const Eigen::Vector2d& observed)
      : X(point), q(observed) {}

  template <typename T>
  bool operator()(const T* P, T* residual) const {
    T x[3];
    for (int r = 0; r < 3; ++r) {
      x[r] = P[4 * r] * X.x() + P[4 * r + 1] * X.y() + P[4 * r + 2] * X.z() + P[4 * r + 3];
    }
    residual[0] = T(q.x()) - x[0] / x[2];
    residual[1] = T(q.y()) - x[1] / x[2];
    return true;
  }

  Eigen::Vector3d X;
  Eigen::Vector2d q;
};

ceres::LossFunction* MakeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kHuber:
      return new ceres::HuberLoss(scale);
    case RobustLoss::kCauchy:
      return new ceres::CauchyLoss(scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

// The five-parameter model keeps k4 k5 k6 at zero.
void HoldUnusedCoefficients(ceres::Problem& problem, double* intrinsics, LensModel lens) {
  if (lens == LensModel::kRational) return;
  problem.SetManifold(intrinsics, new ceres::SubsetManifold(kIntrinsicsSize, {9, 10, 11}));
}

std::vector<double> Sigmas(const Eigen::MatrixXd& covariance) {
  std::vector<double> sigma;
  for (Eigen::Index i = 0; i < covariance.rows(); ++i) {
    sigma.push_back(std::sqrt(std::max(0.0, covariance(i, i))));
  }
  return sigma;
}

}  // namespace

Expected<RefineResult> Refine(RefineProblem& p) {
  ceres::Problem problem;
  const std::size_t views = p.camera_from_board.size();
  HMI_CHECK(p.left.size() == views && (!p.stereo || p.right.size() == views));
  HMI_CHECK(p.left_outlier.empty() || p.left_outlier.size() == views);
  HMI_CHECK(p.right_outlier.empty() || p.right_outlier.size() == views);
  // Whether corner i of view v is left out (corner rejection).
  const auto left_out = [&](std::size_t v, std::size_t i) {
    return !p.left_outlier.empty() && !p.left_outlier[v].empty() && p.left_outlier[v][i];
  };
  const auto right_out = [&](std::size_t v, std::size_t i) {
    return !p.right_outlier.empty() && !p.right_outlier[v].empty() && p.right_outlier[v][i];
  };
  int residuals = 0;
  for (std::size_t v = 0; v < views; ++v) {
    double* pose = p.camera_from_board[v].data();
    for (std::size_t i = 0; i < p.board.size(); ++i) {
      if (!left_out(v, i)) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<LeftCornerCost, 2, kIntrinsicsSize, 6>(
                new LeftCornerCost(p.board[i], p.left[v][i])),
            MakeLoss(p.loss, p.loss_scale_px), p.left_intrinsics.data(), pose);
        residuals += 2;
      }
      if (!p.stereo || right_out(v, i)) continue;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RightCornerCost, 2, kIntrinsicsSize, 6, 6>(
              new RightCornerCost(p.board[i], p.right[v][i])),
          MakeLoss(p.loss, p.loss_scale_px), p.right_intrinsics.data(), pose,
          p.right_from_left.data());
      residuals += 2;
    }
  }
  HoldUnusedCoefficients(problem, p.left_intrinsics.data(), p.lens);
  if (p.stereo) HoldUnusedCoefficients(problem, p.right_intrinsics.data(), p.lens);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = p.max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    return Unexpected("the calibration refinement failed: " + summary.message);
  }
  RefineResult result;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;

  // Covariance of the parameters: (J^T J)^-1 at the solution, scaled by the residual variance
  // (Ceres assumes unit-variance residuals). DENSE_SVD: the problem is small, and a
  // rank-deficient one is reported rather than inverted.
  const int parameters =
      problem.NumParameters() - (p.lens == LensModel::kRational ? 0 : (p.stereo ? 6 : 3));
  const double variance = 2.0 * summary.final_cost / std::max(1, residuals - parameters);
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.null_space_rank = 0;  // a rank-deficient problem fails, never pseudo-inverted
  covariance_options.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks = {
      {p.left_intrinsics.data(), p.left_intrinsics.data()}};
  if (p.stereo) {
    blocks.emplace_back(p.right_intrinsics.data(), p.right_intrinsics.data());
    blocks.emplace_back(p.right_from_left.data(), p.right_from_left.data());
  }
  // Ceres reports a rank-deficient covariance through glog on stderr; here it is returned as
  // covariance_problem instead, so that a tool's stderr carries only its own messages.
  const int log_level = FLAGS_minloglevel;
  FLAGS_minloglevel = google::GLOG_FATAL;
  const bool computed = covariance.Compute(blocks, &problem);
  FLAGS_minloglevel = log_level;
  if (!computed) {
    result.covariance_problem =
        "the covariance is rank-deficient: some parameters are not determined by the views";
    return result;
  }
  const int n = IntrinsicsCount(p.lens);
  auto intrinsics_covariance = [&](const double* block) {
    Eigen::Matrix<double, kIntrinsicsSize, kIntrinsicsSize, Eigen::RowMajor> full;
    covariance.GetCovarianceBlock(block, block, full.data());
    return Eigen::MatrixXd(variance * full.topLeftCorner(n, n));
  };
  result.left_covariance = intrinsics_covariance(p.left_intrinsics.data());
  result.left_sigma = Sigmas(result.left_covariance);
  if (p.stereo) {
    result.right_covariance = intrinsics_covariance(p.right_intrinsics.data());
    result.right_sigma = Sigmas(result.right_covariance);
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> pose;
    covariance.GetCovarianceBlock(p.right_from_left.data(), p.right_from_left.data(), pose.data());
    result.translation_covariance = variance * pose.bottomRightCorner<3, 3>();
  }
  return result;
}

Expected<void> RefineProjectionMatrix(std::array<double, 12>& P,
                                      const std::vector<Eigen::Vector3d>& points,
                                      const std::vector<Eigen::Vector2d>& pixels) {
  ceres::Problem problem;
  for (std::size_t i = 0; i < points.size(); ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ProjectionMatrixCost, 2, 12>(
                                 new ProjectionMatrixCost(points[i], pixels[i])),
                             nullptr, P.data());
  }
  problem.SetManifold(P.data(), new ceres::SphereManifold<12>());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-15;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    return Unexpected("the refinement of the 3x4 matrix failed: " + summary.message);
  }
  return {};
}

}  // namespace stereo::internal
