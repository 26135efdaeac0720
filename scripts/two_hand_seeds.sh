#!/usr/bin/env bash
# The default two-hand sequence (synth --hands 2 --distance-mm 600) with seeds nobody tuned on,
# tracked from the ground-truth start: one line per seed (mean keypoint error, all 21
# keypoints, and keypoints 2-20), then the worst.
#
#   scripts/two_hand_seeds.sh [FIRST_SEED] [LAST_SEED] [FRAMES] [-- track options]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
mbtrack="${MBTRACK:-$root/build/mbtrack}"
first="${1:-1}" last="${2:-10}" frames="${3:-120}"
shift $(( $# >= 3 ? 3 : $# ))
[ "${1:-}" = "--" ] && shift
out="$root/out/two_hand_seeds"
mkdir -p "$out"
worst=0
for seed in $(seq "$first" "$last"); do
  seq="$out/seed$seed"
  "$mbtrack" synth --hands 2 --distance-mm 600 --frames "$frames" --seed "$seed" --out "$seq" > /dev/null
  "$mbtrack" track --hands 2 --input "$seq" --out "$seq/poses.jsonl" --init groundtruth --threads 2 "$@" > "$seq/track.txt"
  "$mbtrack" eval --poses "$seq/poses.jsonl" --groundtruth "$seq/groundtruth.jsonl" > "$seq/eval.txt"
  e="$(awk '/^mean_keypoint_error_mm:/ {print $2}' "$seq/eval.txt")"
  k="$(awk '/^keypoints_2_20_mean_mm:/ {print $2}' "$seq/eval.txt")"
  c="$(awk '/^pose_coverage_pct:/ {print $2}' "$seq/eval.txt")"
  echo "seed $seed mean_keypoint_error_mm $e keypoints_2_20_mean_mm $k pose_coverage_pct $c"
  worst="$(awk -v a="$worst" -v b="$e" 'BEGIN {print (b > a) ? b : a}')"
done
echo "worst_mean_keypoint_error_mm: $worst"
