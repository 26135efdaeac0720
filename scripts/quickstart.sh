#!/usr/bin/env bash
# The README's first command: install dependencies, build, run the main job on the built-in
# example and print where its outputs are.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
"$root/build/mbtrack" demo --out "$root/out/demo"
