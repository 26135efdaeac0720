#!/usr/bin/env bash
# docs/datasets.md's check of `track --manifest` on data we did not make: the one-hand sequences
# of ../shared/realdata/hand as one dataset, tracked (1) in one run, (2) as shards 1/3, 2/3, 3/3,
# (3) in a run killed with SIGKILL once two sequences are finished, then --resume. Prints whether
# (2) and (3) wrote exactly the poses of (1) (the timing field "ms" aside), how many sequences the
# resume redid, each sequence's keypoint error (2-20) and the wall times. Outputs under OUT.
#
#   scripts/dataset_experiment.sh [OUT] [-- extra track options]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/out/datasets}"
[ $# -gt 0 ] && shift
[ "${1:-}" = "--" ] && shift
extra=("$@")
mbtrack="${MBTRACK:-$root/build/mbtrack}"
data="$root/../shared/realdata/hand"
[ -d "$data" ] || { echo "dataset_experiment: no data at $data" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out"
seqs=(09 11 11-kinect 13 14 14-kinect)
for s in "${seqs[@]}"; do echo "$data/$s"; done >"$out/list.txt"
track() { "$mbtrack" track --manifest "$out/list.txt" --threads 2 "${extra[@]}" "$@"; }
strip_ms() { sed -E 's/"ms":[-+0-9.eE]+,?//' "$1"; }
equal_to_one() {  # DIR: sequences whose poses equal the unsharded run's
  local n=0 s
  for s in "${seqs[@]}"; do
    cmp -s <(strip_ms "$out/one/$s/poses.jsonl") <(strip_ms "$1/$s/poses.jsonl") && n=$((n + 1))
  done
  echo "$n/${#seqs[@]}"
}

t0=$(date +%s.%N)
track --out "$out/one" >"$out/one.txt"
t1=$(date +%s.%N)
for i in 1 2 3; do track --out "$out/shards" --shard "$i/3" >"$out/shard$i.txt"; done
t2=$(date +%s.%N)
"$mbtrack" track --manifest "$out/list.txt" --threads 2 "${extra[@]}" --out "$out/killed" >/dev/null 2>&1 &
pid=$!  # mbtrack itself, not a subshell: SIGKILL must end the run
while [ "$(ls "$out"/killed/*/report.txt 2>/dev/null | wc -l)" -lt 2 ]; do sleep 0.2; done
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
finished=$(ls "$out"/killed/*/report.txt | wc -l)
track --out "$out/killed" --resume >"$out/resume.txt"

echo "sequences: ${#seqs[@]}"
echo "frames: $(grep '^frames:' "$out/one.txt" | awk '{print $2}')"
printf "one_run_seconds: %.1f\nthree_shards_seconds: %.1f\n" "$(echo "$t1 - $t0" | bc)" "$(echo "$t2 - $t1" | bc)"
echo "shards_equal_one_run: $(equal_to_one "$out/shards")"
echo "finished_when_killed: $finished"
echo "resume_skipped: $(grep '^skipped:' "$out/resume.txt" | awk '{print $2}')"
echo "resume_tracked: $(grep '^tracked:' "$out/resume.txt" | awk '{print $2}')"
echo "resume_equal_one_run: $(equal_to_one "$out/killed")"
for s in "${seqs[@]}"; do
  "$mbtrack" eval --poses "$out/one/$s/poses.jsonl" --groundtruth "$data/$s/groundtruth.jsonl" >"$out/one/$s/eval.txt"
  echo "sequence $s keypoints_2_20_mean_mm=$(grep '^keypoints_2_20_mean_mm:' "$out/one/$s/eval.txt" | awk '{print $2}')"
done
echo "--- one run's table"
sed -n '/^sequence /,$p' "$out/one.txt"
