#!/usr/bin/env bash
# The analogues of the seed's Figs. 5-7 (attachment E): throughput of decode + render + compare
# against tile size, batch size and threads. Prints a markdown table per sweep.
# Usage: scripts/bench_render_curves.sh [seconds per point, default 2]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/mbtrack"
secs="${1:-2}"
point() {  # args: tile batch threads -> "hyp/s us/batch pixel_tests"
  "$bin" bench render --tile "$1" --batch "$2" --threads "$3" --seconds "$secs" |
    awk -F': ' '/^hypotheses_per_second/{h=$2} /^microseconds_per_batch/{u=$2}
                /^pixel_tests_per_hypothesis_view/{p=$2} END{print h, u, p}'
}
echo "### Against tile size (batch 64, 2 threads)"
echo "| tile | hypotheses/s | µs per batch | pixel tests per hypothesis |"
echo "|---|---|---|---|"
for t in 16 32 64 128 256; do read -r h u p < <(point "$t" 64 2); echo "| ${t}×${t} | $h | $u | $p |"; done
echo
echo "### Against batch size (tile 64, 2 threads)"
echo "| batch | hypotheses/s | µs per batch |"
echo "|---|---|---|"
for b in 1 4 16 64 256 1024; do read -r h u p < <(point 64 "$b" 2); echo "| $b | $h | $u |"; done
echo
echo "### Against threads (tile 64, batch 64)"
echo "| threads | hypotheses/s | µs per batch |"
echo "|---|---|---|"
for n in 1 2; do read -r h u p < <(point 64 64 "$n"); echo "| $n | $h | $u |"; done
