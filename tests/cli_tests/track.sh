# Sourced by tests/cli_test.sh: mbtrack track for one hand and two hands, eval of its output,
# the two-hand experiments' option checks.
one="$tmp/track_one"
two="$tmp/track_two"
expect_ok track_synth_one "$MBTRACK" synth --out "$one" --frames 3 --seed 5 --threads 2
expect_ok track_synth_two "$MBTRACK" synth --hands 2 --out "$two" --frames 3 --seed 5 --distance-mm 600 --threads 2

expect_ok track_one "$MBTRACK" track --input "$one" --out "$one/poses.jsonl" --init groundtruth --threads 2
[ "$(wc -l <"$one/poses.jsonl")" -eq 3 ] || { echo "FAIL track_one: pose lines"; fail=1; }
# From the ground truth, three frames: 2.9 mm measured.
error="$("$MBTRACK" eval --poses "$one/poses.jsonl" --groundtruth "$one/groundtruth.jsonl" | awk '/^mean_keypoint_error_mm:/ {print $2}')"
if awk -v e="$error" 'BEGIN{exit !(e != "" && e < 6)}'; then echo "ok   track_one_accuracy ($error mm)"
else echo "FAIL track_one_accuracy: $error mm"; fail=1; fi
# An .mp4 overlay says its codec: H.264 where FFmpeg has an encoder for it (its stream is "avc1").
out="$("$MBTRACK" track --input "$one" --out "$one/p.jsonl" --init groundtruth --overlay "$one/o.mp4" --threads 2 2>&1)"
codec="$(grep -E '^overlay_codec: ' <<<"$out" | awk '{print $2}')"
if [ -s "$one/o.mp4" ] && { [ "$codec" = mpeg4 ] || { [ "$codec" = h264 ] && grep -qa avc1 "$one/o.mp4"; }; }; then
  echo "ok   track_overlay_mp4 ($codec)"; else echo "FAIL track_overlay_mp4: $out"; fail=1; fi
out="$("$MBTRACK" track --hands 2 --input "$two" --out "$two/poses.jsonl" --init groundtruth --overlay "$two/overlay" --threads 2 2>&1)"
if grep -qE '^frames_per_second: [0-9.]+$' <<<"$out" && [ -s "$two/overlay/overlay_000002.png" ]; then
  echo "ok   track_two"; else echo "FAIL track_two: $out"; fail=1; fi
if grep -q '"side":"left"' "$two/poses.jsonl" && grep -q '"side":"right"' "$two/poses.jsonl"; then
  echo "ok   track_two_records_both_hands"; else echo "FAIL track_two_records_both_hands"; fail=1; fi
out="$("$MBTRACK" eval --poses "$two/poses.jsonl" --groundtruth "$two/groundtruth.jsonl" 2>&1)"
error="$(grep -E '^mean_keypoint_error_mm: ' <<<"$out" | awk '{print $2}')"
if grep -q "left_hand_mean_mm" <<<"$out" && grep -q "right_hand_mean_mm" <<<"$out" && awk -v e="$error" 'BEGIN{exit !(e != "" && e < 20)}'; then
  echo "ok   track_two_eval ($error mm)"; else echo "FAIL track_two_eval: $out"; fail=1; fi

expect_fail track_bad_hands "hands must be 1 or 2" "$MBTRACK" track --hands 3 --input "$two" --out "$tmp/p.jsonl"
expect_fail track_gt_hand_count "1 hand\(s\), --hands is 2" "$MBTRACK" track --hands 2 --input "$one" --out "$tmp/p.jsonl" --init groundtruth
expect_fail track_missing_input "no_such_sequence" "$MBTRACK" track --hands 2 --input "$tmp/no_such_sequence" --out "$tmp/p.jsonl"
expect_fail track_bad_collision "collision-weight must be >= 0" "$MBTRACK" track --hands 2 --input "$two" --out "$tmp/p.jsonl" --collision-weight -1
expect_fail bench_tracking_baseline_one_hand "needs --hands 2" "$MBTRACK" bench tracking --experiment baseline --out "$tmp/exp"

