#!/usr/bin/env bash
# Instructions per hypothesis of the inner loop (decode + render + compare), counted by
# callgrind: repeatable whatever else the machine does. Usage: count_instructions.sh [bench args]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/mbtrack"
count() {  # total instructions of a run with $1 batches
  local out
  out=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" bench render --threads 1 \
        --batches "$1" "${@:2}" 2>&1 | grep -oP 'Collected : \K[0-9]+')
  echo "$out"
}
batch=64
prev=""
for a in "$@"; do [[ "$prev" == "--batch" ]] && batch=$a; prev=$a; done 2>/dev/null || true
small=$(count 10 "$@")
large=$(count 110 "$@")
echo "instructions_per_hypothesis: $(( (large - small) / (100 * batch) ))"
