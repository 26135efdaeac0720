#!/usr/bin/env bash
# Attachment A's experiments (docs/hand_object.md): hand-object tracking ("hope") against the
# hand-only tracker with the same cues ("hand-only"), on our synthetic multi-view sequences
# and on the realistic ones (../shared/realdata/hand-object/19 and 21). One TSV line per run:
#   data object views method particles generations hand_2_20_mm hand_21_mm object_position_mm
#   object_orientation_deg object_size_mm seconds_per_frame
#
#   scripts/hand_object_experiments.sh budget|views|real|types [FRAMES]
#     budget: 3 objects x {2, 8} views x PSO budgets x both methods (Fig. 3 a-d)
#     views:  3 objects x 1-8 views, 64 x 40, both methods (Fig. 3 e)
#     real:   19 and 21 x {2, 4, 8} views, 64 x 40, both methods
#     types:  --object auto on every sequence (Table 3)
#     real-auto: 19 and 21 x {2, 4, 8} views, hope, started by --init auto (no ground truth)
#     paper-sizes: the paper's large box (77 x 129 x 156) and cylinder (r 55, h 128), {2, 8} views
#     seeds: 3 objects x sequences of seeds 2 and 3 x {2, 8} views x both methods, 64 x 40
#     timing: the synthetic cuboid, 1/2/4/8 views, 64 x 40, 2 threads, 3 interleaved rounds
#             (run it on a quiet machine: its last column is what it is for)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
mbtrack="${MBTRACK:-$root/build/mbtrack}"
what="${1:?budget|views|real|types}"
frames="${2:-50}"
realdata="${REALDATA:-$root/../shared/realdata/hand-object}"
out="$root/out/hand_object"
mkdir -p "$out"

view_list() {  # the first N views of the ring order (opposite pairs first)
  local n="$1" list="" i
  for ((i = 0; i < n; i++)); do list="${list:+$list,}$i"; done
  echo "$list"
}

synth() {  # object [sizes a,b,c] -> folder (seed $SEED, default 1)
  local seed="${SEED:-1}"
  local dir="$out/synth-$1${2:+-$2}${SEED:+-seed$SEED}"
  if [ ! -f "$dir/groundtruth.jsonl" ]; then
    "$mbtrack" synth --object "$1" ${2:+--object-size "$2"} --views 8 --frames "$frames" --seed "$seed" --out "$dir" > /dev/null
  fi
  echo "$dir"
}

run() {  # data_name folder object views method particles generations [extra track options]
  local name="$1" dir="$2" object="$3" views="$4" method="$5" particles="$6" generations="$7"
  shift 7
  local init="${INIT:-groundtruth}"
  local tag="$name-$views-$method-${particles}x$generations-$init" obj_opt="$object"
  [ "$method" = hand-only ] && obj_opt=none
  local res="$out/$tag"
  mkdir -p "$res"
  "$mbtrack" track --input "$dir" --out "$res/poses.jsonl" --init "$init" --views "$(view_list "$views")" \
    --object "$obj_opt" --particles "$particles" --generations "$generations" --threads 2 \
    --max-frames "$frames" "$@" > "$res/track.txt"
  "$mbtrack" eval --poses "$res/poses.jsonl" --groundtruth "$dir/groundtruth.jsonl" > "$res/eval.txt"
  local k e p o s t
  k="$(awk '/^keypoints_2_20_mean_mm:/ {print $2}' "$res/eval.txt")"
  e="$(awk '/^mean_keypoint_error_mm:/ {print $2}' "$res/eval.txt")"
  p="$(awk '/^object_position_error_mm:/ {print $2}' "$res/eval.txt")"
  o="$(awk '/^object_orientation_error_deg:/ {print $2}' "$res/eval.txt")"
  s="$(awk '/^object_size_error_mm:/ {print $2}' "$res/eval.txt")"
  t="$(awk '/^seconds_per_frame:/ {print $2}' "$res/track.txt")"
  [ "$method" = hand-only ] && p=- o=- s=-
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$object" "$views" "$method" "$particles" \
    "$generations" "$k" "$e" "${p:--}" "${o:--}" "${s:--}" "$t"
}

printf 'data\tobject\tviews\tmethod\tparticles\tgenerations\thand_2_20_mm\thand_21_mm\tobject_position_mm\tobject_orientation_deg\tobject_size_mm\tseconds_per_frame\n'
case "$what" in
  budget)
    for object in ellipsoid cuboid cylinder; do
      dir="$(synth "$object")"
      for views in 2 8; do
        for budget in 16x20 32x30 64x40; do
          for method in hope hand-only; do
            run "synth-$object" "$dir" "$object" "$views" "$method" "${budget%x*}" "${budget#*x}"
          done
        done
      done
    done ;;
  views)
    for object in ellipsoid cuboid cylinder; do
      dir="$(synth "$object")"
      for views in 1 2 3 4 5 6 7 8; do
        for method in hope hand-only; do run "synth-$object" "$dir" "$object" "$views" "$method" 64 40; done
      done
    done ;;
  real)
    for seq in 19 21; do
      [ -d "$realdata/$seq" ] || { echo "missing $realdata/$seq" >&2; exit 1; }
      object="$(head -1 "$realdata/$seq/groundtruth.jsonl" | sed 's/.*"type": *"\([a-z]*\)".*/\1/')"
      for views in 2 4 8; do
        for method in hope hand-only; do run "real-$seq" "$realdata/$seq" "$object" "$views" "$method" 64 40; done
      done
    done ;;
  types)
    for object in ellipsoid cuboid cylinder; do
      dir="$(synth "$object")"
      run "synth-$object-auto" "$dir" auto 8 hope 64 40
      grep -E '^(object_type|mean_objective|frames_best)' "$out/synth-$object-auto-8-hope-64x40-groundtruth/track.txt" | sed 's/^/#  /'
    done
    for seq in 19 21; do
      run "real-$seq-auto" "$realdata/$seq" auto 8 hope 64 40
      grep -E '^(object_type|mean_objective|frames_best)' "$out/real-$seq-auto-8-hope-64x40-groundtruth/track.txt" | sed 's/^/#  /'
    done ;;
  paper-sizes)
    for spec in cuboid:77,129,156 cylinder:55,128; do
      object="${spec%%:*}" size="${spec#*:}"
      dir="$(synth "$object" "$size")"
      for views in 2 8; do
        for method in hope hand-only; do run "synth-$object-$size" "$dir" "$object" "$views" "$method" 64 40; done
      done
    done ;;
  seeds)
    for seed in 2 3; do
      for object in ellipsoid cuboid cylinder; do
        dir="$(SEED=$seed synth "$object")"
        for views in 2 8; do
          for method in hope hand-only; do run "synth-$object-seed$seed" "$dir" "$object" "$views" "$method" 64 40; done
        done
      done
    done ;;
  timing)
    dir="$(synth cuboid)"
    for round in 1 2 3; do
      for views in 1 2 4 8; do run "synth-cuboid-round$round" "$dir" cuboid "$views" hope 64 40; done
    done ;;
  real-auto)
    for seq in 19 21; do
      object="$(head -1 "$realdata/$seq/groundtruth.jsonl" | sed 's/.*"type": *"\([a-z]*\)".*/\1/')"
      for views in 2 4 8; do INIT=auto run "real-$seq-initauto" "$realdata/$seq" "$object" "$views" hope 64 40; done
    done ;;
  *) echo "unknown experiment $what" >&2; exit 2 ;;
esac
