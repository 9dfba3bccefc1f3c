// Stripe extraction speed on a rendered 640x486 stereo pair, on one core, against the floors and
// baselines measured in the same binary: merely reading both image pairs, a plain scalar scan for
// row maxima, and OpenCV's block matchers (StereoBM: 64 disparities, block 15; StereoSGBM: 64
// disparities, block 5) on the same pair. Images are rendered outside the timed loops.
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "stereo/stripes.hpp"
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

void BM_ReadBothPairs(benchmark::State& state) {
  const stereo::Scene& s = Pair();
  for (auto _ : state) {
    std::uint64_t sum = 0;
    for (const cv::Mat* m :
         {&s.stripes.left, &s.stripes.right, &s.ambient->left, &s.ambient->right}) {
      const auto* p = reinterpret_cast<const std::uint64_t*>(m->data);
      for (std::size_t i = 0; i < m->total() / 8; ++i) sum += p[i];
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

void BM_OpenCvStereoBM(benchmark::State& state) {
  cv::setNumThreads(1);
  const stereo::Scene& s = Pair();
  auto matcher = cv::StereoBM::create(64, 15);
  cv::Mat disparity;
  for (auto _ : state) {
    matcher->compute(s.stripes.left, s.stripes.right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
  SetPixels(state);
}
BENCHMARK(BM_OpenCvStereoBM)->Unit(benchmark::kMicrosecond);

void BM_OpenCvStereoSGBM(benchmark::State& state) {
  cv::setNumThreads(1);
  const stereo::Scene& s = Pair();
  auto matcher = cv::StereoSGBM::create(0, 64, 5);
  cv::Mat disparity;
  for (auto _ : state) {
    matcher->compute(s.stripes.left, s.stripes.right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
  SetPixels(state);
}
BENCHMARK(BM_OpenCvStereoSGBM)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
