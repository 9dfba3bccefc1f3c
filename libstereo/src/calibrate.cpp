// Chessboard calibration: detection, OpenCV's closed-form seed, the joint refinement
// (calibrate_ceres.cpp), outlier rejection (whole views, and corners by the Hampel identifier of
// calibrate_outliers.cpp); the figures of merit and the derived matrices are in
// calibrate_merit.cpp.
#include "stereo/calibrate.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/calib3d.hpp>

#include "calibrate_internal.hpp"

namespace stereo {
namespace {

using internal::EpipolarError;
using internal::FromIntrinsics;
using internal::Intrinsics;
using internal::IntrinsicsCount;
using internal::IsOutlier;
using internal::kIntrinsicsSize;
using internal::PlaceInWorld;
using internal::ProjectionSigma;
using internal::Rectify;
using Progress = std::function<void(const std::string&)>;

std::string Fixed(double value, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

Intrinsics ToIntrinsics(const cv::Mat& K, const cv::Mat& D) {
  Intrinsics x{};
  x[0] = K.at<double>(0, 0);
  x[1] = K.at<double>(1, 1);
  x[2] = K.at<double>(0, 2);
  x[3] = K.at<double>(1, 2);
  for (int i = 0; i < static_cast<int>(D.total()) && i < 8; ++i) x[4 + i] = D.at<double>(i);
  return x;
}

std::array<double, 6> ToPose(const cv::Mat& rvec, const cv::Mat& tvec) {
  return {rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2),
          tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)};
}

Eigen::Matrix3d Rotation(const std::array<double, 6>& pose) {
  const Eigen::Vector3d aa(pose[0], pose[1], pose[2]);
  const double angle = aa.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, aa / angle).toRotationMatrix();
}
Eigen::Vector3d Translation(const std::array<double, 6>& pose) {
  return {pose[3], pose[4], pose[5]};
}

// The state one solve works on: OpenCV-style corners per view, the active views, the problem.
struct Solve {
  const std::vector<BoardView>* views = nullptr;
  std::vector<cv::Point3f> board;
  std::vector<int> active;          // indices into *views
  internal::RefineProblem problem;  // parameters for every view (inactive ones kept)
  internal::RefineResult refined;
};

std::vector<Eigen::Vector2d> ToEigen(const std::vector<cv::Point2f>& points) {
  std::vector<Eigen::Vector2d> out;
  for (const cv::Point2f& p : points) out.emplace_back(p.x, p.y);
  return out;
}

// The refinement of the active views, starting from the parameters in s.problem.
Expected<void> RefineActive(Solve& s, const CalibrationOptions& options) {
  internal::RefineProblem sub = s.problem;
  sub.left.clear();
  sub.right.clear();
  sub.left_outlier.clear();
  sub.right_outlier.clear();
  sub.camera_from_board.clear();
  for (const int v : s.active) {
    sub.left.push_back(s.problem.left[v]);
    sub.left_outlier.push_back(s.problem.left_outlier[v]);
    if (s.problem.stereo) {
      sub.right.push_back(s.problem.right[v]);
      sub.right_outlier.push_back(s.problem.right_outlier[v]);
    }
    sub.camera_from_board.push_back(s.problem.camera_from_board[v]);
  }
  sub.loss = options.loss;
  sub.loss_scale_px = options.loss_scale_px;
  sub.max_iterations = options.max_iterations;
  auto refined = internal::Refine(sub);
  if (!refined) return refined.error();
  s.refined = std::move(*refined);
  s.problem.left_intrinsics = sub.left_intrinsics;
  s.problem.right_intrinsics = sub.right_intrinsics;
  s.problem.right_from_left = sub.right_from_left;
  for (std::size_t i = 0; i < s.active.size(); ++i) {
    s.problem.camera_from_board[s.active[i]] = sub.camera_from_board[i];
  }
  return {};
}

// Residuals (observed - projected) of view v in one camera.
std::vector<Eigen::Vector2d> Residuals(const Solve& s, int v, bool right) {
  const auto& p = s.problem;
  const Eigen::Matrix3d R = Rotation(p.camera_from_board[v]);
  const Eigen::Vector3d t = Translation(p.camera_from_board[v]);
  const Eigen::Matrix3d R_rl = Rotation(p.right_from_left);
  const Eigen::Vector3d t_rl = Translation(p.right_from_left);
  const auto& observed = right ? p.right[v] : p.left[v];
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < p.board.size(); ++i) {
    Eigen::Vector3d X = R * p.board[i] + t;
    if (right) X = R_rl * X + t_rl;
    Eigen::Vector2d pixel;
    internal::ProjectThroughLens((right ? p.right_intrinsics : p.left_intrinsics).data(), X.data(),
                                 pixel.data());
    out.push_back(observed[i] - pixel);
  }
  return out;
}

