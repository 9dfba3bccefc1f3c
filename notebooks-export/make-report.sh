#!/usr/bin/env bash
# Regenerates notebooks-export/report/ (report.md and its plots) in one command:
#   bash notebooks-export/make-report.sh
# It renders the two evaluation sets when they are not there yet (tuning: seeds 5000..5099,
# held out: 9000..9099, under $HMI_EVAL_SETS, default build/eval-sets; about a minute each),
# scores every matcher on the held-out set, the paper's matcher exactly as written, sweeps the
# weight simplex at step 0.05 on the tuning set, scores the matchers against noise, stripe
# count, baseline and clutter (30 scenes a level), runs the benchmarks with JSON output, and
# draws the report from those files (kept in build/report-data). About ten minutes on two cores
# the first time, five once the sets exist.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release -DHMI_BUILD_BENCH=ON >/dev/null
cmake --build --preset release --target stripe-synth stripe-eval bench_stripes bench_match
tools=build/release/tools
sets=${HMI_EVAL_SETS:-build/eval-sets}
data=build/report-data
mkdir -p "$sets" "$data"
[ -d "$sets/tune" ] || "$tools/stripe-synth" --out "$sets/tune" --seed 5000 --count 100
[ -d "$sets/held" ] || "$tools/stripe-synth" --out "$sets/held" --seed 9000 --count 100
"$tools/stripe-eval" --dataset "$sets/held" --json "$data/held.json"
"$tools/stripe-eval" --dataset "$sets/held" --matcher paper --penalties paper --uniqueness segment \
  --epipolar endpoints --conflict regret --paper-window --weights 0.3,0.3,0.4 \
  --json "$data/paper-as-written.json"
"$tools/stripe-eval" --dataset "$sets/tune" --matcher paper --matcher ordered --sweep 0.05 \
  --json "$data/sweep-tune.json" --csv "$data/sweep-tune.csv"
# Robustness: 30 scenes (seeds 9100..9129) per level of one parameter, the others at the
# renderer's defaults (noise 2 DN, 40 stripes, baseline 0.12 m, 1..8 objects).
robust=()
for spec in noise:1 noise:2 noise:4 noise:8 stripes:30 stripes:40 stripes:60 \
            baseline:0.08 baseline:0.12 baseline:0.2 objects:2 objects:5 objects:8; do
  name=${spec%%:*}
  value=${spec#*:}
  set_dir="$sets/$name-$value"
  [ -d "$set_dir" ] || "$tools/stripe-synth" --out "$set_dir" --seed 9100 --count 30 "--$name" "$value"
  "$tools/stripe-eval" --dataset "$set_dir" --matcher paper --matcher ordered --quiet \
    --json "$data/$name-$value.json" >/dev/null
  robust+=(--robust "$name=$value=$data/$name-$value.json")
done
build/release/bench/bench_stripes --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=json >"$data/bench_stripes.json"
build/release/bench/bench_match --benchmark_filter='Paper200|Scaling_Realistic' \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_format=json >"$data/bench_match.json"
/usr/bin/python3 notebooks-export/report.py --out notebooks-export/report \
  --eval "pipeline options=$data/held.json" --eval "the paper as written=$data/paper-as-written.json" \
  --sweep "$data/sweep-tune.csv" --bench "$data/bench_stripes.json" --bench "$data/bench_match.json" \
  "${robust[@]}"
