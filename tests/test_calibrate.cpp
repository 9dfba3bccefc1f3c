// stereo/calibrate.hpp: OpenCV's real stereo sample against cv::stereoCalibrate on the same
// corners, rendered views against the cameras that rendered them, and the written formats.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <tuple>

#include "calibrate_fixtures.hpp"
#include "stereo/calibrate.hpp"
#include "stereo/scene.hpp"

namespace {

using stereo::BoardView;
using stereo::Calibration;
using stereo::CalibrationOptions;
using stereo::testing::OpenCvSampleFolder;
using stereo::testing::OpenCvSampleNumbers;
using stereo::testing::SyntheticRig;

const stereo::Chessboard kSampleBoard{9, 6, 0.025};
const cv::Size kSampleSize(640, 480);

// The 13 sample pairs' corners, detected once for the whole suite.
const std::vector<BoardView>& SampleViews() {
  static const std::vector<BoardView> views = [] {
    std::vector<BoardView> out;
    const auto folder = OpenCvSampleFolder();
    if (folder.empty()) return out;
    for (const std::string& n : OpenCvSampleNumbers()) {
      BoardView view;
      view.name = "left" + n + ".jpg";
      for (const char* side : {"left", "right"}) {
        const auto file = folder / (side + n + ".jpg");
        const cv::Mat image = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
        if (image.size() != kSampleSize) {
          ADD_FAILURE() << file << ": not a 640x480 image";
          return std::vector<BoardView>{};
        }
        auto corners = stereo::DetectChessboard(image, kSampleBoard);
        if (!corners) {
          ADD_FAILURE() << file << ": " << corners.error().message;
          return std::vector<BoardView>{};
        }
        (std::string(side) == "left" ? view.left : view.right) = *corners;
      }
      stereo::MatchCornerOrder(view);
      out.push_back(view);
    }
    return out;
  }();
  return views;
}

struct OpenCvStereo {
  cv::Mat K1, D1, K2, D2, R, T;
  double rms = 0.0;
};

// cv::stereoCalibrate with free five-parameter intrinsics (seeded by cv::calibrateCamera of each
// camera) on exactly the corners the project calibrates from.
OpenCvStereo OpenCvStereoCalibrate(const std::vector<BoardView>& views) {
  std::vector<std::vector<cv::Point3f>> object(views.size(),
                                               stereo::ChessboardPoints(kSampleBoard));
  std::vector<std::vector<cv::Point2f>> left, right;
  for (const BoardView& v : views) {
    left.push_back(v.left);
    right.push_back(v.right);
  }
  OpenCvStereo cv_result;
  std::vector<cv::Mat> r, t;
  cv::calibrateCamera(object, left, kSampleSize, cv_result.K1, cv_result.D1, r, t);
  cv::calibrateCamera(object, right, kSampleSize, cv_result.K2, cv_result.D2, r, t);
  cv::Mat E, F;
  cv_result.rms = cv::stereoCalibrate(
      object, left, right, cv_result.K1, cv_result.D1, cv_result.K2, cv_result.D2, kSampleSize,
      cv_result.R, cv_result.T, E, F, cv::CALIB_USE_INTRINSIC_GUESS,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-12));
  return cv_result;
}

// The RMS of a calibration recomputed independently through cv::projectPoints.
double ProjectedRms(const Calibration& c, const std::vector<BoardView>& views) {
  const std::vector<cv::Point3f> points = stereo::ChessboardPoints(c.board);
  cv::Mat K1, K2, R;
  cv::eigen2cv(c.left.K, K1);
  cv::eigen2cv(c.right.K, K2);
  double sum = 0.0;
  int count = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (c.views[v].rejected) continue;
    const Eigen::Matrix3d R_left = c.views[v].camera_from_board_R;
    const Eigen::Vector3d t_left = c.views[v].camera_from_board_t;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Matrix3d R_cam = side ? Eigen::Matrix3d(c.R * R_left) : R_left;
      const Eigen::Vector3d t_cam = side ? Eigen::Vector3d(c.R * t_left + c.T) : t_left;
      cv::Mat rotation, rvec, tvec;
      cv::eigen2cv(R_cam, rotation);
      cv::Rodrigues(rotation, rvec);
      cv::eigen2cv(t_cam, tvec);
      std::vector<cv::Point2f> projected;
      cv::projectPoints(points, rvec, tvec, side ? K2 : K1, side ? c.right.dist : c.left.dist,
                        projected);
      const auto& observed = side ? views[v].right : views[v].left;
      for (std::size_t i = 0; i < projected.size(); ++i) {
        const cv::Point2f d = observed[i] - projected[i];
        sum += d.dot(d);
        ++count;
      }
    }
  }
  return std::sqrt(sum / count);
}

