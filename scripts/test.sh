#!/usr/bin/env bash
# The README's second command: install dependencies, build, and run every test: the Release
# build (unit, reference and command-line tests), then the unit tests again under AddressSanitizer
# and UndefinedBehaviorSanitizer (skip those with MBTRACK_SKIP_SANITIZERS=1), then, when clang is
# installed, every parser's fuzzer for 20 s (scripts/fuzz.sh; 10 targets: about 3.5 min plus the
# first clang build into build-fuzz/; skip with MBTRACK_SKIP_FUZZ=1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
ctest --test-dir "${MBTRACK_BUILD_DIR:-$root/build}" --output-on-failure -j 2 "$@"
if [ "${MBTRACK_SKIP_SANITIZERS:-0}" != 1 ]; then
  asan="$root/build-asan"
  MBTRACK_BUILD_DIR="$asan" MBTRACK_CMAKE_ARGS="-DMBTRACK_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo" \
    "$root/scripts/build.sh"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$asan" --output-on-failure -j 2 -LE cli "$@"
fi
if [ "${MBTRACK_SKIP_FUZZ:-0}" != 1 ] && command -v clang++ >/dev/null; then
  "$root/scripts/fuzz.sh" "${MBTRACK_FUZZ_SECONDS:-20}"
fi
