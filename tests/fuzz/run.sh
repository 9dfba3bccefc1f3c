#!/usr/bin/env bash
# Runs every libFuzzer target of a `fuzz` build for a bounded time, starting from the checked-in
# seed corpus (new inputs go to BUILD/corpus/NAME, the seeds stay unchanged). A crash, a hang or
# a sanitizer report fails the run and leaves the input that caused it in BUILD.
#
#   bash tests/fuzz/run.sh build/fuzz [SECONDS]
set -euo pipefail
build=$(cd "${1:?usage: run.sh BUILD [SECONDS]}" && pwd)
seconds=${2:-60}
here=$(cd "$(dirname "$0")" && pwd)
for fuzzer in fuzz_scene_reader; do
  binary="$build/tests/fuzz/$fuzzer"
  corpus="$build/corpus/$fuzzer"
  mkdir -p "$corpus"
  echo "fuzz: $fuzzer for ${seconds} s"
  log="$build/$fuzzer.log"
  if ! (cd "$build" && UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 "$binary" -dict="$here/scene.dict" -max_total_time="$seconds" -timeout=10 \
          -rss_limit_mb=2048 -print_final_stats=1 "$corpus" "$here/corpus" >"$log" 2>&1); then
    tail -n 60 "$log"
    echo "fuzz: $fuzzer FAILED (log: $log; the input that failed is in $build)" >&2
    exit 1
  fi
  grep -E '^Done|average_exec_per_sec|new_units_added' "$log"
done