TEST(CalibrateOpenCvSample, EveryBoardIsFoundInAllThirteenPairs) {
  // The anchor's data: 13 pairs, 54 corners in each image.
  ASSERT_EQ(SampleViews().size(), 13u);
  for (const BoardView& v : SampleViews()) {
    EXPECT_EQ(v.left.size(), 54u) << v.name;
    EXPECT_EQ(v.right.size(), 54u) << v.name;
  }
}

TEST(CalibrateOpenCvSample, StereoRmsIsNoWorseThanOpenCvsStereoCalibrate) {
  // The same model, the same corners: the joint refinement reaches an RMS at or below
  // cv::stereoCalibrate's, and the RMS it reports is the one cv::projectPoints measures.
  const auto& views = SampleViews();
  ASSERT_EQ(views.size(), 13u);
  const auto ours = stereo::CalibrateStereo(views, kSampleSize, kSampleBoard, {});
  ASSERT_TRUE(ours.has_value()) << ours.error().message;
  const OpenCvStereo opencv = OpenCvStereoCalibrate(views);
  std::printf(
      "OpenCV sample, 13 pairs: project stereo RMS %.4f px (left %.4f, right %.4f), epipolar "
      "%.4f px, baseline %.5f +- %.5f m; cv::stereoCalibrate RMS %.4f px (difference %.3g px)\n",
      ours->rms_px, ours->left.rms_px, ours->right.rms_px, ours->epipolar_error_px,
      ours->baseline_m, ours->baseline_sigma_m, opencv.rms, ours->rms_px - opencv.rms);
  // No worse: at most OpenCV's, allowing only double rounding (both reach the same minimum).
  EXPECT_LE(ours->rms_px, opencv.rms + 1e-12);
  EXPECT_NEAR(ProjectedRms(*ours, views), ours->rms_px, 1e-6);
  EXPECT_TRUE(ours->rejected.empty());
  EXPECT_EQ(ours->views.size(), 13u);
}

TEST(CalibrateOpenCvSample, IntrinsicsAgreeWithOpenCvWithinTheirSigma) {
  // Stereo: fx fy cx cy and the baseline of both cameras within one of the project's standard
  // deviations of cv::stereoCalibrate's. One camera: within one of OpenCV's reported standard
  // deviations of cv::calibrateCamera's, and the project's sigmas within 2 % of OpenCV's.
  const auto& views = SampleViews();
  ASSERT_EQ(views.size(), 13u);
  const auto ours = stereo::CalibrateStereo(views, kSampleSize, kSampleBoard, {});
  ASSERT_TRUE(ours.has_value()) << ours.error().message;
  const OpenCvStereo opencv = OpenCvStereoCalibrate(views);
  const char* names[] = {"fx", "fy", "cx", "cy"};
  for (int side = 0; side < 2; ++side) {
    const stereo::CameraIntrinsics& camera = side ? ours->right : ours->left;
    const cv::Mat& K = side ? opencv.K2 : opencv.K1;
    const double theirs[] = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2),
                             K.at<double>(1, 2)};
    const double mine[] = {camera.K(0, 0), camera.K(1, 1), camera.K(0, 2), camera.K(1, 2)};
    ASSERT_EQ(camera.sigma.size(), 9u);
    for (int i = 0; i < 4; ++i) {
      std::printf("%s %s: project %.3f +- %.3f, cv::stereoCalibrate %.3f\n",
                  side ? "right" : "left", names[i], mine[i], camera.sigma[i], theirs[i]);
      EXPECT_LE(std::abs(mine[i] - theirs[i]), camera.sigma[i]) << names[i] << " side " << side;
      EXPECT_GT(camera.sigma[i], 0.0);
    }
  }
  EXPECT_LE(std::abs(ours->baseline_m - cv::norm(opencv.T)), ours->baseline_sigma_m);

  std::vector<BoardView> left_only = views;
  for (BoardView& v : left_only) v.right.clear();
  const auto mono = stereo::CalibrateCamera(left_only, kSampleSize, kSampleBoard, {});
  ASSERT_TRUE(mono.has_value()) << mono.error().message;
  std::vector<std::vector<cv::Point3f>> object(views.size(),
                                               stereo::ChessboardPoints(kSampleBoard));
  std::vector<std::vector<cv::Point2f>> left;
  for (const BoardView& v : views) left.push_back(v.left);
  cv::Mat K, D, sigma, ignored_sigma, per_view;
  std::vector<cv::Mat> r, t;
  const double rms = cv::calibrateCamera(
      object, left, kSampleSize, K, D, r, t, sigma, ignored_sigma, per_view, 0,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-12));
  std::printf("left camera alone: project RMS %.4f px, cv::calibrateCamera %.4f px\n", mono->rms_px,
              rms);
  EXPECT_LE(mono->rms_px, rms + 1e-9);
  ASSERT_EQ(mono->left.sigma.size(), 9u);
  // OpenCV before 4.7 divides the squared residuals by (points - parameters) instead of
  // (2 x points - parameters), which inflates its sigmas by sqrt((2N - p) / (N - p)) (opencv
  // issue 19803, fixed by pull request 22992); undone here so that the two are comparable.
  const double points = 13.0 * 54.0, parameters = 9.0 + 6.0 * 13.0;
  const double kOpenCvSigmaCorrection =
      (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR < 7)
          ? std::sqrt((points - parameters) / (2.0 * points - parameters))
          : 1.0;
  for (int i = 0; i < 9; ++i) {
    const double theirs_value = i < 4 ? (i == 0   ? K.at<double>(0, 0)
                                         : i == 1 ? K.at<double>(1, 1)
                                         : i == 2 ? K.at<double>(0, 2)
                                                  : K.at<double>(1, 2))
                                      : D.at<double>(i - 4);
    const double mine_value = i < 4 ? (i == 0   ? mono->left.K(0, 0)
                                       : i == 1 ? mono->left.K(1, 1)
                                       : i == 2 ? mono->left.K(0, 2)
                                                : mono->left.K(1, 2))
                                    : mono->left.dist[i - 4];
    const double their_sigma = sigma.at<double>(i) * kOpenCvSigmaCorrection;
    std::printf("  parameter %d: project %.6g +- %.3g, OpenCV %.6g +- %.3g\n", i, mine_value,
                mono->left.sigma[i], theirs_value, their_sigma);
    EXPECT_LE(std::abs(mine_value - theirs_value), their_sigma) << "parameter " << i;
    EXPECT_NEAR(mono->left.sigma[i], their_sigma, 0.02 * their_sigma) << "parameter " << i;
  }
}

