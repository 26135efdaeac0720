# Sourced by tests/cli_test.sh: mbtrack eval of hand-object records (world frame, "hands" form
# with objects): the ground truth against itself and against a perturbed copy.

# hand_object_record FRAME DX_MM OBJECT_JSON [STATUS]: 21 made-up keypoints shifted by DX_MM in x.
hand_object_record() {
  local frame="$1" dx="$2" object="$3" status="${4:-}" k kps=""
  for k in $(seq 0 20); do
    kps+="${kps:+, }[$((k * 10 + frame + dx)), $((2 * k)), 500]"
  done
  printf '{"frame": %d, "hands": [{"side": "right", "keypoints_mm": [%s]}], "objects": [%s]%s}\n' \
    "$frame" "$kps" "$object" "${status:+, \"status\": \"$status\"}"
}
ho_truth="$tmp/ho_truth.jsonl"
ho_est="$tmp/ho_estimate.jsonl"
ho_type="$tmp/ho_type.jsonl"
: >"$ho_truth"; : >"$ho_est"; : >"$ho_type"
for f in 0 1 2; do
  # A 40 x 60 x 80 box; the estimate turns it by 90° about z and swaps its x and y edges (the same
  # solid), is 3 mm off in x and 2 mm too long in one edge; its hand is 1 mm off; frame 2 is lost.
  hand_object_record $f 0 "{\"name\": \"Box\", \"type\": \"cuboid\", \"world_from_object\": [[1, 0, 0, $((10 + f))], [0, 1, 0, 0], [0, 0, 1, 500], [0, 0, 0, 1]], \"size_mm\": [40, 60, 80]}" >>"$ho_truth"
  hand_object_record $f 1 "{\"name\": \"Box\", \"type\": \"cuboid\", \"world_from_object\": [[0, -1, 0, $((13 + f))], [1, 0, 0, 0], [0, 0, 1, 500], [0, 0, 0, 1]], \"size_mm\": [62, 40, 80]}" \
    "$([ $f -eq 2 ] && echo lost || echo tracking)" >>"$ho_est"
  hand_object_record $f 0 "{\"type\": \"ellipsoid\", \"world_from_object\": [[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 500], [0, 0, 0, 1]], \"size_mm\": [20, 30, 40]}" tracking >>"$ho_type"
done

out="$("$MBTRACK" eval --poses "$ho_truth" --groundtruth "$ho_truth" 2>&1)"
if grep -qx "object_position_error_mm: 0.00" <<<"$out" && grep -qx "object_orientation_error_deg: 0.00" <<<"$out" &&
   grep -qx "object_size_error_mm: 0.00" <<<"$out" && grep -qx "mean_keypoint_error_mm: 0.00" <<<"$out" &&
   grep -qx "keypoints_2_20_mean_mm: 0.00" <<<"$out" && grep -qx "object0_true_type: cuboid" <<<"$out"; then
  echo "ok   eval_objects_self"; else echo "FAIL eval_objects_self: $out"; fail=1; fi

out="$("$MBTRACK" eval --poses "$ho_est" --groundtruth "$ho_truth" 2>&1)"
if grep -qx "object_position_error_mm: 3.00" <<<"$out" && grep -qx "object_orientation_error_deg: 0.00" <<<"$out" &&
   grep -qx "object_size_error_mm: 0.67" <<<"$out" && grep -qx "mean_keypoint_error_mm: 1.00" <<<"$out" &&
   grep -qx "keypoints_2_20_mean_mm: 1.00" <<<"$out" && grep -qx "frames_failed: 1 .*" <<<"$out" &&
   grep -qx "object_frames_failed: 1 .*" <<<"$out" &&
   grep -qxF "object0_mean_estimated_size_mm: [40.00, 62.00, 80.00]" <<<"$out" &&
   grep -qxF "object0_mean_true_size_mm: [40.00, 60.00, 80.00]" <<<"$out"; then
  echo "ok   eval_objects_perturbed"; else echo "FAIL eval_objects_perturbed: $out"; fail=1; fi

out="$("$MBTRACK" eval --poses "$ho_type" --groundtruth "$ho_truth" 2>&1)"
if grep -qx "object0_estimated_types: ellipsoid=3" <<<"$out" && grep -qx "object_type_matches: 0 of 3" <<<"$out" &&
   grep -qx "object0_type_accuracy_pct: 0.00" <<<"$out"; then
  echo "ok   eval_objects_wrong_type"; else echo "FAIL eval_objects_wrong_type: $out"; fail=1; fi

# The real hand-object ground truth (when present) against itself.
for ho_seq in 19 21; do
  ho_gt="$(dirname "${BASH_SOURCE[0]}")/../../../shared/realdata/hand-object/$ho_seq/groundtruth.jsonl"
  [ -f "$ho_gt" ] || continue
  out="$("$MBTRACK" eval --poses "$ho_gt" --groundtruth "$ho_gt" 2>&1)"
  if grep -qx "object_position_error_mm: 0.00" <<<"$out" && grep -qx "object_orientation_error_deg: 0.00" <<<"$out" &&
     grep -qx "object_size_error_mm: 0.00" <<<"$out" && grep -qx "keypoints_2_20_mean_mm: 0.00" <<<"$out" &&
     grep -qx "object_groundtruth_frames: 100" <<<"$out"; then
    echo "ok   eval_objects_realdata_$ho_seq"; else echo "FAIL eval_objects_realdata_$ho_seq: $out"; fail=1; fi
done
