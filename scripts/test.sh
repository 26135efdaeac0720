#!/usr/bin/env bash
# The README's second command: install dependencies, build, and run every test: the Release
# build (unit, reference and command-line tests), the Python module's tests (pytest), then the
# unit tests again under AddressSanitizer and UndefinedBehaviorSanitizer (not the installed-package
# consumer test: a sanitized library needs a sanitized consumer; skip them all with
# MBTRACK_SKIP_SANITIZERS=1), then, when clang is installed, every parser's fuzzer for 20 s
# (scripts/fuzz.sh; 12 targets: about 4 min plus the first clang build into build-fuzz/; skip
# with MBTRACK_SKIP_FUZZ=1), and, when clang-format and clang-tidy are installed, the static
# checks (scripts/lint.sh: formatting and .clang-tidy's checks, about 5 min on 2 cores; skip with
# MBTRACK_SKIP_LINT=1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
build="${MBTRACK_BUILD_DIR:-$root/build}"
ctest --test-dir "$build" --output-on-failure -j 2 "$@"
# The Python tests need an interpreter with numpy and pytest: the one the module was built for,
# else Debian's (install_deps.sh installs them there; a pyenv or venv python3 may lack them).
if [ -f "$build/python_interpreter.txt" ]; then
  python=""
  for candidate in "$(cat "$build/python_interpreter.txt")" python3 /usr/bin/python3; do
    if "$candidate" -c "import numpy, pytest" 2>/dev/null; then python="$candidate"; break; fi
  done
  if [ -z "$python" ]; then
    echo "test.sh: no python3 with numpy and pytest: the Python tests fail" >&2
    exit 1
  fi
  PYTHONPATH="$build/python" MBTRACK="$build/mbtrack" "$python" -m pytest -q -p no:cacheprovider \
    "$root/tests/python"
else
  echo "test.sh: skipping the Python tests: the module was not built (needs pybind11-dev and python3-dev)"
fi
if [ "${MBTRACK_SKIP_LINT:-0}" != 1 ] && command -v clang-format >/dev/null && command -v clang-tidy >/dev/null; then
  MBTRACK_BUILD_DIR="$build" "$root/scripts/lint.sh"
fi
if [ "${MBTRACK_SKIP_SANITIZERS:-0}" != 1 ]; then
  asan="$root/build-asan"
  MBTRACK_BUILD_DIR="$asan" MBTRACK_CMAKE_ARGS="-DMBTRACK_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMBTRACK_PYTHON=OFF" \
    "$root/scripts/build.sh"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$asan" --output-on-failure -j 2 -LE "cli|package" "$@"
fi
if [ "${MBTRACK_SKIP_FUZZ:-0}" != 1 ] && command -v clang++ >/dev/null; then
  "$root/scripts/fuzz.sh" "${MBTRACK_FUZZ_SECONDS:-20}"
fi