TEST(CalibrateOpenCvSample, RejectionNamesViewTwoAsTheWorstView) {
  // View 02 fits worst in both cameras (as mrcal finds); with rejection at 3x the median it is
  // the view rejected, and the inliers' RMS and epipolar error fall.
  const auto& views = SampleViews();
  ASSERT_EQ(views.size(), 13u);
  const auto all = stereo::CalibrateStereo(views, kSampleSize, kSampleBoard, {});
  ASSERT_TRUE(all.has_value()) << all.error().message;
  const auto worst = std::max_element(
      all->views.begin(), all->views.end(),
      [](const stereo::ViewFit& a, const stereo::ViewFit& b) { return a.rms_px < b.rms_px; });
  EXPECT_EQ(worst->name, "left02.jpg");
  for (const stereo::ViewFit& v : all->views) {
    if (&v == &*worst) continue;
    EXPECT_LT(v.rms_left_px, worst->rms_left_px) << v.name;
    EXPECT_LT(v.rms_right_px, worst->rms_right_px) << v.name;
  }
  CalibrationOptions options;
  options.reject_factor = 3.0;
  const auto inliers = stereo::CalibrateStereo(views, kSampleSize, kSampleBoard, options);
  ASSERT_TRUE(inliers.has_value()) << inliers.error().message;
  std::printf(
      "rejection at 3x the median: rejected %zu (%s), RMS %.4f px, epipolar %.4f px, left "
      "projection sigma centre %.3f px, corners %.2f %.2f %.2f %.2f px\n",
      inliers->rejected.size(), inliers->rejected.empty() ? "" : inliers->rejected[0].c_str(),
      inliers->rms_px, inliers->epipolar_error_px, inliers->left.projection_sigma_px[0],
      inliers->left.projection_sigma_px[1], inliers->left.projection_sigma_px[2],
      inliers->left.projection_sigma_px[3], inliers->left.projection_sigma_px[4]);
  ASSERT_EQ(inliers->rejected, std::vector<std::string>{"left02.jpg"});
  EXPECT_NEAR(inliers->rms_all_views_px, all->rms_px, 1e-9);
  EXPECT_LT(inliers->rms_px, all->rms_px);
  EXPECT_LT(inliers->epipolar_error_px, all->epipolar_error_px);
  EXPECT_TRUE(inliers->views[1].rejected);
}

// Whether a corner's residual (x or y) exceeds the threshold: the Hampel rule, restated here.
bool BeyondThreshold(const Eigen::Vector2d& residual, double threshold_px) {
  return std::max(std::abs(residual.x()), std::abs(residual.y())) > threshold_px;
}

