// stereo/calibrate.hpp on OpenCV's real stereo sample, against cv::stereoCalibrate on the same
// corners (test_calibrate_synthetic.cpp: rendered views and the written formats).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>

#include "calibrate_fixtures.hpp"
#include "stereo/calibrate.hpp"

namespace {

using stereo::BoardView;
using stereo::Calibration;
using stereo::CalibrationOptions;
using stereo::testing::ExpectRejectionSettledAndConsistent;
using stereo::testing::OpenCvSampleFolder;
using stereo::testing::OpenCvSampleNumbers;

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

}  // namespace
