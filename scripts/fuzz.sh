#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang into ./build-fuzz (override with
# MBTRACK_FUZZ_BUILD_DIR) and runs each for SECONDS (default 60), one after the other, from the
# seed corpus fuzz/corpus/<target> (copied to build-fuzz/corpus/<target>, which grows between
# runs) and the inputs of past findings (fuzz/regressions/<target>). A crash leaves its input as
# build-fuzz/artifacts/<target>/crash-*. Ends with the lines `fuzz_targets: N` and
# `crashes: N`; exits 1 if anything crashed. MBTRACK_FUZZ_TARGETS="a_fuzzer b_fuzzer" runs only
# those (after building all), so long runs can be split over the cores.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
build="${MBTRACK_FUZZ_BUILD_DIR:-$root/build-fuzz}"
cxx="${MBTRACK_FUZZ_CXX:-$(command -v clang++ || command -v clang++-14 || true)}"
if [ -z "$cxx" ]; then echo "fuzz.sh: clang++ not found" >&2; exit 2; fi
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER="$cxx" -DMBTRACK_FUZZ=ON -DMBTRACK_BUILD_TESTS=OFF -DMBTRACK_PYTHON=OFF || exit 2
fi
cmake --build "$build" --target mbtrack_fuzzers || exit 2

targets=0
crashes=0
for exe in "$build"/fuzz/*_fuzzer; do
  [ -x "$exe" ] || continue
  name="$(basename "$exe")"
  if [ -n "${MBTRACK_FUZZ_TARGETS:-}" ] && [[ " $MBTRACK_FUZZ_TARGETS " != *" $name "* ]]; then continue; fi
  targets=$((targets + 1))
  corpus="$build/corpus/$name"
  artifacts="$build/artifacts/$name"
  mkdir -p "$corpus" "$artifacts"
  [ -d "$root/fuzz/corpus/$name" ] && cp -n "$root/fuzz/corpus/$name"/* "$corpus"/ 2>/dev/null
  # Inputs of past findings (fuzz/regressions/<target>) are read as extra seeds: a regression
  # crashes at once.
  extra=()
  [ -d "$root/fuzz/regressions/$name" ] && extra=("$root/fuzz/regressions/$name")
  dict=()
  [ -f "$root/fuzz/dict/$name.dict" ] && dict=(-dict="$root/fuzz/dict/$name.dict")
  before="$(find "$artifacts" -type f | wc -l)"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$exe" "$corpus" "${extra[@]}" "${dict[@]}" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$artifacts/" -print_final_stats=1 \
    >"$build/$name.log" 2>&1
  rc=$?
  after="$(find "$artifacts" -type f | wc -l)"
  found=$((after - before))
  if [ $rc -ne 0 ] && [ $found -eq 0 ]; then found=1; fi
  crashes=$((crashes + found))
  runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/$name.log" | grep -o '[0-9]*$')"
  echo "$name: ${seconds}s, ${runs:-?} runs, corpus $(ls "$corpus" | wc -l), rc $rc, new crashes $found"
done
echo "fuzz_targets: $targets"
echo "crashes: $crashes"
[ $crashes -eq 0 ]
