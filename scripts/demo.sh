#!/usr/bin/env bash
# The main job: set up, build, and run the pipeline on the bundled sample scene.
#
#   bash scripts/demo.sh
#
# The pipeline so far: it reads the bundled "put that there" scene and draws it with its truth,
# runs the perception on it (stripe extraction, segment matching, triangulation; scored against
# the truth), then renders a new random scene with stripe-synth and draws that; last, the full
# run (hmi-run): "put that there" spoken by espeak-ng, fused with the scene's pointing, planned
# and run on the simulated arm, with its report page.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target stripe-synth scene-view stripe-match hmi-run
out=build/demo
mkdir -p "$out"
echo "== the bundled sample scene"
build/release/tools/scene-view datasets/samples/put-that-there --png "$out/put-that-there.png"
echo "== perception on it: stripes in both images, segment matching, 3D, blobs"
build/release/tools/stripe-match datasets/samples/put-that-there \
  --json "$out/put-that-there-match.json" --overlay "$out/put-that-there-match.png" \
  --ply "$out/put-that-there.ply" --pcd "$out/put-that-there.pcd"
echo "== a new random scene"
build/release/tools/stripe-synth --out "$out/random-1" --seed 1 --overwrite
build/release/tools/scene-view "$out/random-1" --png "$out/random-1.png"
echo "demo: pictures in $out/put-that-there.png, $out/put-that-there-match.png and $out/random-1.png"
echo "== the full run: \"put that there\" (espeak-ng speech) on the simulated arm"
# espeak-ng's US voice at its own pace (with 80 ms pauses between the words, -g 8, this
# recogniser hears "put that spoon there": docs/hmi-run.md).
espeak-ng -v en-us -w "$out/put-that-there.wav" "put that there"
build/release/tools/hmi-run --scene datasets/samples/put-that-there --wav "$out/put-that-there.wav" \
  --arm sim --json "$out/put-that-there-run.json" --report "$out/put-that-there-report" </dev/null
echo "demo: the run's report: $(pwd)/$out/put-that-there-report/index.html"
