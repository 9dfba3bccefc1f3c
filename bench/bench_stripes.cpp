// Stripe extraction and the perception frame on a rendered 640x486 stereo pair, on one core,
// against the floors and baselines measured in the same binary: merely reading both image pairs, a
// plain scalar scan for row maxima, and OpenCV's block matchers (StereoBM: 64 disparities, block
// 15; StereoSGBM: 64 disparities, block 5) on the same pair. Images are rendered outside the timed
// loops.
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "stereo/match.hpp"
#include "stereo/perception.hpp"
#include "stereo/stripes.hpp"
#include "stereo/triangulate.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace {

const stereo::Scene& Pair() {
  static const stereo::Scene scene = [] {
    synth::RandomSceneOptions random;
    random.min_objects = random.max_objects = 5;
    random.laser_targets = 0;
    return synth::RenderScene(synth::MakeRandomScene(900, random), {}).scene;
  }();
  return scene;
}

void SetPixels(benchmark::State& state) {
  const double pixels = 2.0 * Pair().width * Pair().height;
  state.counters["pixels/s"] =
      benchmark::Counter(pixels, benchmark::Counter::kIsIterationInvariantRate);
}

// The floor: every byte of both pairs (stripe and ambient images) read once, 8 at a time.
void BM_ReadBothPairs(benchmark::State& state) {
  const stereo::Scene& s = Pair();
  for (auto _ : state) {
    std::uint64_t sum = 0;
    for (const cv::Mat* m :
         {&s.stripes.left, &s.stripes.right, &s.ambient->left, &s.ambient->right}) {
      const auto* p = reinterpret_cast<const std::uint64_t*>(m->data);
      const std::size_t words = m->total() / 8;
      for (std::size_t i = 0; i < words; ++i) sum += p[i];
    }
    benchmark::DoNotOptimize(sum);
  }
  SetPixels(state);
}
BENCHMARK(BM_ReadBothPairs)->Unit(benchmark::kMicrosecond);

void BM_ScalarRowMaxima(benchmark::State& state) {
  const stereo::Scene& s = Pair();
  for (auto _ : state) {
    int count = 0;
    for (const cv::Mat* m : {&s.stripes.left, &s.stripes.right}) {
      for (int y = 0; y < m->rows; ++y) {
        const uchar* row = m->ptr<uchar>(y);
        for (int x = 1; x + 1 < m->cols; ++x) {
          if (row[x] > 60 && row[x] > row[x - 1] && row[x] >= row[x + 1]) ++count;
        }
      }
    }
    benchmark::DoNotOptimize(count);
  }
  SetPixels(state);
}
BENCHMARK(BM_ScalarRowMaxima)->Unit(benchmark::kMicrosecond);

void BM_ExtractStripesBothImages(benchmark::State& state) {
  const stereo::Scene& s = Pair();
  std::size_t segments = 0;
  for (auto _ : state) {
    const auto left = stereo::ExtractStripes(s.stripes.left, s.ambient->left);
    const auto right = stereo::ExtractStripes(s.stripes.right, s.ambient->right);
    segments = left->segments.size() + right->segments.size();
    benchmark::DoNotOptimize(segments);
  }
  state.counters["segments"] = static_cast<double>(segments);
  SetPixels(state);
}
BENCHMARK(BM_ExtractStripesBothImages)->Unit(benchmark::kMicrosecond);

// The whole perception frame as stereo::Perceive runs it: extraction of both images, matching,
// triangulation and segmentation into blobs, with the pipeline's defaults and each matcher.
void BM_PerceptionFrame(benchmark::State& state) {
  const stereo::Scene& s = Pair();
  stereo::PerceptionOptions options;
  options.matcher = static_cast<stereo::Matcher>(state.range(0));
  std::size_t points = 0, blobs = 0;
  stereo::PerceptionTiming stages;  // summed over the iterations
  for (auto _ : state) {
    const auto frame = stereo::Perceive(s, options);
    points = frame->points();
    blobs = frame->segmentation.blobs.size();
    stages.extraction_ms += frame->timing.extraction_ms;
    stages.matching_ms += frame->timing.matching_ms;
    stages.triangulation_ms += frame->timing.triangulation_ms;
    stages.segmentation_ms += frame->timing.segmentation_ms;
    benchmark::DoNotOptimize(points);
  }
  // Each stage's mean time within the frame, in microseconds.
  const double per_us = 1000.0 / static_cast<double>(state.iterations());
  state.counters["extract_us"] = stages.extraction_ms * per_us;
  state.counters["match_us"] = stages.matching_ms * per_us;
  state.counters["tri_us"] = stages.triangulation_ms * per_us;
  state.counters["segment_us"] = stages.segmentation_ms * per_us;
  state.SetLabel(stereo::MatcherName(options.matcher));
  state.counters["points"] = static_cast<double>(points);
  state.counters["blobs"] = static_cast<double>(blobs);
  SetPixels(state);
}
BENCHMARK(BM_PerceptionFrame)
    ->Arg(static_cast<int>(stereo::Matcher::kPaper))
    ->Arg(static_cast<int>(stereo::Matcher::kAssignment))
    ->Arg(static_cast<int>(stereo::Matcher::kOrdered))
    ->Unit(benchmark::kMicrosecond);

