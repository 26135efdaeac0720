#!/usr/bin/env bash
# Configures (once) and builds mbtrack into ./build (Release). Extra arguments go to ninja.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${MBTRACK_BUILD_DIR:-$root/build}"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${MBTRACK_CMAKE_ARGS:-}
fi
cmake --build "$build" -- "$@"