// At a settled corner rejection, the corners left out are exactly those whose residual at the
// final solution exceeds the reported threshold, and the counts add up.
void ExpectRejectionSettledAndConsistent(const Calibration& c) {
  EXPECT_TRUE(c.rejection_settled);
  EXPECT_GT(c.corner_threshold_px, 0.0);
  int rejected = 0;
  for (const stereo::ViewFit& f : c.views) {
    if (f.rejected) continue;
    for (int side = 0; side < (c.stereo ? 2 : 1); ++side) {
      const auto& residuals = side ? f.residual_right : f.residual_left;
      const auto& outlier = side ? f.outlier_right : f.outlier_left;
      int count = 0;
      for (std::size_t i = 0; i < residuals.size(); ++i) {
        const bool out = !outlier.empty() && outlier[i];
        EXPECT_EQ(out, BeyondThreshold(residuals[i], c.corner_threshold_px))
            << f.name << " side " << side << " corner " << i;
        count += out;
      }
      EXPECT_EQ(count, side ? f.corners_rejected_right : f.corners_rejected_left) << f.name;
      rejected += count;
    }
  }
  EXPECT_EQ(rejected, c.corners_rejected);
}

TEST(CalibrateOpenCvSample, CornerRejectionMeetsTheEpipolarGoal) {
  // Issue 4's goal, "with outlier rejection on, epipolar error <= 0.247 px" (mrcal's figure, over
  // its inliers), with the same five-parameter model: corners rejected by the Hampel identifier
  // at k = 3 (a rule fixed in advance, not fitted to the figure) give an epipolar error over the
  // corner pairs kept of at most 0.247 px, an inlier RMS comparable to mrcal's 0.184 / 0.185 px
  // (within 10 %), and view 02 loses the most corners. With whole-view rejection at 3x the median
  // as well (view 02 goes), the epipolar error over every corner of the kept views meets the goal
  // too. The figures are printed for the record.
  const auto& views = SampleViews();
  ASSERT_EQ(views.size(), 13u);
  const auto all = stereo::CalibrateStereo(views, kSampleSize, kSampleBoard, {});
  ASSERT_TRUE(all.has_value()) << all.error().message;
  EXPECT_EQ(all->corners_rejected, 0);
  EXPECT_NEAR(all->epipolar_error_inliers_px, all->epipolar_error_px, 1e-12);
  EXPECT_NEAR(all->rms_inliers_px, all->rms_px, 1e-12);

  CalibrationOptions options;
  options.corner_reject_k = 3.0;
  const auto c = stereo::CalibrateStereo(views, kSampleSize, kSampleBoard, options);
  ASSERT_TRUE(c.has_value()) << c.error().message;
  std::printf(
      "corner rejection (k = 3): %d of %d corners rejected in %d solves (sigma %.4f px, threshold "
      "%.4f px); epipolar error %.4f px over the pairs kept, %.4f px over all corners (no "
      "rejection: %.4f px); RMS %.4f px over the inliers (left %.4f, right %.4f), %.4f px over "
      "all corners\n",
      c->corners_rejected, c->corners_used, c->rejection_rounds, c->corner_sigma_px,
      c->corner_threshold_px, c->epipolar_error_inliers_px, c->epipolar_error_px,
      all->epipolar_error_px, c->rms_inliers_px, c->left.rms_inliers_px, c->right.rms_inliers_px,
      c->rms_px);
  const stereo::ViewFit* most = &c->views[0];
  for (const stereo::ViewFit& f : c->views) {
    std::printf("  %s: %d left, %d right\n", f.name.c_str(), f.corners_rejected_left,
                f.corners_rejected_right);
    if (f.corners_rejected_left + f.corners_rejected_right >
        most->corners_rejected_left + most->corners_rejected_right) {
      most = &f;
    }
  }
  ExpectRejectionSettledAndConsistent(*c);
  EXPECT_TRUE(c->rejected.empty());
  EXPECT_EQ(c->corners_used, 1404);
  EXPECT_GT(c->corners_rejected, 0);
  EXPECT_LT(c->corners_rejected, 0.05 * c->corners_used);  // outliers, not the data
  EXPECT_EQ(most->name, "left02.jpg");
  EXPECT_LE(c->epipolar_error_inliers_px, 0.247);
  EXPECT_LT(c->epipolar_error_px, all->epipolar_error_px);
  EXPECT_LT(c->left.rms_inliers_px, 1.1 * 0.184);
  EXPECT_LT(c->right.rms_inliers_px, 1.1 * 0.185);
  EXPECT_NEAR(ProjectedRms(*c, views), c->rms_px, 1e-6);

  options.reject_factor = 3.0;
  const auto both = stereo::CalibrateStereo(views, kSampleSize, kSampleBoard, options);
  ASSERT_TRUE(both.has_value()) << both.error().message;
  std::printf(
      "corner rejection (k = 3) and view rejection (3x the median): views rejected %zu (%s), %d "
      "of %d corners rejected; epipolar error %.4f px over all corners of the kept views, %.4f px "
      "over the pairs kept; RMS %.4f px over the inliers, %.4f px over all corners\n",
      both->rejected.size(), both->rejected.empty() ? "" : both->rejected[0].c_str(),
      both->corners_rejected, both->corners_used, both->epipolar_error_px,
      both->epipolar_error_inliers_px, both->rms_inliers_px, both->rms_px);
  ExpectRejectionSettledAndConsistent(*both);
  ASSERT_EQ(both->rejected, std::vector<std::string>{"left02.jpg"});
  EXPECT_EQ(both->corners_used, 1296);
  EXPECT_LE(both->epipolar_error_px, 0.247);
  EXPECT_LE(both->epipolar_error_inliers_px, 0.247);
}

