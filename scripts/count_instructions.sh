#!/usr/bin/env bash
# Instructions per hypothesis of the inner loop (decode + render + compare; 64x64 tile, batch 64,
# one thread), counted by callgrind: repeatable whatever else the machine does. Runs the
# fixed-work Google Benchmark (100 batches) with valgrind, collecting inside ComputeSums only.
# `count_instructions.sh --hands 2`: the same for attachment C's joint two-hand hypotheses.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${MBTRACK_BUILD_DIR:-$root/build}/mbtrack_benchmarks"
[ -x "$bin" ] || { echo "count_instructions: build $bin first (scripts/build.sh)" >&2; exit 1; }
filter='EvaluateHandBatchFixed'
[ "${1:-}" = "--hands" ] && [ "${2:-}" = "2" ] && filter='EvaluateTwoHandBatchFixed'
out=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null \
        --toggle-collect='mbtrack::HypothesisEvaluator::ComputeSums*' \
        "$bin" --benchmark_filter="^$filter/" 2>&1)
if grep -q "Illegal opcode\|SIGILL" <<<"$out"; then
  echo "count_instructions: valgrind could not run $bin" >&2; exit 1
fi
total=$(grep -oP 'Collected : \K[0-9]+' <<<"$out" || true)
if [ -z "$total" ] || [ "$total" -eq 0 ]; then
  echo "count_instructions: nothing was counted (benchmark $filter not run?)" >&2; exit 1
fi
# 101 calls: the warm-up plus 100 timed iterations, 64 hypotheses each.
echo "instructions_per_hypothesis: $(( total / (101 * 64) ))"
