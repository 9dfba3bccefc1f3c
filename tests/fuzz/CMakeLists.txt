# libFuzzer targets (HMI_BUILD_FUZZ=ON). The `fuzz` preset compiles everything with clang and
# -fsanitize=fuzzer-no-link,address,undefined; each fuzzer links libFuzzer's main here.
# Run one for a bounded time, e.g.:
#   build/fuzz/tests/fuzz/fuzz_scene_reader -dict=tests/fuzz/scene.dict -max_total_time=60 \
#     build/fuzz/corpus tests/fuzz/corpus
# (the first folder collects new inputs; the checked-in seeds stay unchanged).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HMI_BUILD_FUZZ needs clang (libFuzzer); use the `fuzz` preset")
endif()

# The fuzzer compiles the four sources its two parsers use (scene.yaml and truth.json, with the
# camera check and the file helpers) instead of linking stereo::stereo: the README's test command
# builds this target first, with clang and both sanitizers, and the rest of the library (the
# perception pipeline) cost 337 CPU-seconds there, about three minutes of a 2-core CI run, for
# code the fuzzer never calls.
set(HMI_STEREO_SOURCES ${PROJECT_SOURCE_DIR}/libstereo/src)
add_executable(fuzz_scene_reader fuzz_scene_reader.cpp ${HMI_STEREO_SOURCES}/scene.cpp
  ${HMI_STEREO_SOURCES}/truth.cpp ${HMI_STEREO_SOURCES}/camera.cpp ${HMI_STEREO_SOURCES}/file_io.cpp)
target_include_directories(fuzz_scene_reader PRIVATE ${PROJECT_SOURCE_DIR}/libstereo/include
  ${HMI_STEREO_SOURCES})
target_link_libraries(fuzz_scene_reader PRIVATE Eigen3::Eigen opencv_core yaml-cpp
  nlohmann_json::nlohmann_json)
target_link_options(fuzz_scene_reader PRIVATE -fsanitize=fuzzer)
hmi_project_target(fuzz_scene_reader)