// ---------------------------------------------------------------------------------------------
// Rendered views through known cameras.

void ExpectIntrinsicsNear(const stereo::CameraIntrinsics& got, const cv::Matx33d& K,
                          const std::vector<double>& dist, double tolerance_px,
                          double tolerance_dist) {
  EXPECT_NEAR(got.K(0, 0), K(0, 0), tolerance_px);
  EXPECT_NEAR(got.K(1, 1), K(1, 1), tolerance_px);
  EXPECT_NEAR(got.K(0, 2), K(0, 2), tolerance_px);
  EXPECT_NEAR(got.K(1, 2), K(1, 2), tolerance_px);
  for (std::size_t i = 0; i < dist.size(); ++i) {
    EXPECT_NEAR(got.dist[i], dist[i], tolerance_dist) << "coefficient " << i;
  }
}

TEST(CalibrateSynthetic, NoiseFreeViewsRecoverTheCamerasExactly) {
  // 12 noise-free views (seed 11): every intrinsic, R, T to the precision that the corners'
  // float storage (about 2e-5 px) allows, RMS ~ 0.
  SyntheticRig rig;
  const auto views = rig.Render(12, 0.0, 11);
  const auto c = stereo::CalibrateStereo(views, rig.size, rig.board, {});
  ASSERT_TRUE(c.has_value()) << c.error().message;
  EXPECT_LT(c->rms_px, 1e-4);
  ExpectIntrinsicsNear(c->left, rig.K_left, rig.dist_left, 1e-3, 2e-4);
  ExpectIntrinsicsNear(c->right, rig.K_right, rig.dist_right, 1e-3, 2e-4);
  Eigen::Vector3d T_true(rig.T[0], rig.T[1], rig.T[2]);
  EXPECT_LT((c->T - T_true).norm(), 1e-6);
  cv::Matx33d R_true;
  cv::Rodrigues(rig.rvec_right, R_true);
  Eigen::Matrix3d R_eigen;
  cv::cv2eigen(cv::Mat(R_true), R_eigen);
  EXPECT_LT((c->R - R_eigen).norm(), 1e-6);
  EXPECT_LT(c->epipolar_error_px, 1e-4);
  std::printf(
      "synthetic noise-free: RMS %.2e px, left fx error %.2e px, right cx error %.2e px, T error "
      "%.2e m, R error %.2e\n",
      c->rms_px, c->left.K(0, 0) - rig.K_left(0, 0), c->right.K(0, 2) - rig.K_right(0, 2),
      (c->T - T_true).norm(), (c->R - R_eigen).norm());
}

TEST(CalibrateSynthetic, NoisyViewsRecoverTheCamerasWithinTheirSigma) {
  // 0.3 px noise in x and y, 15 views (poses from seed 5), 40 noise draws (seeds 101..140): the
  // reported sigmas of fx fy cx cy and of the baseline match the spread of the estimates over
  // the draws (0.6..1.6; a 40-sample spread is itself uncertain by about 11 %), the mean error is
  // within 3 sigma / sqrt(40) of the truth (no bias), and the RMS is the noise's sqrt(2) * 0.3.
  SyntheticRig rig;
  constexpr int kDraws = 40;
  const double baseline = cv::norm(rig.T);
  const double truth[2][4] = {
      {rig.K_left(0, 0), rig.K_left(1, 1), rig.K_left(0, 2), rig.K_left(1, 2)},
      {rig.K_right(0, 0), rig.K_right(1, 1), rig.K_right(0, 2), rig.K_right(1, 2)}};
  // Per parameter (2 cameras x 4, then the baseline): sum of errors, of squared errors, of sigma.
  double error[9] = {}, squared[9] = {}, sigma[9] = {};
  for (int draw = 0; draw < kDraws; ++draw) {
    const auto views = rig.Render(15, 0.3, 5, 101 + draw);
    const auto c = stereo::CalibrateStereo(views, rig.size, rig.board, {});
    ASSERT_TRUE(c.has_value()) << c.error().message;
    EXPECT_NEAR(c->rms_px, std::sqrt(2.0) * 0.3, 0.02);
    for (int side = 0; side < 2; ++side) {
      const stereo::CameraIntrinsics& got = side ? c->right : c->left;
      const double values[] = {got.K(0, 0), got.K(1, 1), got.K(0, 2), got.K(1, 2)};
      for (int i = 0; i < 4; ++i) {
        const double e = values[i] - truth[side][i];
        error[4 * side + i] += e;
        squared[4 * side + i] += e * e;
        sigma[4 * side + i] += got.sigma[i];
      }
    }
    const double e = c->baseline_m - baseline;
    error[8] += e;
    squared[8] += e * e;
    sigma[8] += c->baseline_sigma_m;
  }
  const char* names[] = {"left fx",  "left fy",  "left cx",  "left cy", "right fx",
                         "right fy", "right cx", "right cy", "baseline"};
  for (int i = 0; i < 9; ++i) {
    const double mean = error[i] / kDraws;
    const double spread = std::sqrt(squared[i] / kDraws);  // about the truth
    const double reported = sigma[i] / kDraws;
    std::printf("synthetic 0.3 px, %s: mean error %.3g, RMS error %.3g, mean reported sigma %.3g\n",
                names[i], mean, spread, reported);
    EXPECT_GT(spread, 0.6 * reported) << names[i];
    EXPECT_LT(spread, 1.6 * reported) << names[i];
    EXPECT_LT(std::abs(mean), 3.0 * reported / std::sqrt(double(kDraws))) << names[i];
  }
}