// The stages after extraction, one at a time (pipeline defaults), on the segments of eight
// different scenes in turn: run again and again on one input, the branch predictor learns that
// input and a stage looks up to three times faster than it is inside a frame.
struct StageInput {
  stereo::Scene scene;
  stereo::SceneStripes stripes;
  stereo::Perception frame;
  std::vector<stereo::SegmentPairIndex> pairs;
};

const std::vector<StageInput>& StageInputs() {
  static const std::vector<StageInput> inputs = [] {
    std::vector<StageInput> out;
    synth::RandomSceneOptions random;
    random.min_objects = random.max_objects = 5;
    random.laser_targets = 0;
    for (int seed = 900; seed < 908; ++seed) {
      StageInput in;
      in.scene = synth::RenderScene(synth::MakeRandomScene(seed, random), {}).scene;
      in.stripes = *stereo::ExtractScene(in.scene);
      in.frame = *stereo::RecoverScene(in.scene, in.stripes, stereo::PerceptionOptions{});
      for (const auto& p : in.frame.matched.pairs) in.pairs.push_back({p.left, p.right});
      out.push_back(std::move(in));
    }
    return out;
  }();
  return inputs;
}

void BM_FrameStage(benchmark::State& state) {
  const std::vector<StageInput>& inputs = StageInputs();
  stereo::PerceptionOptions options;
  const int stage = static_cast<int>(state.range(0));
  std::size_t next = 0, points = 0;
  for (auto _ : state) {
    const StageInput& in = inputs[next++ % inputs.size()];
    if (stage == 0) {
      auto m = stereo::MatchSegments(in.stripes.left.segments, in.stripes.right.segments,
                                     in.frame.match, options.matcher);
      benchmark::DoNotOptimize(m->pairs.data());
    } else if (stage == 1) {
      auto t = stereo::TriangulatePairs(in.stripes.left.segments, in.stripes.right.segments,
                                        in.pairs, in.scene.left.P, in.scene.right.P);
      benchmark::DoNotOptimize(t.data());
    } else {
      stereo::SegmentationOptions seg = options.segmentation;
      seg.table_z = in.scene.table_z;
      auto b = stereo::SegmentObjects(in.frame.polylines, seg);
      benchmark::DoNotOptimize(b->blobs.data());
    }
    points += in.frame.points();
  }
  state.SetLabel(stage == 0 ? "matching (ordered)" : stage == 1 ? "triangulation" : "segmentation");
  state.counters["points"] = static_cast<double>(points) /
                             static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
}
BENCHMARK(BM_FrameStage)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// OpenCV's block matchers, one thread, on the same stripe pair.
void RunOpenCvMatcher(benchmark::State& state, cv::StereoMatcher& matcher) {
  cv::setNumThreads(1);
  const stereo::Scene& s = Pair();
  cv::Mat disparity;
  for (auto _ : state) {
    matcher.compute(s.stripes.left, s.stripes.right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
  SetPixels(state);
}

void BM_OpenCvStereoBM(benchmark::State& state) {
  RunOpenCvMatcher(state, *cv::StereoBM::create(64, 15));  // 64 disparities, block 15
}
BENCHMARK(BM_OpenCvStereoBM)->Unit(benchmark::kMicrosecond);

void BM_OpenCvStereoSGBM(benchmark::State& state) {
  RunOpenCvMatcher(state, *cv::StereoSGBM::create(0, 64, 5));  // 64 disparities, block 5
}
BENCHMARK(BM_OpenCvStereoSGBM)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
