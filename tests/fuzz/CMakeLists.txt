# libFuzzer targets (HMI_BUILD_FUZZ=ON). The `fuzz` preset compiles everything with clang and
# -fsanitize=fuzzer-no-link,address,undefined; each fuzzer links libFuzzer's main here.
# Run one for a bounded time, e.g.:
#   build/fuzz/tests/fuzz/fuzz_scene_reader -dict=tests/fuzz/scene.dict -max_total_time=60 \
#     build/fuzz/corpus tests/fuzz/corpus
# (the first folder collects new inputs; the checked-in seeds stay unchanged).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HMI_BUILD_FUZZ needs clang (libFuzzer); use the `fuzz` preset")
endif()

add_executable(fuzz_scene_reader fuzz_scene_reader.cpp)
target_link_libraries(fuzz_scene_reader PRIVATE stereo::stereo)
target_link_options(fuzz_scene_reader PRIVATE -fsanitize=fuzzer)
hmi_project_target(fuzz_scene_reader)