double SquaredSum(const std::vector<Eigen::Vector2d>& residuals) {
  double sum = 0.0;
  for (const auto& r : residuals) sum += r.squaredNorm();
  return sum;
}

std::vector<ViewFit> Fits(const Solve& s) {
  std::vector<ViewFit> fits;
  const auto& views = *s.views;
  for (std::size_t v = 0; v < views.size(); ++v) {
    ViewFit fit;
    fit.name = views[v].name;
    fit.rejected =
        std::find(s.active.begin(), s.active.end(), static_cast<int>(v)) == s.active.end();
    fit.camera_from_board_R = Rotation(s.problem.camera_from_board[v]);
    fit.camera_from_board_t = Translation(s.problem.camera_from_board[v]);
    fit.residual_left = Residuals(s, static_cast<int>(v), false);
    fit.corners_left = views[v].left;
    if (!fit.rejected) {
      fit.outlier_left = s.problem.left_outlier[v];
      fit.corners_rejected_left =
          static_cast<int>(std::count(fit.outlier_left.begin(), fit.outlier_left.end(), true));
    }
    const double n = static_cast<double>(fit.residual_left.size());
    const double left = SquaredSum(fit.residual_left);
    fit.rms_left_px = std::sqrt(left / n);
    fit.rms_px = fit.rms_left_px;
    if (s.problem.stereo) {
      fit.residual_right = Residuals(s, static_cast<int>(v), true);
      fit.corners_right = views[v].right;
      if (!fit.rejected) {
        fit.outlier_right = s.problem.right_outlier[v];
        fit.corners_rejected_right =
            static_cast<int>(std::count(fit.outlier_right.begin(), fit.outlier_right.end(), true));
      }
      const double right = SquaredSum(fit.residual_right);
      fit.rms_right_px = std::sqrt(right / n);
      fit.rms_px = std::sqrt((left + right) / (2.0 * n));
    }
    fits.push_back(std::move(fit));
  }
  return fits;
}

// RMS over the active views: both cameras, or one of them (`side` 0 both, 1 left, 2 right).
double ActiveRms(const std::vector<ViewFit>& fits, int side) {
  double sum = 0.0, count = 0.0;
  for (const ViewFit& f : fits) {
    if (f.rejected) continue;
    if (side != 2) sum += SquaredSum(f.residual_left), count += f.residual_left.size();
    if (side != 1) sum += SquaredSum(f.residual_right), count += f.residual_right.size();
  }
  return count > 0 ? std::sqrt(sum / count) : 0.0;
}

