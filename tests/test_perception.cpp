// The perception frame end to end on rendered scenes (seeds 700..719, used by no other test and
// by none of the evaluation sets): stereo::Perceive with each matcher, scored against the
// renderer's truth by stereo::ScoreFrame (pairs and points judged row by row, the 3D error of
// the points about 1 m away, the blobs against the objects).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "stereo/perception.hpp"
#include "stereo/perception_score.hpp"
#include "stereo/scene.hpp"
#include "stereo/truth.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace {

const std::vector<synth::RenderedScene>& Scenes() {
  static const std::vector<synth::RenderedScene> scenes = [] {
    std::vector<synth::RenderedScene> out;
    for (std::uint64_t seed = 700; seed < 720; ++seed) {
      out.push_back(synth::RenderScene(synth::MakeRandomScene(seed), {}));
    }
    return out;
  }();
  return scenes;
}

struct Totals {
  stereo::FrameScore score;
  double squared_error_1m = 0.0;  // points 0.9 .. 1.1 m from the left camera
  long points_1m = 0;
};

// Runs the pipeline with `options` over the scenes; the 3D error of the points about 1 m away is
// taken from the correct rows of each pair against the renderer's surface points.
Totals RunPipeline(const stereo::PerceptionOptions& options) {
  Totals totals;
  for (const auto& r : Scenes()) {
    const auto stripes = stereo::ExtractScene(r.scene, options);
    EXPECT_TRUE(stripes.has_value());
    if (!stripes) continue;
    const auto frame = stereo::RecoverScene(r.scene, *stripes, options);
    EXPECT_TRUE(frame.has_value()) << frame.error().message;
    if (!frame) continue;
    totals.score += stereo::ScoreFrame(r.scene, *stripes, *frame, r.truth);
    const auto lf = stereo::FollowedTruth(stripes->left.segments, r.truth.segments_left);
    for (const auto& poly : frame->polylines) {
      if (lf[poly.left] < 0) continue;
      const auto& truth = r.segments_left[lf[poly.left]];
      for (std::size_t i = 0; i < poly.points.size(); ++i) {
        const int row = poly.y_first + static_cast<int>(i) - truth.segment.y_first;
        if (row < 0 || row >= static_cast<int>(truth.points.size())) continue;
        const double e2 = (poly.points[i] - truth.points[row]).squaredNorm();
        if (e2 > 0.01 * 0.01) continue;  // a wrong row: counted by the pair scores, not here
        const double range = (truth.points[row] - stereo::CameraCentre(r.scene.left.P)).norm();
        if (range < 0.9 || range > 1.1) continue;
        totals.squared_error_1m += e2;
        ++totals.points_1m;
      }
    }
  }
  return totals;
}

// The pipeline's defaults, run once for the tests that need them.
const Totals& Defaults() {
  static const Totals totals = RunPipeline({});
  return totals;
}

void Print(const char* name, const Totals& t) {
  const auto& s = t.score;
  std::printf(
      "%-22s pairs %.3f / %.3f (F1 %.3f), points %.3f / %.3f, 3D RMS at 1 m %.2f mm (%ld points); "
      "blobs: %d of %d objects whole, %d spurious, %d of %d scenes whole\n",
      name, s.pairs.precision(), s.pairs.recall(), s.pairs.f1(), s.points.precision(),
      s.points.recall(), 1000 * std::sqrt(t.squared_error_1m / std::max(1L, t.points_1m)),
      t.points_1m, s.blobs.whole, s.blobs.objects, s.blobs.spurious, s.blobs.scenes_whole,
      s.blobs.scenes);
}

