#!/usr/bin/env bash
# Builds and runs every test: the libFuzzer target for a bounded number of runs (clang,
# ASan + UBSan), then the release build's GoogleTest suites and tool runs under ctest.
#
#   bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)

echo "== fuzz: scene reader (libFuzzer, ASan + UBSan)"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs" --target fuzz_scene_reader
bash tests/fuzz/run.sh build/fuzz

echo "== release build and tests"
cmake --preset release -DHMI_BUILD_TESTS=ON -DHMI_BUILD_BENCH=ON >/dev/null
cmake --build --preset release -j "$jobs" --target all hmi_tests
ctest --preset release -j "$jobs"
