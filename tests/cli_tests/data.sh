# Sourced by tests/cli_test.sh: mbtrack synth, eval and skin train/detect.
seq="$tmp/synth"
expect_ok synth_small "$MBTRACK" synth --out "$seq" --frames 4 --seed 3 --motion fingers --view 20,10 --depth-noise-mm 2 --skin-flip-pct 1 --threads 2
for f in camera.json groundtruth.jsonl depth/000003.png color/000003.png mask/000003.png; do
  [ -s "$seq/$f" ] || { echo "FAIL synth_small: no $f"; fail=1; }
done
[ "$(wc -l <"$seq/groundtruth.jsonl")" -eq 4 ] || { echo "FAIL synth_small: ground truth lines"; fail=1; }
out="$("$MBTRACK" synth --out "$tmp/synth_again" --frames 4 --seed 3 --motion fingers --view 20,10 --depth-noise-mm 2 --skin-flip-pct 1 --threads 1 2>&1)"
if tail -n 1 <<<"$out" | grep -qE '^frames_per_second: [0-9.]+$'; then echo "ok   synth_last_line"; else echo "FAIL synth_last_line: $out"; fail=1; fi
if cmp -s "$seq/groundtruth.jsonl" "$tmp/synth_again/groundtruth.jsonl" && cmp -s "$seq/color/000002.png" "$tmp/synth_again/color/000002.png"; then
  echo "ok   synth_deterministic"; else echo "FAIL synth_deterministic"; fail=1; fi
expect_ok synth_clean_far "$MBTRACK" synth --out "$tmp/synth_far" --frames 1 --distance-mm 2500 --scene none --clean --side left --skin-tone dark

# Evaluating the ground truth against itself: zero error, every frame within 40 mm.
out="$("$MBTRACK" eval --poses "$seq/groundtruth.jsonl" --groundtruth "$seq/groundtruth.jsonl" 2>&1)"
if [ "$(tail -n 2 <<<"$out" | head -n 1)" = "mean_keypoint_error_mm: 0.00" ] && [ "$(tail -n 1 <<<"$out")" = "frames_within_40mm_max_error_pct: 100.00" ]; then
  echo "ok   eval_self"; else echo "FAIL eval_self: $out"; fail=1; fi
# Frames missing from the estimates count as failures.
head -n 2 "$seq/groundtruth.jsonl" >"$tmp/half.jsonl"
out="$("$MBTRACK" eval --poses "$tmp/half.jsonl" --groundtruth "$seq/groundtruth.jsonl" 2>&1)"
if tail -n 1 <<<"$out" | grep -q "pct: 50.00" && grep -q "frames_failed: 2" <<<"$out"; then echo "ok   eval_missing_frames"; else echo "FAIL eval_missing_frames: $out"; fail=1; fi

# Skin models: the shipped default, training on synthetic frames, detection with a true mask.
root="$(dirname "${BASH_SOURCE[0]}")/../.."
expect_ok skin_prior_only "$MBTRACK" skin train --prior-only --bins 64 --out "$tmp/prior.json"
if cmp -s "$tmp/prior.json" "$root/data/skin/default_skin_model.json"; then echo "ok   skin_default_file_reproducible"; else echo "FAIL skin_default_file_reproducible"; fail=1; fi
expect_ok skin_train "$MBTRACK" skin train --image "$seq/color/000000.png" --mask "$seq/mask/000000.png" --image "$seq/color/000001.png" --mask "$seq/mask/000001.png" --out "$tmp/trained.json"
out="$("$MBTRACK" skin detect --image "$seq/color/000003.png" --truth "$seq/mask/000003.png" --dilate 0 --out "$tmp/skin.png" 2>&1)"
if grep -qE '^precision: 0\.9[0-9]+|^precision: 1\.0' <<<"$out" && grep -qE '^recall: 0\.9[0-9]+|^recall: 1\.0' <<<"$out"; then echo "ok   skin_detect_synthetic"; else echo "FAIL skin_detect_synthetic: $out"; fail=1; fi
expect_ok skin_detect_trained "$MBTRACK" skin detect --image "$seq/color/000003.png" --model "$tmp/trained.json" --out "$tmp/skin2.png"

