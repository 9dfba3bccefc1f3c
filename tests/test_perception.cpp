// The perception frame end to end on rendered scenes (seeds 700..719, used by no other test):
// extraction in both images, each matcher, triangulation; pair precision and recall against
// truth.json, and the 3D error of the points of correct pairs against the renderer's surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include "stereo/match.hpp"
#include "stereo/match_score.hpp"
#include "stereo/segmentation.hpp"
#include "stereo/stripes.hpp"
#include "stereo/triangulate.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace {

struct Totals {
  stereo::PairScore score;
  double squared_error = 0.0;  // points about 1 m from the left camera (0.9 .. 1.1 m)
  long points = 0;
  std::vector<double> errors;  // every point of a correct pair
};

void RunFrame(const synth::RenderedScene& r, stereo::Matcher matcher, Totals& totals) {
  const auto left = stereo::ExtractStripes(r.scene.stripes.left, r.scene.ambient->left);
  const auto right = stereo::ExtractStripes(r.scene.stripes.right, r.scene.ambient->right);
  ASSERT_TRUE(left && right);
  stereo::MatchOptions options;
  options.epipolar = stereo::EpipolarRule::kRowOverlap;
  options.conflict = stereo::ConflictRule::kLowerPenalty;
  const auto window =
      stereo::WorkingVolumeDisparity(r.scene.left.P, r.scene.right.P, r.scene.table_z, 0.15, 1.0);
  ASSERT_TRUE(window.has_value()) << window.error().message;
  options.disparity = *window;
  const auto matched = stereo::MatchSegments(left->segments, right->segments, options, matcher);
  ASSERT_TRUE(matched.has_value()) << matched.error().message;

  const auto lf = stereo::FollowedTruth(left->segments, r.truth.segments_left);
  const auto rf = stereo::FollowedTruth(right->segments, r.truth.segments_right);
  std::vector<stereo::PredictedPair> predicted;
  std::vector<stereo::SegmentPairIndex> correct;
  std::set<std::pair<int, int>> true_pairs;
  for (const auto& p : r.truth.pairs) true_pairs.insert({p.left, p.right});
  for (const auto& p : matched->pairs) {
    predicted.push_back({p.left, p.right});
    if (true_pairs.count({lf[p.left], rf[p.right]}) != 0) correct.push_back({p.left, p.right});
  }
  totals.score += stereo::ScorePairs(predicted, lf, rf, r.truth);

  // 3D: each triangulated row of a correct pair against the surface point of the truth segment
  // its left side follows, on the same row.
  const auto polylines = stereo::TriangulatePairs(left->segments, right->segments, correct,
                                                  r.scene.left.P, r.scene.right.P);
  for (const auto& poly : polylines) {
    const auto& truth = r.segments_left[lf[poly.left]];
    for (std::size_t i = 0; i < poly.points.size(); ++i) {
      const int row = poly.y_first + static_cast<int>(i) - truth.segment.y_first;
      if (row < 0 || row >= static_cast<int>(truth.points.size())) continue;
      const double e2 = (poly.points[i] - truth.points[row]).squaredNorm();
      totals.errors.push_back(std::sqrt(e2));
      const double range = (truth.points[row] - stereo::CameraCentre(r.scene.left.P)).norm();
      if (range < 0.9 || range > 1.1) continue;
      totals.squared_error += e2;
      ++totals.points;
    }
  }
}

TEST(Perception, MatchersScoredOnRenderedScenes) {
  // Over 20 scenes at the renderer's defaults: every matcher's pair precision and recall are
  // printed; the best of them (ordered; row-overlap epipolar rule, the table-top working volume
  // up to 0.15 m, the lower-penalty conflict rule) keeps precision >= 0.85 and recall >= 0.95
  // (where it stands now: a floor against regressions, below issue 3's precision goal of 0.98),
  // and the points of correct pairs about 1 m from the cameras have an RMS error of at most 2 mm
  // (issue 3's goal).
  std::vector<synth::RenderedScene> scenes;
  for (std::uint64_t seed = 700; seed < 720; ++seed) {
    scenes.push_back(synth::RenderScene(synth::MakeRandomScene(seed), {}));
  }
  for (const auto matcher :
       {stereo::Matcher::kPaper, stereo::Matcher::kAssignment, stereo::Matcher::kOrdered}) {
    Totals totals;
    for (const auto& r : scenes) RunFrame(r, matcher, totals);
    const double rms_mm = 1000.0 * std::sqrt(totals.squared_error / std::max(1L, totals.points));
    std::sort(totals.errors.begin(), totals.errors.end());
    const double median_mm = 1000.0 * totals.errors[totals.errors.size() / 2];
    const double p95_mm = 1000.0 * totals.errors[totals.errors.size() * 95 / 100];
    std::printf(
        "%-10s precision %.3f recall %.3f F1 %.3f; 3D RMS at 1 m %.2f mm (%ld points), all "
        "points median %.2f mm, 95th percentile %.2f mm\n",
        stereo::MatcherName(matcher), totals.score.precision(), totals.score.recall(),
        totals.score.f1(), rms_mm, totals.points, median_mm, p95_mm);
    if (matcher == stereo::Matcher::kOrdered) {
      EXPECT_GE(totals.score.precision(), 0.85);
      EXPECT_GE(totals.score.recall(), 0.95);
    }
    EXPECT_LE(rms_mm, 2.0);
  }
}

