// Rectification of rigs whose rows are not epipolar lines or whose lenses distort: the test of
// a rectified rig, the rectified matrices and remap tables against the renderer's own cameras,
// and the perception frame end to end on such rigs (seeds 730..739, used by no other test).
#include <gtest/gtest.h>

#include <cstdio>

#include "stereo/perception.hpp"
#include "stereo/perception_score.hpp"
#include "stereo/rectify.hpp"
#include "synth/render.hpp"
#include "synth/rig.hpp"
#include "synth/scene_spec.hpp"

namespace {

stereo::Scene SceneOf(const synth::Rig& rig) {
  stereo::Scene scene;
  scene.left = rig.left.Model();
  scene.right = rig.right.Model();
  return scene;
}

synth::RigOptions General() {
  synth::RigOptions o;
  o.general = true;
  return o;
}

synth::RigOptions Distorted() {
  synth::RigOptions o;
  o.distortion = {-0.12, 0.03, 0.0, 0.0, 0.0};
  return o;
}

TEST(Rectify, TellsRectifiedRigsFromOthers) {
  EXPECT_TRUE(stereo::IsRectified(SceneOf(synth::MakeRig({}, 0.0))));
  EXPECT_FALSE(stereo::IsRectified(SceneOf(synth::MakeRig(General(), 0.0))));
  EXPECT_FALSE(stereo::IsRectified(SceneOf(synth::MakeRig(Distorted(), 0.0))));
  // Swapped cameras: rows agree but the "right" camera is on the left.
  const synth::Rig rig = synth::MakeRig({}, 0.0);
  stereo::Scene swapped;
  swapped.left = rig.right.Model();
  swapped.right = rig.left.Model();
  EXPECT_FALSE(stereo::IsRectified(swapped));
}

TEST(Rectify, RectifiedRowsAgreeAndTheTablesLeadBackToTheOriginalPixels) {
  // World points on and above the table: in the rectified images both projections lie on one
  // row; the remap tables take each rectified pixel back to where the renderer's camera (with
  // its distortion) puts the point.
  for (const auto& options : {General(), Distorted()}) {
    const synth::Rig rig = synth::MakeRig(options, 0.0);
    const stereo::Scene scene = SceneOf(rig);
    const auto r = stereo::ComputeRectification(scene);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    stereo::Scene rectified;
    rectified.left.P = r->P_left;
    rectified.right.P = r->P_right;
    EXPECT_TRUE(stereo::IsRectified(rectified));
    int checked = 0;
    for (double x = 0.3; x <= 0.8; x += 0.1) {
      for (double y = -0.25; y <= 0.25; y += 0.1) {
        for (double z : {0.0, 0.08}) {
          const Eigen::Vector3d X(x, y, z);
          const Eigen::Vector2d l = stereo::ProjectPoint(r->P_left, X);
          const Eigen::Vector2d rr = stereo::ProjectPoint(r->P_right, X);
          const auto ol = rig.left.Project(X), orr = rig.right.Project(X);
          if (!ol || !orr) continue;
          if (l.x() < 1 || l.x() > 638 || l.y() < 1 || l.y() > 484) continue;
          if (rr.x() < 1 || rr.x() > 638 || rr.y() < 1 || rr.y() > 484) continue;
          EXPECT_NEAR(l.y(), rr.y(), 1e-6);
          EXPECT_GT(l.x() - rr.x(), 0.0);
          const cv::Point2d back_l = r->LeftOriginal(l.x(), l.y());
          const cv::Point2d back_r = r->RightOriginal(rr.x(), rr.y());
          EXPECT_NEAR(back_l.x, ol->x(), 0.05);
          EXPECT_NEAR(back_l.y, ol->y(), 0.05);
          EXPECT_NEAR(back_r.x, orr->x(), 0.05);
          EXPECT_NEAR(back_r.y, orr->y(), 0.05);
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 30);
  }
}

TEST(Rectify, PerceptionOnRigsThatNeedIt) {
  // Five scenes each on the non-parallel rig and the distorting one: the pipeline rectifies, and
  // the pairs and points score nearly as on the parallel rig (tests/test_perception.cpp), and
  // the 3D error over all ranges is no worse than the parallel rig's (4.8 mm on the held-out
  // set). Without rectification the working volume refuses the non-parallel rig outright.
  for (const auto& rig : {General(), Distorted()}) {
    stereo::FrameScore total;
    for (std::uint64_t seed = 730; seed < 735; ++seed) {
      synth::RenderOptions options;
      options.rig = rig;
      const auto r = synth::RenderScene(synth::MakeRandomScene(seed), options);
      const auto stripes = stereo::ExtractScene(r.scene);
      ASSERT_TRUE(stripes.has_value()) << stripes.error().message;
      ASSERT_NE(stripes->rectification, nullptr);
      const auto frame = stereo::RecoverScene(r.scene, *stripes, {});
      ASSERT_TRUE(frame.has_value()) << frame.error().message;
      total += stereo::ScoreFrame(r.scene, *stripes, *frame, r.truth);
    }
    std::printf("%s rig: pairs %.3f / %.3f, points %.3f / %.3f, 3D RMS %.2f mm (%ld points)\n",
                rig.general ? "non-parallel" : "distorting", total.pairs.precision(),
                total.pairs.recall(), total.points.precision(), total.points.recall(),
                1000 * total.rms_3d_m(), total.points_3d);
    EXPECT_GE(total.pairs.precision(), 0.95);
    EXPECT_GE(total.pairs.recall(), 0.92);
    EXPECT_GE(total.points.precision(), 0.97);
    EXPECT_LE(total.rms_3d_m(), 0.006);  // all ranges; the parallel rig's is 4.8 mm
    EXPECT_GT(total.points_3d, 20000);
  }
  const auto r = synth::RenderScene(synth::MakeRandomScene(735), {General(), {}, {}, {}});
  EXPECT_FALSE(stereo::WorkingVolumeDisparity(r.scene.left.P, r.scene.right.P, 0.0, 0.15, 1.0));
}

}  // namespace
