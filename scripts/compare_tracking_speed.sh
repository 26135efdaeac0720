#!/usr/bin/env bash
# Tracking speed of two mbtrack binaries on the same sequence, run interleaved (A B A B ...) so
# that the drift of a shared machine hits both alike. Prints every run and the medians.
#
#   scripts/compare_tracking_speed.sh BASE_MBTRACK NEW_MBTRACK SEQUENCE [RUNS] [-- track options]
set -euo pipefail
base="$1" new="$2" seq="$3" runs="${4:-5}"
shift $(( $# >= 4 ? 4 : 3 ))
[ "${1:-}" = "--" ] && shift
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
declare -a fb fn
for i in $(seq 1 "$runs"); do
  for which in base new; do
    bin="$base"; [ "$which" = new ] && bin="$new"
    fps="$("$bin" track --input "$seq" --out "$tmp/$which.jsonl" --threads 2 "$@" | awk '/^frames_per_second:/ {print $2}')"
    echo "run $i $which frames_per_second $fps"
    if [ "$which" = base ]; then fb+=("$fps"); else fn+=("$fps"); fi
  done
done
median() { printf "%s\n" "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
mb="$(median "${fb[@]}")" mn="$(median "${fn[@]}")"
echo "base_median_frames_per_second: $mb"
echo "new_median_frames_per_second: $mn"
awk -v b="$mb" -v n="$mn" 'BEGIN {printf "new_over_base: %.3f\n", n / b}'
