#!/usr/bin/env bash
# Do the AVX2 clones of the pixel loops (core/simd.h) track like the x86-64 baseline? Builds
# HEAD with MBTRACK_BASELINE_ISA=ON in a clean worktree (or takes BASELINE_BIN), then runs the
# same jobs with it and with build/mbtrack (the default build: the loader picks the AVX2 clone
# on this machine): one hand (synthetic, automatic start), two hands (synthetic), a real
# captured sequence, a hand-object sequence (2 views) and a ball fit. Per job: whether the
# outputs are byte-identical (timing fields aside) and, where not, how far the keypoints are
# apart (`mbtrack eval` of one run against the other). Then the renderer's speed with each.
#
#   scripts/isa_compare.sh [OUT]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/out/isa_compare}"
simd="${SIMD_BIN:-$root/build/mbtrack}"
mkdir -p "$out"
base="${BASELINE_BIN:-}"
if [ -z "$base" ]; then
  tree="$out/baseline_tree"
  [ -d "$tree" ] || git -C "$root" worktree add --detach "$tree" HEAD >/dev/null
  cmake -S "$tree" -B "$tree/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMBTRACK_BUILD_TESTS=OFF \
    -DMBTRACK_PYTHON=OFF -DMBTRACK_BASELINE_ISA=ON >/dev/null
  ninja -C "$tree/build" mbtrack >/dev/null
  base="$tree/build/mbtrack"
fi
strip() { sed -E 's/"(ms|fit_seconds|threads)": ?[-+0-9.eE]+,?//g' "$1"; }
data="$out/data"
[ -d "$data/one" ] || "$simd" synth --out "$data/one" --frames 90 --seed 1 >/dev/null
[ -d "$data/two" ] || "$simd" synth --out "$data/two" --hands 2 --frames 60 --seed 2 >/dev/null
[ -d "$data/ho" ] || "$simd" synth --out "$data/ho" --object cuboid --views 2 --frames 20 --seed 3 >/dev/null
[ -d "$data/ball" ] || "$simd" ball synth --out "$data/ball" --seed 4 >/dev/null
real="$root/../shared/realdata/hand/13"
run_jobs() {  # BINARY TAG
  "$1" track --input "$data/one" --out "$out/$2_one.jsonl" --threads 2 >/dev/null
  "$1" track --hands 2 --input "$data/two" --out "$out/$2_two.jsonl" --threads 2 >/dev/null
  [ -d "$real" ] && "$1" track --input "$real" --out "$out/$2_real13.jsonl" --threads 2 >/dev/null
  "$1" track --input "$data/ho" --out "$out/$2_ho.jsonl" --threads 2 >/dev/null
  "$1" ball fit --observations "$data/ball/observations3d.csv" --out "$out/$2_ball.json" --threads 2 >/dev/null
}
run_jobs "$base" baseline
run_jobs "$simd" simd
echo "baseline_binary: $base"
echo "simd_binary: $simd"
for job in one two real13 ho; do
  [ -f "$out/baseline_$job.jsonl" ] || continue
  if cmp -s <(strip "$out/baseline_$job.jsonl") <(strip "$out/simd_$job.jsonl"); then
    echo "$job: identical"
  else
    diff_mm=$("$simd" eval --poses "$out/simd_$job.jsonl" --groundtruth "$out/baseline_$job.jsonl" 2>&1 |
      awk '/^mean_keypoint_error_mm:/ {print $2}' || true)
    first=$( (cmp <(strip "$out/baseline_$job.jsonl") <(strip "$out/simd_$job.jsonl") || true) | awk '{print $NF}')
    # Often only the reported objective differs (its last digits): say whether the poses do.
    if cmp -s <(strip "$out/baseline_$job.jsonl" | sed -E 's/"objective":[-+0-9.eE]+,?//g') \
              <(strip "$out/simd_$job.jsonl" | sed -E 's/"objective":[-+0-9.eE]+,?//g'); then
      echo "$job: poses identical, objective values differ (from line $first)"
    else
      echo "$job: differ (from line $first; keypoints of one run against the other: mean ${diff_mm:-?} mm)"
    fi
  fi
done
if cmp -s <(strip "$out/baseline_ball.json") <(strip "$out/simd_ball.json"); then echo "ball: identical"; else echo "ball: differ"; fi
for tag in baseline simd; do
  bin="$base"; [ $tag = simd ] && bin="$simd"
  echo "render_${tag}_hypotheses_per_second: $("$bin" bench render --tile 64 --batch 64 --threads 2 | tail -n 1 | awk '{print $2}')"
done