// True when the world point (x, y) lies in the object's footprint (grown by `margin`).
bool InFootprint(const stereo::TruthObject& o, const Eigen::Vector2d& xy, double margin) {
  const Eigen::Vector2d d = xy - o.center.head<2>();
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  return std::abs(local.x()) <= o.size.x() / 2 + margin &&
         std::abs(local.y()) <= o.size.y() / 2 + margin;
}

TEST(Perception, BlobsAreTheObjects) {
  // Over 20 scenes (ordered matcher): the share of scenes in which every object is exactly one
  // blob whose centre lies in its footprint and no blob lies on no object; height errors; yaw
  // errors of boxes and books (modulo a quarter turn: a rectangle's axes). Floors where it
  // stands now (>= 65 % of objects one blob, median height error <= 5 mm), far from issue 3's
  // goal: wrong pairs float above the table as spurious blobs.
  int whole_scenes = 0, objects = 0, found = 0, spurious = 0;
  std::vector<double> height_errors, yaw_errors;
  for (std::uint64_t seed = 700; seed < 720; ++seed) {
    const auto r = synth::RenderScene(synth::MakeRandomScene(seed), {});
    const auto left = stereo::ExtractStripes(r.scene.stripes.left, r.scene.ambient->left);
    const auto right = stereo::ExtractStripes(r.scene.stripes.right, r.scene.ambient->right);
    stereo::MatchOptions options;
    options.epipolar = stereo::EpipolarRule::kRowOverlap;
    options.conflict = stereo::ConflictRule::kLowerPenalty;
    options.disparity = *stereo::WorkingVolumeDisparity(r.scene.left.P, r.scene.right.P,
                                                        r.scene.table_z, 0.15, 1.0);
    const auto matched =
        stereo::MatchSegments(left->segments, right->segments, options, stereo::Matcher::kOrdered);
    std::vector<stereo::SegmentPairIndex> pairs;
    for (const auto& p : matched->pairs) pairs.push_back({p.left, p.right});
    const auto polylines = stereo::TriangulatePairs(left->segments, right->segments, pairs,
                                                    r.scene.left.P, r.scene.right.P);
    stereo::SegmentationOptions seg;
    seg.table_z = r.scene.table_z;
    const auto segmentation = stereo::SegmentObjects(polylines, seg);
    ASSERT_TRUE(segmentation.has_value());
    std::vector<int> blobs_on(r.truth.objects.size(), 0);
    bool whole = true;
    for (const auto& blob : segmentation->blobs) {
      int on = -1;
      for (std::size_t o = 0; o < r.truth.objects.size(); ++o) {
        if (InFootprint(r.truth.objects[o], blob.centroid.head<2>(), 0.0)) on = static_cast<int>(o);
      }
      if (on < 0) {
        ++spurious;
        whole = false;
        continue;
      }
      ++blobs_on[on];
      const auto& o = r.truth.objects[on];
      height_errors.push_back(std::abs(blob.height - o.size.z()));
      if (o.class_name == "box" || o.class_name == "book") {
        double e = std::fmod(std::abs(blob.yaw - o.yaw), std::numbers::pi / 2);
        yaw_errors.push_back(std::min(e, std::numbers::pi / 2 - e) * 180 / std::numbers::pi);
      }
    }
    for (std::size_t o = 0; o < r.truth.objects.size(); ++o) {
      ++objects;
      found += blobs_on[o] == 1 ? 1 : 0;
      whole = whole && blobs_on[o] == 1;
    }
    whole_scenes += whole ? 1 : 0;
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  std::printf(
      "blobs: %d of 20 scenes whole, %d of %d objects one blob, %d spurious blobs; "
      "height error median %.1f mm, box yaw error median %.2f deg\n",
      whole_scenes, found, objects, spurious, 1000 * median(height_errors), median(yaw_errors));
  EXPECT_GE(found, objects * 65 / 100);
  EXPECT_LE(median(height_errors), 0.005);
}

}  // namespace
