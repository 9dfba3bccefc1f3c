#!/usr/bin/env bash
# The main job: set up, build, and run the pipeline on the bundled sample scene.
#
#   bash scripts/demo.sh
#
# For now the pipeline is the scene format and the renderer: it reads the bundled "put that
# there" scene with libstereo's reader and draws it with its truth, then renders a new random
# scene with stripe-synth and draws that.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target stripe-synth scene-view
out=build/demo
mkdir -p "$out"
echo "== the bundled sample scene"
build/release/tools/scene-view datasets/samples/put-that-there --png "$out/put-that-there.png"
echo "== a new random scene"
build/release/tools/stripe-synth --out "$out/random-1" --seed 1 --overwrite
build/release/tools/scene-view "$out/random-1" --png "$out/random-1.png"
echo "demo: pictures in $out/put-that-there.png and $out/random-1.png"