TEST(CalibrateSynthetic, AViewWithBadCornersIsRejectedByName) {
  // One view's corners disturbed by 3 px noise among 0.2 px ones: rejection names it alone, and
  // the inliers' RMS is the good views' noise (sqrt(2) * 0.2 px).
  SyntheticRig rig;
  auto views = rig.Render(12, 0.2, 21);
  std::mt19937 random(4);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (auto* side : {&views[5].left, &views[5].right}) {
    for (cv::Point2f& p : *side) {
      p.x += static_cast<float>(noise(random));
      p.y += static_cast<float>(noise(random));
    }
  }
  CalibrationOptions options;
  options.reject_factor = 3.0;
  const auto c = stereo::CalibrateStereo(views, rig.size, rig.board, options);
  ASSERT_TRUE(c.has_value()) << c.error().message;
  EXPECT_EQ(c->rejected, std::vector<std::string>{"view5.png"});
  const auto kept = stereo::CalibrateStereo(views, rig.size, rig.board, {});
  ASSERT_TRUE(kept.has_value());
  EXPECT_NEAR(c->rms_px, std::sqrt(2.0) * 0.2, 0.02);
  EXPECT_GT(kept->rms_px, 0.5);
}

TEST(CalibrateSynthetic, CornerRejectionFindsTheDisplacedCornersAndFewOthers) {
  // 0.2 px noise, 12 views, and 24 corners (in either camera) displaced by 2 px (10 sigma): at
  // k = 3 every displaced corner is rejected, the robust sigma is the noise's (within 10 %), few
  // good corners go (Gaussian inliers lose 0.54 %; allowed: 1.5 %), the inliers' RMS is the good
  // corners' and the intrinsics come back within 3 sigma. One camera alone: the same.
  SyntheticRig rig;
  auto views = rig.Render(12, 0.2, 21);
  std::mt19937 random(8);
  std::uniform_int_distribution<int> pick_view(0, 11), pick_corner(0, 53), pick_side(0, 1);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::set<std::tuple<int, int, int>> displaced;  // view, side, corner
  while (displaced.size() < 24) {
    const auto key = std::make_tuple(pick_view(random), pick_side(random), pick_corner(random));
    if (!displaced.insert(key).second) continue;
    const auto [v, side, i] = key;
    cv::Point2f& p = side ? views[v].right[i] : views[v].left[i];
    const double a = angle(random);
    p += cv::Point2f(static_cast<float>(2.0 * std::cos(a)), static_cast<float>(2.0 * std::sin(a)));
  }
  CalibrationOptions options;
  options.corner_reject_k = 3.0;
  for (const bool stereo_rig : {true, false}) {
    std::vector<BoardView> input = views;
    std::size_t planted = displaced.size();
    if (!stereo_rig) {
      for (BoardView& v : input) v.right.clear();
      planted = std::count_if(displaced.begin(), displaced.end(),
                              [](const auto& key) { return std::get<1>(key) == 0; });
    }
    const auto c = stereo_rig ? stereo::CalibrateStereo(input, rig.size, rig.board, options)
                              : stereo::CalibrateCamera(input, rig.size, rig.board, options);
    ASSERT_TRUE(c.has_value()) << c.error().message;
    ExpectRejectionSettledAndConsistent(*c);
    int found = 0;
    for (const auto& [v, side, i] : displaced) {
      if (side == 1 && !stereo_rig) continue;
      const auto& outlier = side ? c->views[v].outlier_right : c->views[v].outlier_left;
      const bool rejected = !outlier.empty() && outlier[i];
      EXPECT_TRUE(rejected) << "view " << v << " side " << side << " corner " << i;
      found += rejected;
    }
    const int others = c->corners_rejected - found;
    std::printf(
        "synthetic corner rejection (%s): %d of %zu displaced corners and %d of %zu good ones "
        "rejected; sigma %.4f px, inliers RMS %.4f px, all corners %.4f px\n",
        stereo_rig ? "stereo" : "one camera", found, planted, others, c->corners_used - planted,
        c->corner_sigma_px, c->rms_inliers_px, c->rms_px);
    EXPECT_NEAR(c->corner_sigma_px, 0.2, 0.02);
    EXPECT_LE(others, 0.015 * (c->corners_used - planted));
    EXPECT_NEAR(c->rms_inliers_px, std::sqrt(2.0) * 0.2, 0.02);
    const double truth[] = {rig.K_left(0, 0), rig.K_left(1, 1), rig.K_left(0, 2), rig.K_left(1, 2)};
    const double got[] = {c->left.K(0, 0), c->left.K(1, 1), c->left.K(0, 2), c->left.K(1, 2)};
    for (int k = 0; k < 4; ++k) EXPECT_LT(std::abs(got[k] - truth[k]), 3.0 * c->left.sigma[k]);
  }
  CalibrationOptions bad;
  bad.corner_reject_k = 0.8;
  EXPECT_FALSE(bad.Validate().has_value());
  bad.corner_reject_k = std::nan("");
  EXPECT_FALSE(bad.Validate().has_value());
}