TEST(Perception, PipelineDefaultsScoreOnRenderedScenes) {
  // The pipeline's defaults (ordered matcher, shared-row penalties, per-row uniqueness, the
  // working volume with a 3 px margin). Floors a little below where it stands on these seeds
  // (pairs 0.98 / 0.97 and points 0.99 / 0.95 on the 100-scene evaluation sets), and issue 3's
  // 3D goal: RMS error <= 2 mm about 1 m from the cameras.
  const Totals& t = Defaults();
  Print("pipeline (ordered)", t);
  EXPECT_GE(t.score.pairs.precision(), 0.96);
  EXPECT_GE(t.score.pairs.recall(), 0.94);
  EXPECT_GE(t.score.points.precision(), 0.97);
  EXPECT_GE(t.score.points.recall(), 0.92);
  EXPECT_LE(1000 * std::sqrt(t.squared_error_1m / std::max(1L, t.points_1m)), 2.0);
  EXPECT_GT(t.points_1m, 10000);
}

TEST(Perception, EveryMatcherAndThePaperAsWrittenAreScored) {
  // The other two matchers under the same options, and the paper's matcher exactly as the paper
  // states it (end-point epipolar rule, its penalties and regret rule, the constant window), are
  // printed; the pipeline must beat the paper as written by a wide margin on F1, and each
  // matcher must find most true pairs.
  for (const auto m : {stereo::Matcher::kPaper, stereo::Matcher::kAssignment}) {
    stereo::PerceptionOptions o;
    o.matcher = m;
    const Totals t = RunPipeline(o);
    Print(stereo::MatcherName(m), t);
    EXPECT_GE(t.score.pairs.recall(), 0.85) << stereo::MatcherName(m);
  }
  stereo::PerceptionOptions paper;
  paper.matcher = stereo::Matcher::kPaper;
  paper.match = stereo::MatchOptions{};
  paper.use_working_volume = false;
  const Totals as_written = RunPipeline(paper);
  Print("paper as written", as_written);
  const Totals& pipeline = Defaults();
  EXPECT_GT(pipeline.score.pairs.f1(), as_written.score.pairs.f1() + 0.2);
}

TEST(Perception, BlobsAreTheObjects) {
  // Over the 20 scenes (pipeline defaults): objects found whole, spurious blobs, height and
  // box/book yaw errors of whole objects. Floors just under where it stands now (106 of 109
  // objects, 18 of 20 scenes, 1 spurious; 105, 17 and 1 before the fourth round of blobs; 98, 14
  // and 3 before objects in a row along the stripes were kept apart and the ambient images
  // averaged for ridges), short of issue 3's goal of every object whole in 95 % of scenes: some
  // straws (5 to 8 mm thick, within the table band) are crossed by too few stripes to tell from
  // the table's noise, and a few small balls are missed.
  const auto& b = Defaults().score.blobs;
  std::printf(
      "blobs: %d of %d objects whole (%d missed, %d split, %d merged), %d spurious, %d of %d "
      "scenes whole; median errors: centroid %.1f mm, height %.1f mm, box yaw %.2f deg\n",
      b.whole, b.objects, b.missed, b.split, b.merged, b.spurious, b.scenes_whole, b.scenes,
      1000 * stereo::Median(b.centroid_error_m), 1000 * stereo::Median(b.height_error_m),
      stereo::Median(b.yaw_error_deg));
  EXPECT_GE(b.whole, b.objects * 95 / 100);
  EXPECT_GE(b.scenes_whole, 16);
  EXPECT_LE(b.spurious, 3);
  EXPECT_LE(stereo::Median(b.height_error_m), 0.005);
  EXPECT_LE(stereo::Median(b.yaw_error_deg), 6.0);
}