// RMS over the corners of the active views that corner rejection kept: both cameras, or one
// of them (`side` as ActiveRms).
double InlierRms(const std::vector<ViewFit>& fits, int side_wanted) {
  double sum = 0.0, count = 0.0;
  for (const ViewFit& f : fits) {
    if (f.rejected) continue;
    for (int side = 0; side < 2; ++side) {
      if (side_wanted != 0 && side_wanted != side + 1) continue;
      const auto& residuals = side ? f.residual_right : f.residual_left;
      const auto& outlier = side ? f.outlier_right : f.outlier_left;
      for (std::size_t i = 0; i < residuals.size(); ++i) {
        if (!IsOutlier(outlier, i)) sum += residuals[i].squaredNorm(), count += 1.0;
      }
    }
  }
  return count > 0 ? std::sqrt(sum / count) : 0.0;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// OpenCV's closed-form-seeded estimates: cv::calibrateCamera per camera, then the stereo pose
// with the intrinsics held (cv::stereoCalibrate, CALIB_FIX_INTRINSIC).
Expected<void> Seed(Solve& s, cv::Size size, const CalibrationOptions& options) {
  const auto& views = *s.views;
  const int flags = options.lens == LensModel::kRational ? cv::CALIB_RATIONAL_MODEL : 0;
  std::vector<std::vector<cv::Point3f>> object(views.size(), s.board);
  std::vector<std::vector<cv::Point2f>> left, right;
  for (const BoardView& v : views) {
    left.push_back(v.left);
    right.push_back(v.right);
  }
  cv::Mat K1, D1, K2, D2;
  std::vector<cv::Mat> rvecs, tvecs, ignored_r, ignored_t;
  try {
    cv::calibrateCamera(object, left, size, K1, D1, rvecs, tvecs, flags);
    if (s.problem.stereo) {
      cv::calibrateCamera(object, right, size, K2, D2, ignored_r, ignored_t, flags);
      cv::Mat R, T, E, F;
      cv::stereoCalibrate(object, left, right, K1, D1, K2, D2, size, R, T, E, F,
                          cv::CALIB_FIX_INTRINSIC | flags);
      cv::Mat rvec;
      cv::Rodrigues(R, rvec);
      s.problem.right_from_left = ToPose(rvec, T);
      s.problem.right_intrinsics = ToIntrinsics(K2, D2);
    }
  } catch (const cv::Exception& e) {
    return Unexpected("OpenCV's calibration of the views failed: " + e.err);
  }
  s.problem.left_intrinsics = ToIntrinsics(K1, D1);
  for (std::size_t v = 0; v < views.size(); ++v) {
    s.problem.camera_from_board.push_back(ToPose(rvecs[v], tvecs[v]));
  }
  return {};
}

// The rejections a solve works with: the views in use, and per view the corners left out.
struct Rejection {
  std::vector<int> active;
  std::vector<std::vector<bool>> left_outlier, right_outlier;
};

int CountTrue(const std::vector<bool>& flags) {
  return static_cast<int>(std::count(flags.begin(), flags.end(), true));
}

int RejectedCorners(const Solve& s) {
  int count = 0;
  for (const int v : s.active) {
    count += CountTrue(s.problem.left_outlier[v]);
    if (s.problem.stereo) count += CountTrue(s.problem.right_outlier[v]);
  }
  return count;
}

// No flag set: stored as an empty vector, so that "no outliers" compares equal however reached.
std::vector<bool> Compact(std::vector<bool> flags) {
  return CountTrue(flags) > 0 ? flags : std::vector<bool>{};
}

// Corner rejection at the current solution (`fits`): the Hampel identifier over the residuals
// of every corner of the active views, both cameras, sets next's outlier flags. Returns the test.
internal::CornerOutliers RejectCorners(const Solve& s, const std::vector<ViewFit>& fits, double k,
                                       Rejection& next) {
  const bool stereo = s.problem.stereo;
  std::vector<const std::vector<Eigen::Vector2d>*> sets;
  for (const int v : s.active) {
    sets.push_back(&fits[v].residual_left);
    if (stereo) sets.push_back(&fits[v].residual_right);
  }
  internal::CornerOutliers test = internal::FindCornerOutliers(sets, k);
  std::size_t set = 0;
  for (const int v : s.active) {
    next.left_outlier[v] = Compact(test.outlier[set++]);
    if (stereo) next.right_outlier[v] = Compact(test.outlier[set++]);
  }
  return test;
}

// Once the rejected corners have settled: a view that has lost more than half its corners in a
// camera is taken out of next.active (its pose rests on too few corners, and a view that fits
// that badly is better judged as a whole).
void RejectMostlyOutlierViews(const Solve& s, const std::vector<ViewFit>& fits, Rejection& next,
                              const Progress& say) {
  const int corners = static_cast<int>(s.problem.board.size());
  next.active.clear();
  for (const int v : s.active) {
    const int worst = std::max(fits[v].corners_rejected_left, fits[v].corners_rejected_right);
    if (2 * worst <= corners) {
      next.active.push_back(v);
      continue;
    }
    say("rejected " + fits[v].name + ": " + std::to_string(worst) + " of " +
        std::to_string(corners) + " corners in one camera are outliers");
    next.left_outlier[v].clear();
    next.right_outlier[v].clear();
  }
}

// View rejection at the current solution: a view whose RMS (both cameras, every corner)
// exceeds `factor` x the median view RMS is taken out of next.active.
void RejectViews(const Solve& s, const std::vector<ViewFit>& fits, double factor, Rejection& next,
                 const Progress& say) {
  std::vector<double> rms;
  for (const int v : s.active) rms.push_back(fits[v].rms_px);
  const double limit = factor * Median(rms);
  next.active.clear();
  for (const int v : s.active) {
    if (fits[v].rms_px <= limit) {
      next.active.push_back(v);
      continue;
    }
    say("rejected " + fits[v].name + ": RMS " + Fixed(fits[v].rms_px) + " px > " + Fixed(limit) +
        " px (" + Fixed(factor, 1) + " x the median)");
    next.left_outlier[v].clear();
    next.right_outlier[v].clear();
  }
}

Expected<Calibration> Calibrate(const std::vector<BoardView>& views, cv::Size size,
                                const Chessboard& board, const CalibrationOptions& options,
                                bool stereo, const Progress& progress) {
  if (auto valid = options.Validate(); !valid) return valid.error();
  if (size.width <= 0 || size.height <= 0) return Unexpected("the image size is not positive");
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  const std::size_t corners = static_cast<std::size_t>(board.columns) * board.rows;
  for (const BoardView& v : views) {
    if (v.left.size() != corners || (stereo && v.right.size() != corners)) {
      return Unexpected(v.name + ": " + std::to_string(v.left.size()) + " corners, but the " +
                        std::to_string(board.columns) + "x" + std::to_string(board.rows) +
                        " board has " + std::to_string(corners));
    }
  }
  if (static_cast<int>(views.size()) < options.min_views) {
    return Unexpected("only " + std::to_string(views.size()) + " views with the board found; " +
                      std::to_string(options.min_views) + " are needed");
  }

  Solve s;
  s.views = &views;
  s.board = ChessboardPoints(board);
  s.problem.lens = options.lens;
  s.problem.stereo = stereo;
  for (const cv::Point3f& X : s.board) s.problem.board.emplace_back(X.x, X.y, X.z);
  for (const BoardView& v : views) {
    s.problem.left.push_back(ToEigen(v.left));
    if (stereo) s.problem.right.push_back(ToEigen(v.right));
  }
  s.problem.left_outlier.resize(views.size());
  s.problem.right_outlier.resize(views.size());
  s.active.resize(views.size());
  std::iota(s.active.begin(), s.active.end(), 0);

  say("seeding from OpenCV's estimates (" + std::to_string(views.size()) + " views)");
  if (auto seeded = Seed(s, size, options); !seeded) return seeded.error();
  Calibration c;
  double rms_all = 0.0;
  internal::CornerOutliers corner_test;
  for (int round = 1;; ++round) {
    if (options.refine) {
      say("refining " + std::to_string(s.active.size()) + " views jointly (Ceres)" +
          (options.corner_reject_k > 0.0
               ? ", " + std::to_string(RejectedCorners(s)) + " corners left out"
               : std::string()));
      if (auto refined = RefineActive(s, options); !refined) return refined.error();
    }
    c.views = Fits(s);
    c.rejection_rounds = round;
    if (round == 1) rms_all = ActiveRms(c.views, 0);
    // What the next solve leaves out: the corners the Hampel identifier finds at this solution;
    // once those have settled, the views that fit far worse than the median view.
    Rejection next{s.active, s.problem.left_outlier, s.problem.right_outlier};
    if (options.corner_reject_k > 0.0) {
      corner_test = RejectCorners(s, c.views, options.corner_reject_k, next);
    }
    bool changed = next.left_outlier != s.problem.left_outlier ||
                   next.right_outlier != s.problem.right_outlier;
    if (!changed && options.corner_reject_k > 0.0) {
      RejectMostlyOutlierViews(s, c.views, next, say);
      changed = next.active != s.active;
    }
    if (!changed && options.reject_factor > 0.0) {
      RejectViews(s, c.views, options.reject_factor, next, say);
      changed = next.active != s.active;
    }
    if (!changed) break;
    if (static_cast<int>(next.active.size()) < options.min_views) {
      return Unexpected("rejecting the outlier views leaves " + std::to_string(next.active.size()) +
                        " views; " + std::to_string(options.min_views) + " are needed");
    }
    if (round >= options.max_rejection_rounds) {
      c.rejection_settled = false;
      say("outlier rejection did not settle in " + std::to_string(round) +
          " solves; the last solution stands");
      break;
    }
    s.active = next.active;
    s.problem.left_outlier = next.left_outlier;
    s.problem.right_outlier = next.right_outlier;
    if (!options.refine) {
      // Without the refinement the rejections cannot change the solution: one round.
      c.views = Fits(s);
      break;
    }
  }

  c.stereo = stereo;
  c.image_size = size;
  c.board = board;
  c.lens = options.lens;
  c.iterations = s.refined.iterations;
  c.left = FromIntrinsics(s.problem.left_intrinsics, options.lens);
  c.left.sigma = s.refined.left_sigma;
  c.left.rms_px = ActiveRms(c.views, 1);
  c.left.rms_inliers_px = InlierRms(c.views, 1);
  c.left.projection_sigma_px =
      ProjectionSigma(s.problem.left_intrinsics, s.refined.left_covariance, options.lens, size);
  c.rms_px = ActiveRms(c.views, 0);
  c.rms_all_views_px = rms_all;
  c.rms_inliers_px = InlierRms(c.views, 0);
  c.corner_sigma_px = corner_test.sigma_px;
  c.corner_threshold_px = corner_test.threshold_px;
  for (const ViewFit& f : c.views) {
    if (f.rejected) continue;
    c.corners_used += static_cast<int>(f.residual_left.size() + f.residual_right.size());
    c.corners_rejected += f.corners_rejected_left + f.corners_rejected_right;
  }
  for (const ViewFit& f : c.views) {
    if (f.rejected) c.rejected.push_back(f.name);
  }
  if (stereo) {
    c.right = FromIntrinsics(s.problem.right_intrinsics, options.lens);
    c.right.sigma = s.refined.right_sigma;
    c.right.rms_px = ActiveRms(c.views, 2);
    c.right.rms_inliers_px = InlierRms(c.views, 2);
    c.right.projection_sigma_px =
        ProjectionSigma(s.problem.right_intrinsics, s.refined.right_covariance, options.lens, size);
    c.R = Rotation(s.problem.right_from_left);
    c.T = Translation(s.problem.right_from_left);
    c.baseline_m = c.T.norm();
    const Eigen::Vector3d u = c.T / c.baseline_m;
    c.baseline_sigma_m = std::sqrt(std::max(0.0, u.dot(s.refined.translation_covariance * u)));
    c.epipolar_error_px = EpipolarError(c, views, false);
    c.epipolar_error_inliers_px = EpipolarError(c, views, true);
    Rectify(c);
  }
  if (!std::isfinite(c.rms_px) || !c.left.K.allFinite() || !c.T.allFinite()) {
    return Unexpected("the calibration did not converge to finite values");
  }
  if (auto placed = PlaceInWorld(c, options.world); !placed) return placed.error();
  return c;
}

}  // namespace