TEST(CalibrateSynthetic, OneCameraAndTheRationalModel) {
  // One camera alone recovers its intrinsics; the rational model on five-parameter data keeps
  // k4 k5 k6 near zero and fits as well.
  SyntheticRig rig;
  auto views = rig.Render(12, 0.0, 3);
  for (BoardView& v : views) v.right.clear();
  const auto mono = stereo::CalibrateCamera(views, rig.size, rig.board, {});
  ASSERT_TRUE(mono.has_value()) << mono.error().message;
  EXPECT_FALSE(mono->stereo);
  ExpectIntrinsicsNear(mono->left, rig.K_left, rig.dist_left, 1e-3, 2e-4);
  CalibrationOptions rational;
  rational.lens = stereo::LensModel::kRational;
  const auto r = stereo::CalibrateCamera(views, rig.size, rig.board, rational);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->left.dist.size(), 8u);
  EXPECT_LT(r->rms_px, 1e-3);
  EXPECT_NEAR(r->left.K(0, 0), rig.K_left(0, 0), 0.5);
}

TEST(CalibrateSynthetic, TheThreeByFourMatricesProjectTheWorldFrame) {
  // World = the first view's board: P_left and P_right map the board's corners to the
  // distortion-free pixels of the true cameras; world = camera: P_left = K [I | 0]; a named view.
  SyntheticRig rig;
  const auto views = rig.Render(10, 0.0, 8);
  const auto c = stereo::CalibrateStereo(views, rig.size, rig.board, {});
  ASSERT_TRUE(c.has_value()) << c.error().message;
  EXPECT_EQ(c->world_frame, "board:view0.png");
  cv::Matx33d R_rl;
  cv::Rodrigues(rig.rvec_right, R_rl);
  cv::Matx33d R0;
  cv::Rodrigues(rig.rvecs[0], R0);
  const std::vector<cv::Point3f> points = stereo::ChessboardPoints(rig.board);
  std::vector<cv::Point2f> left, right;
  cv::projectPoints(points, rig.rvecs[0], rig.tvecs[0], rig.K_left, cv::noArray(), left);
  cv::Vec3d rvec_r;
  cv::Rodrigues(R_rl * R0, rvec_r);
  cv::projectPoints(points, rvec_r, R_rl * rig.tvecs[0] + rig.T, rig.K_right, cv::noArray(), right);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d X(points[i].x, points[i].y, points[i].z);
    const Eigen::Vector2d l = stereo::ProjectPoint(c->left_camera.P, X);
    const Eigen::Vector2d r = stereo::ProjectPoint(c->right_camera.P, X);
    EXPECT_NEAR(l.x(), left[i].x, 1e-3);
    EXPECT_NEAR(l.y(), left[i].y, 1e-3);
    EXPECT_NEAR(r.x(), right[i].x, 1e-3);
    EXPECT_NEAR(r.y(), right[i].y, 1e-3);
  }
  CalibrationOptions camera_world;
  camera_world.world = "camera";
  const auto in_camera = stereo::CalibrateStereo(views, rig.size, rig.board, camera_world);
  ASSERT_TRUE(in_camera.has_value());
  EXPECT_LT((in_camera->left_camera.P.rightCols<1>()).norm(), 1e-12);
  CalibrationOptions named;
  named.world = "view3.png";
  const auto at_view = stereo::CalibrateStereo(views, rig.size, rig.board, named);
  ASSERT_TRUE(at_view.has_value());
  EXPECT_EQ(at_view->world_frame, "board:view3.png");
  named.world = "nope.png";
  const auto unknown = stereo::CalibrateStereo(views, rig.size, rig.board, named);
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().message.find("nope.png"), std::string::npos);
}