# Statuses and the verdict's figures in the poses file; eval's coverage line.
if grep -q '"status":"tracking"' "$one/poses.jsonl" && grep -q '"unexplained_core"' "$one/poses.jsonl" &&
   grep -q '"status":"tracking"' "$two/poses.jsonl"; then
  echo "ok   track_statuses"; else echo "FAIL track_statuses: $(head -c 300 "$one/poses.jsonl")"; fail=1; fi
out="$("$MBTRACK" eval --poses "$one/poses.jsonl" --groundtruth "$one/groundtruth.jsonl" 2>&1)"
if grep -qE '^pose_coverage_pct: 100.00$' <<<"$out" && grep -qE '^keypoints_2_20_mean_mm: [0-9.]+$' <<<"$out"; then
  echo "ok   eval_coverage"; else echo "FAIL eval_coverage: $out"; fail=1; fi
# An unknown side decided by the start: the synthetic hand is a left one.
left="$tmp/track_left"
expect_ok track_synth_left "$MBTRACK" synth --out "$left" --frames 2 --seed 6 --side left --threads 2
expect_ok track_side_auto "$MBTRACK" track --input "$left" --out "$left/poses.jsonl" --side auto --threads 2
if grep -q '"side":"left"' "$left/poses.jsonl"; then
  echo "ok   track_side_auto_left"; else echo "FAIL track_side_auto_left: $(head -c 300 "$left/poses.jsonl")"; fail=1; fi
expect_fail track_bad_view "view" "$MBTRACK" track --hands 2 --input "$two" --out "$tmp/p.jsonl" --view sideways
expect_fail track_bad_side "side" "$MBTRACK" track --input "$one" --out "$tmp/p.jsonl" --side middle
# A hint box with nothing hand-like inside: no hand, no pose invented elsewhere.
expect_ok track_init_box "$MBTRACK" track --input "$one" --out "$tmp/box.jsonl" --init-box 0,0,40,40 --threads 2
if [ "$(grep -c '"status":"no_hand"' "$tmp/box.jsonl")" -eq 3 ]; then
  echo "ok   track_init_box_no_hand"; else echo "FAIL track_init_box_no_hand: $(cat "$tmp/box.jsonl")"; fail=1; fi
expect_fail track_bad_init_box "positive width and height" "$MBTRACK" track --input "$one" --out "$tmp/p.jsonl" --init-box 0,0,10,0
# --calibrate-size: the size estimated from the first verified frames, printed; the poses stay
# accurate (a synthetic hand of the model's own size: the estimate stays near 1).
cal="$tmp/track_cal"
expect_ok track_synth_cal "$MBTRACK" synth --out "$cal" --frames 18 --seed 5 --threads 2
out="$("$MBTRACK" track --input "$cal" --out "$cal/poses.jsonl" --init groundtruth --calibrate-size on --threads 2 2>&1)"
scale="$(grep -E '^hand_size_scale: ' <<<"$out" | awk '{print $2}')"
error="$("$MBTRACK" eval --poses "$cal/poses.jsonl" --groundtruth "$cal/groundtruth.jsonl" | awk '/^mean_keypoint_error_mm:/ {print $2}')"
if grep -qE '^hand_size_finger_length: [0-9.]+$' <<<"$out" && awk -v s="$scale" -v e="$error" 'BEGIN{exit !(s >= 0.9 && s <= 1.1 && e != "" && e < 10)}'; then
  echo "ok   track_calibrate_size (scale $scale, $error mm)"; else echo "FAIL track_calibrate_size: $out / $error"; fail=1; fi
expect_fail track_bad_calibrate "calibrate-size must be on or off" "$MBTRACK" track --input "$one" --out "$tmp/p.jsonl" --calibrate-size maybe
expect_fail track_calibrate_two_hands "only one hand" "$MBTRACK" track --hands 2 --input "$two" --out "$tmp/p.jsonl" --calibrate-size on
expect_fail track_bad_skin_without_depth "skin-without-depth must be unknown or background" "$MBTRACK" track --input "$one" --out "$tmp/p.jsonl" --skin-without-depth maybe
expect_fail track_bad_objective_jump "max_objective_jump must be 0 \(off\) or > 1" "$MBTRACK" track --hands 2 --input "$two" --out "$tmp/p.jsonl" --max-objective-jump 0.5
