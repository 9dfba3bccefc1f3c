#!/usr/bin/env bash
# Re-renders the bundled sample scenes exactly as committed (the renderer is deterministic).
#
#   bash datasets/samples/make-samples.sh [build/release/tools/stripe-synth]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
synth=${1:-$here/../../build/release/tools/stripe-synth}

# The paper's two experiments.
"$synth" --out "$here/put-that-there" --preset put-that-there --seed 1 --overwrite
"$synth" --out "$here/drinking" --preset drinking --seed 2 --overwrite
# Cluttered table tops: six and eight objects; the first with one pointing gesture.
"$synth" --out "$here/clutter-6" --seed 2006 --objects 6 --laser 1 --overwrite
"$synth" --out "$here/clutter-8" --seed 2008 --objects 8 --laser 0 --overwrite
