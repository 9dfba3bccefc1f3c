// Triangulation: exact on noise-free pixels from random cameras, refinement that never makes the
// reprojection worse, degenerate rigs refused, and matched truth segments of a rendered scene
// giving back the renderer's surface points.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "stereo/triangulate.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace {

using stereo::Matrix34d;

Matrix34d RandomCamera(std::mt19937& engine, const Eigen::Vector3d& centre) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(u(engine), Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(u(engine), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(u(engine), Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  Eigen::Matrix3d K;
  K << 700 + 100 * u(engine), 0, 320, 0, 700 + 100 * u(engine), 240, 0, 0, 1;
  return stereo::ComposeProjection(K, R, -R * centre);
}

TEST(Triangulate, RecoversPointsExactlyFromNoiseFreePixels) {
  // 1000 random points seen by random cameras 0.1 m apart: back within 1e-9 m, 1e-9 px.
  std::mt19937 engine(21);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < 1000; ++i) {
    const Matrix34d pl = RandomCamera(engine, {-0.05, 0, 0});
    const Matrix34d pr = RandomCamera(engine, {0.05, 0, 0});
    const Eigen::Vector3d X(u(engine), u(engine), 1.0 + u(engine));
    const auto t =
        stereo::TriangulatePoint(pl, stereo::ProjectPoint(pl, X), pr, stereo::ProjectPoint(pr, X));
    ASSERT_TRUE(t.has_value()) << t.error().message;
    EXPECT_LT((t->point_in_world - X).norm(), 1e-9);
    EXPECT_LT(t->reprojection_error_px, 1e-9);
  }
}

TEST(Triangulate, RefinementNeverWorsensTheReprojection) {
  // With 0.5 px pixel noise, Gauss-Newton ends with a reprojection error no larger than the
  // linear solution's, and both stay near the true point.
  std::mt19937 engine(22);
  std::normal_distribution<double> noise(0.0, 0.5);
  const Matrix34d pl = RandomCamera(engine, {-0.06, 0, 0});
  const Matrix34d pr = RandomCamera(engine, {0.06, 0, 0});
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d X(0.1 * noise(engine), 0.1 * noise(engine), 1.0);
    const Eigen::Vector2d xl =
        stereo::ProjectPoint(pl, X) + Eigen::Vector2d(noise(engine), noise(engine));
    const Eigen::Vector2d xr =
        stereo::ProjectPoint(pr, X) + Eigen::Vector2d(noise(engine), noise(engine));
    const auto linear = stereo::TriangulatePoint(pl, xl, pr, xr, false);
    const auto refined = stereo::TriangulatePoint(pl, xl, pr, xr, true);
    ASSERT_TRUE(linear && refined);
    EXPECT_LE(refined->reprojection_error_px, linear->reprojection_error_px + 1e-9);
    EXPECT_LT((refined->point_in_world - X).norm(), 0.05);
  }
}

TEST(Triangulate, DegenerateRigsAreRefused) {
  // The same camera twice (parallel rays) and a point behind the cameras: errors, not points.
  std::mt19937 engine(23);
  const Matrix34d p = RandomCamera(engine, {0, 0, 0});
  const Eigen::Vector3d X(0.05, 0.02, 1.0);
  const auto same =
      stereo::TriangulatePoint(p, stereo::ProjectPoint(p, X), p, stereo::ProjectPoint(p, X));
  ASSERT_FALSE(same.has_value());
  EXPECT_NE(same.error().message.find("degenerate"), std::string::npos);
  const Matrix34d pr = RandomCamera(engine, {0.1, 0, 0});
  const Eigen::Vector3d behind(0.0, 0.0, -1.0);
  EXPECT_FALSE(stereo::TriangulatePoint(p, stereo::ProjectPoint(p, behind), pr,
                                        stereo::ProjectPoint(pr, behind))
                   .has_value());
}

TEST(Triangulate, TruthPairsGiveTheRenderedSurfacePoints) {
  // The renderer's true pairs, triangulated row by row from truth x (stored to 1e-4 px), land on
  // the renderer's own surface points within 0.1 mm.
  synth::RenderOptions options;
  options.imaging.supersample = 1;
  const auto r = synth::RenderScene(synth::MakeRandomScene(31), options);
  std::vector<stereo::StripeSegment> left, right;
  for (const auto* side : {&r.truth.segments_left, &r.truth.segments_right}) {
    for (const auto& t : *side) {
      stereo::StripeSegment s;
      s.y_first = t.y_first;
      s.x.assign(t.x.begin(), t.x.end());
      (side == &r.truth.segments_left ? left : right).push_back(s);
    }
  }
  std::vector<stereo::SegmentPairIndex> pairs;
  const int right_base = static_cast<int>(left.size());
  for (const auto& p : r.truth.pairs) pairs.push_back({p.left, p.right - right_base});
  const auto polylines =
      stereo::TriangulatePairs(left, right, pairs, r.scene.left.P, r.scene.right.P);
  ASSERT_GT(polylines.size(), 30u);
  int checked = 0;
  for (const auto& poly : polylines) {
    const auto& truth = r.segments_left[poly.left];
    for (std::size_t i = 0; i < poly.points.size(); ++i) {
      const int row = poly.y_first + static_cast<int>(i) - truth.segment.y_first;
      EXPECT_LT((poly.points[i] - truth.points[row]).norm(), 1e-4);
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

TEST(Triangulate, RectifiedRowsGiveTheGeneralLinearSolution) {
  // On a rectified pair TriangulatePairs takes the 4x4 reprojection path; each point must equal
  // TriangulatePoint's linear solution for the same pixels. On a pair that is not rectified the
  // general path is taken, and the points are TriangulatePoint's too.
  std::mt19937 engine(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d K;
  K << 700, 0, 320, 0, 700, 243, 0, 0, 1;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(2.3, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  const Eigen::Vector3d c(0.1, -0.4, 0.8);
  const Matrix34d rectified_left = stereo::ComposeProjection(K, R, -R * c);
  const Matrix34d rectified_right =
      stereo::ComposeProjection(K, R, -R * c - Eigen::Vector3d(0.12, 0.0, 0.0));
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Matrix34d skewed_right = stereo::ComposeProjection(
      K, tilt * R, -tilt * R * (c + R.transpose() * Eigen::Vector3d(0.12, 0.0, 0.0)));
  for (const Matrix34d* right_P : {&rectified_right, &skewed_right}) {
    std::vector<stereo::StripeSegment> left(1), right(1);
    left[0].y_first = right[0].y_first = 100;
    for (int i = 0; i < 50; ++i) {
      left[0].x.push_back(static_cast<float>(300 + 20 * u(engine)));
      right[0].x.push_back(static_cast<float>(left[0].x.back() - 60 - 10 * u(engine)));
    }
    const std::vector<stereo::SegmentPairIndex> pairs{{0, 0}};
    const auto polylines = stereo::TriangulatePairs(left, right, pairs, rectified_left, *right_P);
    ASSERT_EQ(polylines.size(), 1u);
    ASSERT_EQ(polylines[0].points.size(), 50u);
    for (int i = 0; i < 50; ++i) {
      const double y = 100 + i;
      const auto p =
          stereo::TriangulatePoint(rectified_left, {left[0].x[i], y}, *right_P, {right[0].x[i], y});
      ASSERT_TRUE(p.has_value());
      EXPECT_LT((polylines[0].points[i] - p->point_in_world).norm(), 1e-9);
    }
  }
}

}  // namespace
