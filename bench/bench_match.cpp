// Segment matcher speed (stereo/match.hpp), one core. The paper's matcher on S = T = 200
// realistic segments (target: under 50 us), a scaling run of all three matchers over
// S = T = 10 .. 1000, and in the same binary the two baselines the constraints are to beat: a
// plain O(n^3) Hungarian and a greedy row-minimum pass over a dense S x T penalty matrix.
//
// Realistic sets are the renderer's truth segments (synth) of an eight-object table-top scene:
// the S leftmost segments of each image, the projector's stripe count raised with S (40 stripes
// up to S = 100, S / 2 above) so that one frame holds them. The 1000 case also uses random sets
// (nearly vertical segments across a wide image, partners shifted by 40..100 px). Two option
// sets: the paper's constraints (end points, 0 < disparity < d, d at 0.6 m) and row overlap
// inside the table-top working volume (table to 0.15 m above it). Data are made outside the
// timed loop. segments/s counts left and right segments together.
//   build/match/bench/bench_match --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "stereo/match.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"
#include "synth/stripe_truth.hpp"

namespace {

using stereo::Matcher;
using stereo::MatchOptions;
using stereo::StripeSegment;

struct SegmentSets {
  std::vector<StripeSegment> left, right;
  MatchOptions paper, volume;  // the two option sets
};

std::vector<StripeSegment> Leftmost(const std::vector<synth::SegmentWithPoints>& truth, int n) {
  std::vector<StripeSegment> all;
  for (const synth::SegmentWithPoints& t : truth) {
    StripeSegment s;
    s.y_first = t.segment.y_first;
    s.x.assign(t.segment.x.begin(), t.segment.x.end());
    all.push_back(std::move(s));
  }
  auto middle = [](const StripeSegment& s) { return s.x.front() + s.x.back(); };
  std::stable_sort(all.begin(), all.end(), [&](const StripeSegment& a, const StripeSegment& b) {
    return middle(a) < middle(b);
  });
  all.resize(std::min<std::size_t>(all.size(), n));
  for (std::size_t i = 0; i < all.size(); ++i) all[i].id = static_cast<int>(i);
  return all;
}

// The truth segments of one rendered eight-object scene (seed 900 unless given), S = T = n.
const SegmentSets& Realistic(int n, int seed = 900) {
  static std::map<std::pair<int, int>, SegmentSets> cache;
  if (auto found = cache.find({n, seed}); found != cache.end()) return found->second;
  synth::RandomSceneOptions scene_options;
  scene_options.min_objects = scene_options.max_objects = 8;
  const synth::SceneSpec spec = synth::MakeRandomScene(seed, scene_options);
  synth::RenderOptions options;
  options.projector.stripes = std::max(40, n / 2);
  const synth::Rig rig = synth::MakeRig(options.rig, spec.table_z);
  const synth::StripeProjector projector(rig.projector_centre, rig.projector_from_world,
                                         options.projector);
  const synth::World world = synth::BuildWorld(spec);
  SegmentSets sets;
  for (const bool is_left : {true, false}) {
    const synth::PinholeCamera& camera = is_left ? rig.left : rig.right;
    const auto segments = synth::LinkCrossings(synth::FindStripeCrossings(camera, world, projector),
                                               options.linking, 0);
    (is_left ? sets.left : sets.right) = Leftmost(segments, n);
  }
  const stereo::Matrix34d P_left = rig.left.Model().P, P_right = rig.right.Model().P;
  sets.paper.disparity.max.constant_px = stereo::MaxDisparityPx(P_left, P_right, 0.6).value();
  sets.volume.epipolar = stereo::EpipolarRule::kRowOverlap;
  sets.volume.disparity =
      stereo::WorkingVolumeDisparity(P_left, P_right, spec.table_z, 0.15, 1.0).value();
  return cache.emplace(std::pair{n, seed}, std::move(sets)).first->second;
}

StripeSegment Line(int y_first, int rows, double x0, double slope, std::mt19937& rng) {
  std::uniform_real_distribution<double> noise(-0.2, 0.2);
  StripeSegment s;
  s.y_first = y_first;
  for (int i = 0; i < rows; ++i) s.x.push_back(static_cast<float>(x0 + slope * i + noise(rng)));
  return s;
}

// Random sets, S = T = n: segments across an image 3.2 n px wide, 9 in 10 with a partner
// shifted by 40..100 px whose ends move by up to a row, the rest spurious.
const SegmentSets& Random(int n) {
  static std::map<int, SegmentSets> cache;
  if (auto found = cache.find(n); found != cache.end()) return found->second;
  std::mt19937 rng(4242 + n);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  SegmentSets sets;
  for (int k = 0; k < n; ++k) {
    const int y_first = integer(0, 440), rows = integer(2, 486 - y_first);
    const double x0 = uniform(0.0, 3.2 * n), slope = uniform(-0.05, 0.05);
    sets.left.push_back(Line(y_first, rows, x0, slope, rng));
    if (integer(0, 9) == 0) {
      sets.right.push_back(Line(integer(0, 440), integer(2, 40), uniform(0.0, 3.2 * n), 0, rng));
    } else {
      const int first = std::max(0, y_first + integer(-1, 1));
      const int last = std::max(first, y_first + rows - 1 + integer(-1, 1));
      sets.right.push_back(Line(first, last - first + 1,
                                x0 + slope * (first - y_first) - uniform(40.0, 100.0), slope, rng));
    }
  }
  sets.volume.epipolar = stereo::EpipolarRule::kRowOverlap;
  sets.volume.disparity = {{35.0, 0.0, 0.0}, {105.0, 0.0, 0.0}};
  return cache.emplace(n, std::move(sets)).first->second;
}

void RunMatcher(benchmark::State& state, const SegmentSets& sets, const MatchOptions& options,
                Matcher matcher) {
  std::size_t pairs = 0;
  stereo::MatchCounts counts;
  for (auto _ : state) {
    auto result = stereo::MatchSegments(sets.left, sets.right, options, matcher);
    benchmark::DoNotOptimize(result);
    pairs = result->pairs.size();
    counts = result->counts;
  }
  state.counters["S"] = static_cast<double>(sets.left.size());
  state.counters["T"] = static_cast<double>(sets.right.size());
  state.counters["candidates"] = static_cast<double>(counts.candidates);
  state.counters["examined"] = static_cast<double>(counts.examined);
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["parts"] = counts.components;  // assignment: components; ordered: bands
  state.counters["segments/s"] =
      benchmark::Counter(static_cast<double>(sets.left.size() + sets.right.size()),
                         benchmark::Counter::kIsIterationInvariantRate);
}

Matcher MatcherOf(const benchmark::State& state) { return static_cast<Matcher>(state.range(0)); }

// The headline: the paper's matcher, S = T = 200 realistic segments.
void BM_Paper200_PaperConstraints(benchmark::State& state) {
  RunMatcher(state, Realistic(200), Realistic(200).paper, Matcher::kPaper);
}
BENCHMARK(BM_Paper200_PaperConstraints)->Unit(benchmark::kMicrosecond);

// The same on eight scenes in turn (seeds 900..907): one input matched again and again lets the
// branch predictor learn it, which flatters every matcher.
void BM_Paper200_PaperConstraints_EightScenes(benchmark::State& state) {
  std::vector<const SegmentSets*> sets;
  for (int seed = 900; seed < 908; ++seed) sets.push_back(&Realistic(200, seed));
  std::size_t next = 0;
  const bool candidates_only = state.range(0) == 1;
  double candidates = 0.0;
  for (auto _ : state) {
    const SegmentSets& s = *sets[next++ % sets.size()];
    if (candidates_only) {
      auto found = stereo::FindCandidates(s.left, s.right, s.paper);
      candidates += static_cast<double>(found->pairs.size());
      benchmark::DoNotOptimize(found);
    } else {
      auto result = stereo::MatchSegments(s.left, s.right, s.paper, Matcher::kPaper);
      candidates += static_cast<double>(result->counts.candidates);
      benchmark::DoNotOptimize(result);
    }
  }
  state.SetLabel(candidates_only ? "candidates only" : "whole matcher");
  state.counters["candidates"] = candidates / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Paper200_PaperConstraints_EightScenes)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Paper200_WorkingVolume(benchmark::State& state) {
  RunMatcher(state, Realistic(200), Realistic(200).volume, Matcher::kPaper);
}
BENCHMARK(BM_Paper200_WorkingVolume)->Unit(benchmark::kMicrosecond);

// The constraints and penalties alone, to see their share.
void BM_Candidates200_PaperConstraints(benchmark::State& state) {
  const SegmentSets& sets = Realistic(200);
  for (auto _ : state) {
    auto candidates = stereo::FindCandidates(sets.left, sets.right, sets.paper);
    benchmark::DoNotOptimize(candidates);
  }
}
BENCHMARK(BM_Candidates200_PaperConstraints)->Unit(benchmark::kMicrosecond);

// Scaling: args (matcher, S = T).
void ScalingArgs(benchmark::internal::Benchmark* b, std::initializer_list<int> sizes) {
  for (const int m : {0, 1, 2}) {
    for (const int n : sizes) b->Args({m, n});
  }
  b->ArgNames({"matcher", "n"})->Unit(benchmark::kMicrosecond);
}

void BM_Scaling_Realistic_WorkingVolume(benchmark::State& state) {
  const SegmentSets& sets = Realistic(static_cast<int>(state.range(1)));
  RunMatcher(state, sets, sets.volume, MatcherOf(state));
}
BENCHMARK(BM_Scaling_Realistic_WorkingVolume)->Apply([](benchmark::internal::Benchmark* b) {
  ScalingArgs(b, {10, 30, 100, 300});
});

void BM_Scaling_Realistic_PaperConstraints(benchmark::State& state) {
  const SegmentSets& sets = Realistic(static_cast<int>(state.range(1)));
  RunMatcher(state, sets, sets.paper, MatcherOf(state));
}
BENCHMARK(BM_Scaling_Realistic_PaperConstraints)->Apply([](benchmark::internal::Benchmark* b) {
  ScalingArgs(b, {10, 30, 100, 300});
});

void BM_Scaling_Random_Overlap(benchmark::State& state) {
  const SegmentSets& sets = Random(static_cast<int>(state.range(1)));
  RunMatcher(state, sets, sets.volume, MatcherOf(state));
}
BENCHMARK(BM_Scaling_Random_Overlap)->Apply([](benchmark::internal::Benchmark* b) {
  ScalingArgs(b, {100, 300, 1000});
});

// Baselines on a dense n x n matrix of the paper's total penalties (non-candidates at the
// largest penalty): what the constraints and the sparse solvers avoid.
std::vector<double> DenseCosts(int n) {
  const SegmentSets& sets = Realistic(n);
  const auto candidates = stereo::FindCandidates(sets.left, sets.right, sets.paper).value();
  std::vector<double> cost(static_cast<std::size_t>(n) * n, 1.0);
  for (const stereo::SegmentPair& c : candidates.pairs) cost[c.left * n + c.right] = c.penalty;
  return cost;
}

// The textbook O(n^3) Hungarian method with potentials, rows = columns = n.
double DenseHungarian(const std::vector<double>& a, int n) {
  if (n <= 0) return 0.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0), minv(n + 1);
  std::vector<int> p(n + 1, 0), way(n + 1, 0);
  std::vector<char> used(n + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = a[(i0 - 1) * n + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  return -v[0];
}

void BM_Baseline_DenseHungarian(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<double> cost = DenseCosts(n);
  for (auto _ : state) benchmark::DoNotOptimize(DenseHungarian(cost, n));
  state.counters["segments/s"] =
      benchmark::Counter(2.0 * n, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Baseline_DenseHungarian)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_Baseline_GreedyRowMinimum(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<double> cost = DenseCosts(n);
  std::vector<int> best(n);
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      const double* row = cost.data() + static_cast<std::size_t>(i) * n;
      best[i] = static_cast<int>(std::min_element(row, row + n) - row);
    }
    benchmark::DoNotOptimize(best.data());
  }
  state.counters["segments/s"] =
      benchmark::Counter(2.0 * n, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Baseline_GreedyRowMinimum)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
