#!/usr/bin/env bash
# Speed of two commits side by side (issue 12's ratios). Builds BASE_REV and HEAD_REV (default
# HEAD) in clean worktrees, cached under OUT/builds/<commit>, then runs the same jobs with both
# binaries interleaved (base, head, base, head, ...) so that the drift of a shared machine hits
# both alike, and prints every run and one table of medians and head/base ratios:
#
#   render         bench render --tile 64 --batch 64 --threads 2         hypotheses_per_second
#   one_hand       synthetic, 100 frames, --init groundtruth, 64 x 25    frames_per_second, end to end
#   one_hand_real  ../shared/realdata/hand/13 (150 real frames, automatic start), when present
#   two_hands      synthetic interaction, 100 frames, --init groundtruth, 64 x 45
#
# The last lines are `ratio_<job>_<metric>: X` for scripts.
#
#   scripts/bench_compare.sh BASE_REV [HEAD_REV] [--rounds N] [--out DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
rounds=3
out="$root/out/bench_compare"
revs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n 2,14p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench_compare.sh: unknown option $1" >&2; exit 2 ;;
    *) revs+=("$1"); shift ;;
  esac
done
if [ ${#revs[@]} -lt 1 ] || [ ${#revs[@]} -gt 2 ]; then
  echo "usage: scripts/bench_compare.sh BASE_REV [HEAD_REV] [--rounds N] [--out DIR]" >&2
  exit 2
fi
[ ${#revs[@]} -eq 1 ] && revs+=(HEAD)
if ! [[ "$rounds" =~ ^[1-9][0-9]*$ ]]; then echo "bench_compare.sh: --rounds must be >= 1" >&2; exit 2; fi
mkdir -p "$out/builds"

build_rev() {  # REV -> prints the path of its mbtrack binary
  local commit tree
  commit="$(git -C "$root" rev-parse --verify "$1^{commit}")" || { echo "bench_compare.sh: no commit $1" >&2; exit 2; }
  tree="$out/builds/$commit"
  if [ ! -x "$tree/build/mbtrack" ]; then
    [ -d "$tree" ] || git -C "$root" worktree add --detach "$tree" "$commit" >/dev/null 2>&1
    cmake -S "$tree" -B "$tree/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMBTRACK_BUILD_TESTS=OFF \
      -DMBTRACK_PYTHON=OFF >"$tree.cmake.log" 2>&1 || { echo "bench_compare.sh: configuring $1 failed: $tree.cmake.log" >&2; exit 1; }
    ninja -C "$tree/build" mbtrack >"$tree.build.log" 2>&1 || { echo "bench_compare.sh: building $1 failed: $tree.build.log" >&2; exit 1; }
  fi
  echo "$tree/build/mbtrack"
}
base_bin="$(build_rev "${revs[0]}")"
head_bin="$(build_rev "${revs[1]}")"
[ -x "$base_bin" ] && [ -x "$head_bin" ] || exit 1
base_name="$(git -C "$root" rev-parse --short "${revs[0]}")"
head_name="$(git -C "$root" rev-parse --short "${revs[1]}")"
echo "base: ${revs[0]} ($base_name) $base_bin"
echo "head: ${revs[1]} ($head_name) $head_bin"

# The same inputs for both, written once by the head binary.
data="$out/data"
[ -f "$data/one/.done" ] || { "$head_bin" synth --out "$data/one" --frames 100 --seed 1 >/dev/null && touch "$data/one/.done"; }
[ -f "$data/two/.done" ] || { "$head_bin" synth --hands 2 --out "$data/two" --frames 100 --distance-mm 600 --seed 1 >/dev/null && touch "$data/two/.done"; }
real="$root/../shared/realdata/hand/13"

jobs=(render one_hand two_hands)
[ -d "$real" ] && jobs=(render one_hand one_hand_real two_hands)
run_job() {  # BINARY JOB -> output lines
  case "$2" in
    render) "$1" bench render --tile 64 --batch 64 --threads 2 ;;
    one_hand) "$1" track --input "$data/one" --out "$out/poses.jsonl" --init groundtruth --threads 2 ;;
    one_hand_real) "$1" track --input "$real" --out "$out/poses.jsonl" --threads 2 ;;
    two_hands) "$1" track --hands 2 --input "$data/two" --out "$out/poses.jsonl" --init groundtruth --threads 2 ;;
  esac
}
metrics_of() {  # JOB -> the output keys it reports
  case "$1" in
    render) echo hypotheses_per_second ;;
    *) echo frames_per_second end_to_end_frames_per_second ;;
  esac
}

results="$out/runs.tsv"
: >"$results"
for round in $(seq 1 "$rounds"); do
  for job in "${jobs[@]}"; do
    for which in base head; do
      bin="$base_bin"; [ "$which" = head ] && bin="$head_bin"
      text="$(run_job "$bin" "$job" 2>&1)" || { echo "bench_compare.sh: $which $job failed:" >&2; echo "$text" >&2; exit 1; }
      for key in $(metrics_of "$job"); do
        value="$(echo "$text" | awk -v k="$key:" '$1 == k {print $2}' | tail -1)"
        [ -n "$value" ] || value=NA
        printf "%s\t%s\t%s\t%s\t%s\n" "$round" "$job" "$key" "$which" "$value" >>"$results"
        echo "round $round $job $which $key $value"
      done
    done
  done
done

median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print "NA"; else print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
echo
echo "| job | metric | base $base_name | head $head_name | head / base |"
echo "|---|---|---:|---:|---:|"
summary=()
for job in "${jobs[@]}"; do
  for key in $(metrics_of "$job"); do
    b="$(awk -F'\t' -v j="$job" -v k="$key" '$2 == j && $3 == k && $4 == "base" && $5 != "NA" {print $5}' "$results" | median)"
    h="$(awk -F'\t' -v j="$job" -v k="$key" '$2 == j && $3 == k && $4 == "head" && $5 != "NA" {print $5}' "$results" | median)"
    r="$(awk -v b="$b" -v h="$h" 'BEGIN {if (b == "NA" || h == "NA" || b == 0) print "NA"; else printf "%.2f", h / b}')"
    echo "| $job | $key | $b | $h | $r |"
    summary+=("ratio_${job}_${key}: $r")
  done
done
echo
printf "%s\n" "${summary[@]}"
