// Fixtures for the segment matcher suites: segments made by hand, the renderer's truth segments
// of seeds 500..519 as the matcher sees them, scoring of a matcher against them, and random
// segment sets.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "stereo/match.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace match_fixtures {

using stereo::AdjustToOneToOne;
using stereo::EpipolarRule;
using stereo::Matcher;
using stereo::MatchOptions;
using stereo::MatchSegments;
using stereo::SegmentPair;
using stereo::StripeSegment;

inline constexpr Matcher kMatchers[] = {Matcher::kPaper, Matcher::kAssignment, Matcher::kOrdered};

inline StripeSegment Segment(int y_first, std::vector<float> x) {
  StripeSegment s;
  s.y_first = y_first;
  s.x = std::move(x);
  return s;
}

// A straight segment: rows y_first .. y_first + rows - 1, x = x0 + slope * (y - y_first).
inline StripeSegment Line(int y_first, int rows, double x0, double slope = 0.0) {
  std::vector<float> x(rows);
  for (int i = 0; i < rows; ++i) x[i] = static_cast<float>(x0 + slope * i);
  return Segment(y_first, std::move(x));
}

// A scene's truth segments as the matcher sees them, and its true pairs by position.
struct TruthScene {
  std::vector<StripeSegment> left, right;
  std::set<std::pair<int, int>> pairs;
  int achievable = 0;  // the largest one-to-one subset of `pairs`
  stereo::Matrix34d P_left, P_right;
  double table_z = 0.0;
};

inline std::vector<StripeSegment> Converted(const std::vector<stereo::TruthSegment>& truth,
                                            std::map<int, int>& index_of_id) {
  std::vector<StripeSegment> out;
  for (const stereo::TruthSegment& t : truth) {
    StripeSegment s;
    s.id = static_cast<int>(out.size());
    s.y_first = t.y_first;
    s.x.assign(t.x.begin(), t.x.end());
    index_of_id[t.id] = s.id;
    out.push_back(std::move(s));
  }
  return out;
}

// Size of a maximum matching of `pairs` (Kuhn's augmenting paths).
inline int MaximumMatching(const std::set<std::pair<int, int>>& pairs) {
  std::map<int, std::vector<int>> adjacent;
  for (const auto& [l, r] : pairs) adjacent[l].push_back(r);
  std::map<int, int> owner;
  std::function<bool(int, std::set<int>&)> augment = [&](int l, std::set<int>& seen) {
    for (const int r : adjacent[l]) {
      if (!seen.insert(r).second) continue;
      if (!owner.count(r) || augment(owner[r], seen)) {
        owner[r] = l;
        return true;
      }
    }
    return false;
  };
  int size = 0;
  for (const auto& [l, unused] : adjacent) {
    std::set<int> seen;
    size += augment(l, seen);
  }
  return size;
}

// One rendered scene's truth (supersample 1: only the truth is used).
inline TruthScene RenderTruth(int seed) {
  synth::RenderOptions options;
  options.imaging.supersample = 1;
  const synth::RenderedScene rendered = synth::RenderScene(synth::MakeRandomScene(seed), options);
  TruthScene scene;
  std::map<int, int> left_index, right_index;
  scene.left = Converted(rendered.truth.segments_left, left_index);
  scene.right = Converted(rendered.truth.segments_right, right_index);
  for (const stereo::TruthPair& p : rendered.truth.pairs) {
    scene.pairs.insert({left_index.at(p.left), right_index.at(p.right)});
  }
  scene.achievable = MaximumMatching(scene.pairs);
  scene.P_left = rendered.scene.left.P;
  scene.P_right = rendered.scene.right.P;
  scene.table_z = rendered.scene.table_z;
  return scene;
}

// Seeds 500..519, rendered once per test process.
inline const std::vector<TruthScene>& Scenes() {
  static const std::vector<TruthScene> scenes = [] {
    std::vector<TruthScene> out;
    for (int seed = 500; seed < 520; ++seed) out.push_back(RenderTruth(seed));
    return out;
  }();
  return scenes;
}

// The paper's options with d from the nearest working depth, 0.6 m.
inline MatchOptions PaperOptions(const TruthScene& scene) {
  MatchOptions options;
  options.disparity.max.constant_px =
      stereo::MaxDisparityPx(scene.P_left, scene.P_right, 0.6).value();
  return options;
}

// Row overlap and the table-top working volume: the table to 0.15 m above it (the tallest
// everyday object the renderer places is a 0.125 m can), 1 px margin.
inline MatchOptions VolumeOptions(const TruthScene& scene) {
  MatchOptions options;
  options.epipolar = EpipolarRule::kRowOverlap;
  options.disparity =
      stereo::WorkingVolumeDisparity(scene.P_left, scene.P_right, scene.table_z, 0.15, 1.0).value();
  return options;
}

struct Score {
  int predicted = 0, correct = 0, truth = 0, achievable = 0;
  double precision() const { return predicted ? static_cast<double>(correct) / predicted : 0.0; }
  double recall() const { return truth ? static_cast<double>(correct) / truth : 0.0; }
};

inline Score Evaluate(Matcher matcher,
                      const std::function<MatchOptions(const TruthScene&)>& options) {
  Score score;
  for (const TruthScene& scene : Scenes()) {
    const auto result = MatchSegments(scene.left, scene.right, options(scene), matcher);
    EXPECT_TRUE(result.has_value());
    if (!result) continue;
    score.predicted += static_cast<int>(result->pairs.size());
    for (const SegmentPair& p : result->pairs)
      score.correct += scene.pairs.count({p.left, p.right});
    score.truth += static_cast<int>(scene.pairs.size());
    score.achievable += scene.achievable;
  }
  return score;
}

inline void Report(const char* config, const char* matcher, const Score& s) {
  std::printf(
      "[ accuracy ] %-14s %-11s precision %.4f recall %.4f (%d of %d true pairs, %d "
      "predicted; a one-to-one matcher can reach %d)\n",
      config, matcher, s.precision(), s.recall(), s.correct, s.truth, s.predicted, s.achievable);
}

// Random segment sets: nearly vertical stripes across a wide image, true partners shifted by
// 40..100 px with ends moved by a row or two (some cut short), and spurious segments both sides.
struct RandomSets {
  std::vector<StripeSegment> left, right;
};

inline RandomSets MakeRandomSets(int n, std::uint32_t seed, double width = 3.2) {
  std::mt19937 rng(seed);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  RandomSets sets;
  for (int k = 0; k < n; ++k) {
    const int y_first = integer(0, 440);
    const int rows = integer(2, 486 - y_first);
    const double x0 = uniform(0.0, width * n), slope = uniform(-0.05, 0.05);
    sets.left.push_back(Line(y_first, rows, x0, slope));
    if (integer(0, 9) == 0) {  // spurious on the right
      sets.right.push_back(Line(integer(0, 440), integer(2, 40), uniform(0.0, width * n)));
      continue;
    }
    const double disparity = uniform(40.0, 100.0);
    int first = y_first + integer(-1, 1), last = y_first + rows - 1 + integer(-1, 1);
    if (integer(0, 4) == 0) last = first + (last - first) / 2;  // cut short in the right image
    first = std::max(first, 0);
    if (last < first) last = first;
    std::vector<float> x;
    for (int y = first; y <= last; ++y) {
      x.push_back(static_cast<float>(x0 + slope * (y - y_first) - disparity + uniform(-0.2, 0.2)));
    }
    sets.right.push_back(Segment(first, std::move(x)));
  }
  return sets;
}

}  // namespace match_fixtures
