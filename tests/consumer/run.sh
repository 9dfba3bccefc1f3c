#!/usr/bin/env bash
# Installs the toolkit from BUILD into a scratch prefix, builds this consumer project against it
# with find_package(StripeHMI), and runs it.   bash tests/consumer/run.sh BUILD SCRATCH [CMAKE ARGS]
# (the build's compiler and linker flags are passed on, so a sanitizer build links too)
set -euo pipefail
build=$1
scratch=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$here" -B "$scratch/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" "$@" >/dev/null
cmake --build "$scratch/build" >/dev/null
"$scratch/build/consumer" "$scratch/scene"
test -f "$scratch/scene/scene.yaml"
rm -rf "$scratch"
