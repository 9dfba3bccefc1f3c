#!/usr/bin/env bash
# The main job: set up, build, and run the pipeline on the bundled sample scene.
#
#   bash scripts/demo.sh
#
# For now the pipeline is the scene format and the renderer: it renders the paper's
# "put that there" scene, reads it back with libstereo's reader and draws it with its truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release -DHMI_BUILD_TESTS=OFF -DHMI_BUILD_BENCH=OFF >/dev/null
cmake --build --preset release --target stripe-synth scene-view
out=build/demo
mkdir -p "$out"
build/release/tools/stripe-synth --out "$out/put-that-there" --preset put-that-there --seed 1 --overwrite
build/release/tools/scene-view "$out/put-that-there" --png "$out/put-that-there.png"
echo "demo: the rendered scene is in $out/put-that-there, its picture in $out/put-that-there.png"
