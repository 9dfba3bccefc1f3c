// stereo/calibrate.hpp on chessboard views rendered through known cameras (noise-free, noisy,
// with bad views and displaced corners, one camera, the rational model), the world frame's
// matrices, bad input, and the written formats.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <set>
#include <tuple>

#include "calibrate_fixtures.hpp"
#include "stereo/calibrate.hpp"
#include "stereo/scene.hpp"

namespace {

using stereo::BoardView;
using stereo::Calibration;
using stereo::CalibrationOptions;
using stereo::testing::ExpectRejectionSettledAndConsistent;
using stereo::testing::SyntheticRig;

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