Expected<void> CalibrationOptions::Validate() const {
  if (!std::isfinite(reject_factor) || reject_factor < 0.0 ||
      (reject_factor > 0.0 && reject_factor <= 1.0)) {
    return Unexpected("reject factor " + std::to_string(reject_factor) +
                      " must be 0 (off) or above 1 (times the median view RMS)");
  }
  if (!std::isfinite(corner_reject_k) || corner_reject_k < 0.0 ||
      (corner_reject_k > 0.0 && corner_reject_k <= 1.0)) {
    return Unexpected("corner rejection k " + std::to_string(corner_reject_k) +
                      " must be 0 (off) or above 1 (times the residuals' robust sigma)");
  }
  if (max_rejection_rounds < 1) return Unexpected("max_rejection_rounds must be at least 1");
  if (!std::isfinite(loss_scale_px) || loss_scale_px <= 0.0) {
    return Unexpected("loss scale " + std::to_string(loss_scale_px) +
                      " must be a positive number of pixels");
  }
  if (min_views < 3) return Unexpected("min_views must be at least 3");
  if (max_iterations < 1) return Unexpected("max_iterations must be at least 1");
  return {};
}

Expected<Calibration> CalibrateCamera(const std::vector<BoardView>& views, cv::Size image_size,
                                      const Chessboard& board, const CalibrationOptions& options,
                                      const Progress& progress) {
  return Calibrate(views, image_size, board, options, false, progress);
}

Expected<Calibration> CalibrateStereo(const std::vector<BoardView>& views, cv::Size image_size,
                                      const Chessboard& board, const CalibrationOptions& options,
                                      const Progress& progress) {
  return Calibrate(views, image_size, board, options, true, progress);
}

}  // namespace stereo
