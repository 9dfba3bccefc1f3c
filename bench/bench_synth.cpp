// Renderer speed: one 640x486 scene with its stripe, ambient and four laser pairs, on one core
// (the target: under 1 s). The scene description is made outside the timed loop; the stages
// (shading passes, truth) are timed by rendering with the parts switched off, for comparison.
#include <benchmark/benchmark.h>

#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace {

synth::SceneSpec Spec(int seed) {
  synth::RandomSceneOptions options;
  options.min_objects = options.max_objects = 5;
  options.laser_targets = 2;
  options.frames_per_target = 2;  // four laser frames
  return synth::MakeRandomScene(seed, options);
}

void BM_RenderScene(benchmark::State& state) {
  const synth::SceneSpec spec = Spec(7);
  synth::RenderOptions options;
  options.imaging.supersample = static_cast<int>(state.range(0));
  for (auto _ : state) {
    synth::RenderedScene rendered = synth::RenderScene(spec, options);
    benchmark::DoNotOptimize(rendered.scene.stripes.left.data);
  }
  const double pixels = 2.0 * options.rig.width * options.rig.height;
  state.counters["pixels/s"] =
      benchmark::Counter(pixels, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RenderScene)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The truth pass alone (stripe crossings of one camera), to see its share of a render.
void BM_StripeCrossings(benchmark::State& state) {
  const synth::SceneSpec spec = Spec(7);
  const synth::RenderOptions options;
  const synth::Rig rig = synth::MakeRig(options.rig, spec.table_z);
  const synth::StripeProjector projector(rig.projector_centre, rig.projector_from_world,
                                         options.projector);
  const synth::World world = synth::BuildWorld(spec);
  for (auto _ : state) {
    auto crossings = synth::FindStripeCrossings(rig.left, world, projector);
    benchmark::DoNotOptimize(crossings.data());
  }
}
BENCHMARK(BM_StripeCrossings)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