# Bad input: clear messages, non-zero exits, never a crash.
expect_fail synth_bad_motion "unknown motion" "$MBTRACK" synth --out "$tmp/x" --motion juggling
expect_fail synth_bad_view "view must be AZ,EL" "$MBTRACK" synth --out "$tmp/x" --view 45
expect_fail synth_bad_distance "distance-mm must be in" "$MBTRACK" synth --out "$tmp/x" --distance-mm 50
expect_fail synth_bad_frames "frames must be in" "$MBTRACK" synth --out "$tmp/x" --frames 0
expect_fail synth_bad_noise "depth-noise-mm" "$MBTRACK" synth --out "$tmp/x" --depth-noise-mm -3
expect_fail synth_unwritable "cannot" "$MBTRACK" synth --out /proc/mbtrack_no/seq --frames 1
expect_fail eval_missing_file "missing.jsonl: cannot open" "$MBTRACK" eval --poses "$tmp/missing.jsonl" --groundtruth "$seq/groundtruth.jsonl"
: >"$tmp/empty.jsonl"
expect_fail eval_empty_file "empty.jsonl: no pose records" "$MBTRACK" eval --poses "$tmp/empty.jsonl" --groundtruth "$seq/groundtruth.jsonl"
sed '1s/"frame":0,/"frame":0,"objective":NaN,/' "$seq/groundtruth.jsonl" >"$tmp/nan.jsonl"
expect_fail eval_nan "nan.jsonl:1: invalid JSON" "$MBTRACK" eval --poses "$tmp/nan.jsonl" --groundtruth "$seq/groundtruth.jsonl"
echo '{"frame": 0, "keypoints_mm": [[1, 2, 3]]}' >"$tmp/short.jsonl"
expect_fail eval_short_keypoints "list of 21" "$MBTRACK" eval --poses "$tmp/short.jsonl" --groundtruth "$seq/groundtruth.jsonl"
cat "$seq/groundtruth.jsonl" "$seq/groundtruth.jsonl" >"$tmp/twice.jsonl"
expect_fail eval_repeated_frame "appears more than once" "$MBTRACK" eval --poses "$tmp/twice.jsonl" --groundtruth "$seq/groundtruth.jsonl"
expect_fail skin_train_unpaired "one --mask per --image" "$MBTRACK" skin train --image "$seq/color/000000.png" --out "$tmp/m.json"
echo '{"width": 32, "height": 24, "fx": 30, "fy": 30, "cx": 16, "cy": 12}' >"$tmp/tiny_cam.json"
"$MBTRACK" render --pose "$root/data/examples/open_hand_pose.json" --camera "$tmp/tiny_cam.json" --out "$tmp/tiny_d.png" --labels "$tmp/tiny_mask.png" >/dev/null
expect_fail skin_train_size "tiny_mask.png: mask is 32x24, its image" "$MBTRACK" skin train --image "$seq/color/000000.png" --mask "$tmp/tiny_mask.png" --out "$tmp/m.json"
echo "not a png" >"$tmp/corrupt.png"
expect_fail skin_train_corrupt "corrupt.png: not a readable image" "$MBTRACK" skin train --image "$tmp/corrupt.png" --mask "$seq/mask/000000.png" --out "$tmp/m.json"
expect_fail skin_detect_bad_model "not a skin model" "$MBTRACK" skin detect --image "$seq/color/000000.png" --model "$seq/camera.json" --out "$tmp/s.png"
expect_fail skin_detect_bad_threshold "t_min" "$MBTRACK" skin detect --image "$seq/color/000000.png" --t-min 0.9 --out "$tmp/s.png"

# Two hands: both in every ground-truth line, left first; bad hand counts and mismatched motions.
expect_ok synth_two_hands "$MBTRACK" synth --hands 2 --out "$tmp/synth2" --frames 3 --seed 2 --distance-mm 800 --depth-noise-mm 2 --threads 2
if [ "$(grep -c '"hands":\[{.*"side":"left".*"side":"right"' "$tmp/synth2/groundtruth.jsonl")" -eq 3 ]; then
  echo "ok   synth_two_hands_groundtruth"; else echo "FAIL synth_two_hands_groundtruth: $(head -c 300 "$tmp/synth2/groundtruth.jsonl")"; fail=1; fi
expect_ok synth_two_hands_motion "$MBTRACK" synth --hands 2 --motion palm_touch --out "$tmp/synth2b" --frames 1 --clean
expect_fail synth_bad_hands "hands must be 1 or 2" "$MBTRACK" synth --hands 3 --out "$tmp/x" --frames 1
expect_fail synth_two_hand_motion_one_hand "give --hands 2" "$MBTRACK" synth --motion clasping --out "$tmp/x" --frames 1
expect_fail synth_one_hand_motion_two_hands "moves one hand" "$MBTRACK" synth --hands 2 --motion waving --out "$tmp/x" --frames 1
