#!/usr/bin/env bash
# The real-data table of docs/robustness.md: every sequence of ../shared/realdata/hand tracked
# from an automatic start with every seed, evaluated on keypoints 2-20 (hand models place the
# wrist and the thumb CMC differently). Prints one line per run and a summary per sequence
# (mean, worst); writes the per-run poses and reports under OUT.
#
#   scripts/realdata_hands.sh [--data DIR] [--out DIR] [--seeds1 N] [--seeds2 N] [--only 1|2]
#                             [-- extra track options]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="$root/../shared/realdata/hand"
out="$root/out/realdata"
seeds1=10 seeds2=5 only=""
mbtrack="${MBTRACK:-$root/build/mbtrack}"
while [ $# -gt 0 ]; do
  case "$1" in
    --data) data="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --seeds1) seeds1="$2"; shift 2 ;;
    --seeds2) seeds2="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --) shift; break ;;
    *) echo "realdata_hands: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -d "$data" ] || { echo "realdata_hands: no data at $data" >&2; exit 1; }
mkdir -p "$out"
value() { grep -E "^$1: " "$2" | head -n 1 | awk '{print $2}'; }
run() {  # hands sequence seed
  local hands=$1 seq=$2 seed=$3 tag="$out/$2-seed$3"
  "$mbtrack" track --hands "$hands" --input "$data/$seq" --out "$tag.jsonl" --seed "$seed" --threads 2 "${extra[@]}" \
    > "$tag.track.txt"
  "$mbtrack" eval --poses "$tag.jsonl" --groundtruth "$data/$seq/groundtruth.jsonl" > "$tag.eval.txt"
  printf "%s hands=%s seed=%s keypoints_2_20_mean_mm=%s pose_coverage_pct=%s within_40mm_pct=%s initializations=%s fps=%s\n" \
    "$seq" "$hands" "$seed" "$(value keypoints_2_20_mean_mm "$tag.eval.txt")" \
    "$(value pose_coverage_pct "$tag.eval.txt")" "$(value frames_within_40mm_max_error_pct "$tag.eval.txt")" \
    "$(value initializations "$tag.track.txt")" "$(value frames_per_second "$tag.track.txt")"
}
extra=("$@")
results="$out/runs.txt"
: > "$results"
if [ "$only" != 2 ]; then
  for seq in 09 11 13 14 11-kinect 14-kinect; do
    for seed in $(seq 1 "$seeds1"); do run 1 "$seq" "$seed" | tee -a "$results"; done
  done
fi
if [ "$only" != 1 ]; then
  for seq in 03 06; do
    for seed in $(seq 1 "$seeds2"); do run 2 "$seq" "$seed" | tee -a "$results"; done
  done
fi
echo "--- per sequence: mean and worst keypoints_2_20_mean_mm over seeds, worst coverage"
awk '{split($4,e,"="); split($5,c,"="); s[$1]+=e[2]; n[$1]++; if (e[2]>w[$1]) w[$1]=e[2];
      if (!($1 in m) || c[2]<m[$1]) m[$1]=c[2]}
     END {for (k in s) printf "%s runs=%d mean=%.2f worst=%.2f worst_coverage_pct=%s\n", k, n[k], s[k]/n[k], w[k], m[k]}' \
  "$results" | sort
