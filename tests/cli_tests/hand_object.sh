# Sourced by tests/cli_test.sh: hand-object tracking on a multi-view folder (synth --object,
# track, eval), the hand-only baseline, --object auto, overlays, and bad multi-view input.

ho="$tmp/ho_cuboid"
expect_ok ho_synth "$MBTRACK" synth --object cuboid --views 4 --frames 6 --seed 3 --out "$ho"
ho_fast=(--particles 24 --generations 12 --threads 2)
out="$("$MBTRACK" track --input "$ho" --out "$tmp/ho.jsonl" --init groundtruth "${ho_fast[@]}" \
  --overlay "$tmp/ho_overlay" 2>&1)"
if grep -qx "object_type: cuboid" <<<"$out" && grep -qx "views: 4" <<<"$out" && grep -q "^seconds_per_frame: " <<<"$out" &&
   grep -qx "lost: 0" <<<"$out" && grep -qx "reinitialized: 0" <<<"$out" &&
   [ -f "$tmp/ho_overlay/view3/overlay_000005.png" ]; then
  echo "ok   ho_track"; else echo "FAIL ho_track: $out"; fail=1; fi
out="$("$MBTRACK" eval --poses "$tmp/ho.jsonl" --groundtruth "$ho/groundtruth.jsonl" 2>&1)"
pos="$(awk '/^object_position_error_mm:/ {print $2}' <<<"$out")"
kp="$(awk '/^keypoints_2_20_mean_mm:/ {print $2}' <<<"$out")"
if awk -v p="$pos" -v k="$kp" 'BEGIN {exit !(p != "" && k != "" && p < 8 && k < 10)}'; then
  echo "ok   ho_eval (object $pos mm, hand $kp mm)"; else echo "FAIL ho_eval: $out"; fail=1; fi
out="$("$MBTRACK" track --input "$ho" --out "$tmp/ho_none.jsonl" --init groundtruth --object none "${ho_fast[@]}" 2>&1)"
if grep -qx "object_type: none" <<<"$out" && ! grep -q '"objects"' "$tmp/ho_none.jsonl"; then
  echo "ok   ho_hand_only"; else echo "FAIL ho_hand_only: $out"; fail=1; fi
out="$("$MBTRACK" track --input "$ho" --out "$tmp/ho_auto.jsonl" --init groundtruth --object auto --views 0,1 \
  --max-frames 3 "${ho_fast[@]}" 2>&1)"
if grep -q "^object_type: " <<<"$out" && grep -q "^mean_objective_cylinder: " <<<"$out" &&
   grep -q "^frames_best_explained_pct_ellipsoid: " <<<"$out" && [ "$(wc -l <"$tmp/ho_auto.jsonl")" -eq 3 ]; then
  echo "ok   ho_auto"; else echo "FAIL ho_auto: $out"; fail=1; fi

expect_fail ho_view_range "view.*4|out of range|range" "$MBTRACK" track --input "$ho" --out "$tmp/x.jsonl" --views 0,4
expect_fail ho_object_name "unknown object" "$MBTRACK" track --input "$ho" --out "$tmp/x.jsonl" --object sphere
expect_fail ho_views_single "multi-view" "$MBTRACK" track --input "$tmp/nonexistent" --out "$tmp/x.jsonl" --views 0
out="$("$MBTRACK" track --input "$ho" --out "$tmp/ho_init_auto.jsonl" --init auto --max-frames 2 "${ho_fast[@]}" 2>&1)"
if grep -qx "object_type: cuboid" <<<"$out" && head -1 "$tmp/ho_init_auto.jsonl" | grep -q '"status":"reinitialized"'; then
  echo "ok   ho_init_auto"; else echo "FAIL ho_init_auto: $out"; fail=1; fi
# A start 200 mm off the hand (the first record's wrist moved): the fit is lost, the automatic
# start replaces it on that frame (--reinit-after 1) and the hand is tracked from there.
far="$tmp/ho_far"
cp -r "$ho" "$far"
perl -i -pe 'if ($. == 1) { s/"params":\[(-?[\d.eE+-]+)/"\"params\":[" . ($1 + 200)/e }' "$far/groundtruth.jsonl"
out="$("$MBTRACK" track --input "$far" --out "$tmp/ho_far.jsonl" --init groundtruth --reinit-after 1 "${ho_fast[@]}" 2>&1)"
kp="$("$MBTRACK" eval --poses "$tmp/ho_far.jsonl" --groundtruth "$ho/groundtruth.jsonl" 2>&1 | awk '/^mean_keypoint_error_mm:/ {print $2}')"
if grep -qx "reinitialized: [1-9]" <<<"$out" && head -1 "$tmp/ho_far.jsonl" | grep -q '"status":"reinitialized"' &&
   awk -v k="$kp" 'BEGIN {exit !(k != "" && k < 20)}'; then
  echo "ok   ho_reinit_lost ($kp mm)"; else echo "FAIL ho_reinit_lost ($kp mm): $out"; fail=1; fi
# Without re-initialization the wrong fit stays on the wrong spot: the verdict calls every frame
# lost (the skin term threshold of 0.5 before session 9 passed frames 1-5).
out="$("$MBTRACK" track --input "$far" --out "$tmp/ho_far0.jsonl" --init groundtruth --reinit-after 0 "${ho_fast[@]}" 2>&1)"
if grep -qx "lost: 6" <<<"$out" && grep -qx "reinitialized: 0" <<<"$out"; then
  echo "ok   ho_lost_verdict"; else echo "FAIL ho_lost_verdict: $out"; fail=1; fi
expect_fail ho_init_bad "auto or groundtruth" "$MBTRACK" track --input "$ho" --out "$tmp/x.jsonl" --init guess
bad="$tmp/ho_bad"
cp -r "$ho" "$bad"
rm "$bad/view2/color/000004.png"
expect_fail ho_missing_frame "view2.*000004" "$MBTRACK" track --input "$bad" --out "$tmp/x.jsonl" --init groundtruth
cp -r "$ho" "$tmp/ho_bad_cam"
sed -i '0,/"cam_from_world": *\[\[[^]]*\]/s//"cam_from_world": [[0, 0, 0, 0]/' "$tmp/ho_bad_cam/cameras.json"
expect_fail ho_singular_camera "cameras.json" "$MBTRACK" track --input "$tmp/ho_bad_cam" --out "$tmp/x.jsonl" --init groundtruth
