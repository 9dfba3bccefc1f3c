# Google Benchmark programs (target: hmi_bench). Speed targets live here, never in tests.
#   build/release/bench/bench_synth --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
add_custom_target(hmi_bench)

function(hmi_add_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark)
  hmi_project_target(${name})
  add_dependencies(hmi_bench ${name})
endfunction()

hmi_add_bench(bench_synth synth::synth stereo::stereo)
hmi_add_bench(bench_stripes stereo::stereo synth::synth opencv_calib3d)
hmi_add_bench(bench_match stereo::stereo synth::synth)
hmi_add_bench(bench_laser stereo::stereo synth::synth opencv_core)
