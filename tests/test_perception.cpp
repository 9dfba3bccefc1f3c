// The perception frame end to end on rendered scenes (seeds 700..719, used by no other test):
// extraction in both images, each matcher, triangulation; pair precision and recall against
// truth.json, and the 3D error of the points of correct pairs against the renderer's surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "stereo/match.hpp"
#include "stereo/match_score.hpp"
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
  const auto window =
      stereo::WorkingVolumeDisparity(r.scene.left.P, r.scene.right.P, r.scene.table_z, 0.35, 2.0);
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
  // printed; the best of them (ordered, row-overlap epipolar rule) keeps precision >= 0.72 and
  // recall >= 0.92 (where it stands now: a floor against regressions, below issue 3's goal of
  // 0.98 / 0.95), and the points of correct pairs about 1 m from the cameras have an RMS error
  // of at most 2 mm (issue 3's goal).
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
      EXPECT_GE(totals.score.precision(), 0.72);
      EXPECT_GE(totals.score.recall(), 0.92);
    }
    EXPECT_LE(rms_mm, 2.0);
  }
}

}  // namespace