TEST(CalibrateSynthetic, TooFewViewsAndBadCornerCountsAreErrors) {
  // Fewer than three views, or a view whose corner count is not the board's: an Error that says
  // so, never a calibration.
  SyntheticRig rig;
  auto views = rig.Render(4, 0.1, 2);
  const std::vector<BoardView> two(views.begin(), views.begin() + 2);
  const auto few = stereo::CalibrateStereo(two, rig.size, rig.board, {});
  ASSERT_FALSE(few.has_value());
  EXPECT_NE(few.error().message.find("3 are needed"), std::string::npos) << few.error().message;
  views[1].right.pop_back();
  const auto short_view = stereo::CalibrateStereo(views, rig.size, rig.board, {});
  ASSERT_FALSE(short_view.has_value());
  EXPECT_NE(short_view.error().message.find("view1.png"), std::string::npos);
  EXPECT_FALSE(stereo::ParseChessboard("9by6", 0.02).has_value());
  EXPECT_FALSE(stereo::ParseChessboard("9x1", 0.02).has_value());
  EXPECT_FALSE(stereo::ParseChessboard("9x6", -0.02).has_value());
  EXPECT_TRUE(stereo::ParseChessboard("9x6", 0.02).has_value());
  CalibrationOptions bad;
  bad.reject_factor = 0.5;
  EXPECT_FALSE(bad.Validate().has_value());
}

TEST(CalibrateFormats, OpenCvReadsTheYamlAndTheSceneReaderTheCamerasBlock) {
  // The FileStorage YAML gives back K1, D1, R, T, P1, P2; the cameras block, completed into a
  // scene.yaml, parses to the calibration's matrices.
  SyntheticRig rig;
  const auto views = rig.Render(8, 0.1, 9);
  const auto c = stereo::CalibrateStereo(views, rig.size, rig.board, {});
  ASSERT_TRUE(c.has_value()) << c.error().message;
  cv::FileStorage fs(stereo::OpenCvYaml(*c), cv::FileStorage::READ | cv::FileStorage::MEMORY);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K1, D1, R, T, P1, P2;
  fs["K1"] >> K1;
  fs["D1"] >> D1;
  fs["R"] >> R;
  fs["T"] >> T;
  fs["P1"] >> P1;
  fs["P2"] >> P2;
  EXPECT_NEAR(K1.at<double>(0, 0), c->left.K(0, 0), 1e-9);
  EXPECT_EQ(D1.total(), 5u);
  EXPECT_NEAR(T.at<double>(0), c->T.x(), 1e-12);
  EXPECT_NEAR(R.at<double>(1, 2), c->R(1, 2), 1e-12);
  EXPECT_EQ(P1.rows, 3);
  EXPECT_EQ(P2.cols, 4);
  EXPECT_EQ(static_cast<int>(fs["image_width"]), rig.size.width);

  const auto block = stereo::SceneCamerasYaml(*c);
  ASSERT_TRUE(block.has_value()) << block.error().message;
  const std::string scene_yaml = "format: stripe-scene/1\n" + *block +
                                 "table: { z: 0.0 }\n"
                                 "images:\n  stripes: { left: l.png, right: r.png }\n";
  const auto scene = stereo::ParseSceneYaml(scene_yaml, "scene.yaml");
  ASSERT_TRUE(scene.has_value()) << scene.error().message;
  EXPECT_EQ(scene->width, rig.size.width);
  EXPECT_LT((scene->left.P - c->left_camera.P).norm(), 1e-9 * c->left_camera.P.norm());
  EXPECT_LT((scene->right.P - c->right_camera.P).norm(), 1e-9 * c->right_camera.P.norm());
  ASSERT_TRUE(scene->right.dist.has_value());
  EXPECT_NEAR((*scene->right.dist)[0], c->right.dist[0], 1e-15);

  CalibrationOptions rational;
  rational.lens = stereo::LensModel::kRational;
  const auto r = stereo::CalibrateStereo(views, rig.size, rig.board, rational);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(stereo::SceneCamerasYaml(*r).has_value());
}

}  // namespace
