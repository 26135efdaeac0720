#!/usr/bin/env bash
# The README's second command: install dependencies, build, and run every test.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
ctest --test-dir "${MBTRACK_BUILD_DIR:-$root/build}" --output-on-failure -j 2 "$@"