TEST(Perception, TheDrinkingSamplesStrawIsOneBlob) {
  // The paper's second experiment needs the straw as a blob: in the bundled sample scene (6 mm
  // straw, below the table band) it is one blob, with its centroid in its footprint, the cup
  // another, and nothing else.
  const std::string folder = std::string(HMI_SOURCE_DIR) + "/datasets/samples/drinking";
  const auto scene = stereo::ReadScene(folder);
  ASSERT_TRUE(scene.has_value()) << scene.error().message;
  const auto truth = stereo::ReadTruth(folder + "/truth.json");
  ASSERT_TRUE(truth.has_value());
  const auto p = stereo::Perceive(*scene);
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_EQ(p->segmentation.thin_objects, 1);
  const stereo::BlobScore score = stereo::ScoreBlobs(p->segmentation.blobs, *truth);
  EXPECT_EQ(score.whole, 2);
  EXPECT_EQ(score.spurious, 0);
}

// The scene's failures name each object not whole (how, and its class) and each spurious blob.
TEST(Perception, BlobScoreNamesTheFailures) {
  stereo::SceneTruth truth;
  auto object = [](int id, const char* name, double x, double y) {
    stereo::TruthObject o;
    o.id = id;
    o.class_name = name;
    o.center = {x, y, 0.02};
    o.size = {0.06, 0.06, 0.04};
    return o;
  };
  // A and B side by side, C on its own, D split in two, E whole.
  truth.objects = {object(1, "box", 0.50, 0.00), object(2, "box", 0.56, 0.00),
                   object(3, "straw", 0.80, 0.20), object(4, "ball", 0.30, -0.20),
                   object(5, "cup", 0.60, -0.30)};
  // C is seen in both images on rows 12 to 19 of one stripe; a pair with one side on the table
  // (object 0) is not C's.
  auto segment = [](int id, int object_id, int y_first, int rows) {
    return stereo::TruthSegment{id, 0, object_id, y_first, std::vector<double>(rows, 100.0)};
  };
  truth.segments_left = {segment(1, 3, 10, 10), segment(3, 0, 10, 10)};
  truth.segments_right = {segment(2, 3, 12, 14), segment(4, 3, 10, 10)};
  truth.pairs = {{1, 2}, {3, 4}};
  auto blob = [](int id, double x, double y, double half) {
    stereo::Blob b;
    b.id = id;
    b.centroid = {x, y, 0.02};
    b.footprint_hull = {
        {x - half, y - half}, {x + half, y - half}, {x + half, y + half}, {x - half, y + half}};
    return b;
  };
  const std::vector<stereo::Blob> blobs = {blob(0, 0.51, 0.0, 0.06), blob(1, 0.29, -0.2, 0.01),
                                           blob(2, 0.31, -0.2, 0.01), blob(3, 0.6, -0.3, 0.02),
                                           blob(4, 0.0, 0.5, 0.01)};
  const stereo::BlobScore score = stereo::ScoreBlobs(blobs, truth);
  EXPECT_EQ(score.whole, 1);
  ASSERT_EQ(score.failures.size(), 5u);
  // The merged blob belongs to A (its centroid is in A's footprint and nearer A); B has none.
  const std::vector<std::pair<std::string, int>> expected = {
      {"merged", 0}, {"missed", 1}, {"missed", 2}, {"split", 3}, {"spurious", -1}};
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(score.failures[k].kind, expected[k].first) << k;
    EXPECT_EQ(score.failures[k].object, expected[k].second) << k;
  }
  EXPECT_EQ(score.failures[2].class_name, "straw");
  EXPECT_EQ(score.failures[2].truth_pairs, 1);
  EXPECT_EQ(score.failures[2].truth_rows, 8);
  EXPECT_EQ(score.failures[1].truth_pairs, 0);
  EXPECT_EQ(score.failures[3].blobs, 2);
  EXPECT_EQ(score.failures[4].blob, 4);  // the spurious blob's id
  EXPECT_EQ(score.failures[0].blob, -1);
  EXPECT_NEAR(score.failures[4].xy.y(), 0.5, 1e-12);
  // Summed over scenes, the failures are kept in scene order.
  stereo::BlobScore sum = score;
  sum += score;
  EXPECT_EQ(sum.failures.size(), 10u);
}

}  // namespace
