# Sourced by tests/cli_test.sh: faults (issue 14). A frame that cannot be read is reported by
# name and skipped; an output that cannot be written is an error naming the file; no run leaves
# a half-written output file or a temporary file behind.
faults="$tmp/faults"
seq="$faults/seq"
expect_ok faults_synth "$MBTRACK" synth --out "$seq" --frames 5 --seed 7 --threads 2

# no_temporaries DIR NAME: DIR holds no temporary file (.NAME.tmp-*) of an atomic write.
no_temporaries() {
  if ls -A "$1" | grep -q '^\..*\.tmp-'; then echo "FAIL $2: temporary files left: $(ls -A "$1")"; fail=1; fi
}

# A depth frame that is not a PNG (frame 1), a truncated PNG (frame 2) and a depth image of the
# wrong size (frame 3), in the middle of the sequence: reported, skipped, the run goes on.
printf 'not a png' >"$seq/depth/000001.png"
head -c 300 "$seq/color/000002.png" >"$faults/truncated.png" && cp "$faults/truncated.png" "$seq/depth/000002.png"
printf '{"width": 64, "height": 48, "fx": 58, "fy": 58, "cx": 32, "cy": 24}\n' >"$faults/small_camera.json"
expect_ok faults_small_render "$MBTRACK" render --pose "$(dirname "${BASH_SOURCE[0]}")/../../data/examples/open_hand_pose.json" \
  --camera "$faults/small_camera.json" --out "$seq/depth/000003.png"
out="$("$MBTRACK" track --input "$seq" --out "$faults/poses.jsonl" --init groundtruth --threads 2 2>&1)"; rc=$?
if [ $rc -eq 0 ] && [ "$(wc -l <"$faults/poses.jsonl")" -eq 5 ] &&
   [ "$(grep -c '"status":"unreadable"' "$faults/poses.jsonl")" -eq 3 ] &&
   grep -q 'warning: frame 1: .*depth/000001.png' <<<"$out" &&
   grep -q 'warning: frame 2: .*depth/000002.png' <<<"$out" &&
   grep -q 'warning: frame 3: .*depth/000003.png: image is 64x48' <<<"$out" &&
   grep -q '^unreadable_frames: 3$' <<<"$out" &&
   grep -q '"frame":4,.*"status":"tracking"' "$faults/poses.jsonl"; then
  echo "ok   faults_bad_frames_skipped"
else
  echo "FAIL faults_bad_frames_skipped: rc=$rc $out $(cut -c 1-80 "$faults/poses.jsonl" 2>/dev/null)"; fail=1
fi
no_temporaries "$faults" faults_bad_frames_no_temporaries
# A 52-byte depth frame whose text chunk declares 2 GB (fuzz finding 5: libpng allocated it):
# refused before decoding, by name; with no frame tracked the rate is 0, not a division by 0.
overrun="$faults/overrun"
mkdir -p "$overrun/depth"
printf '{"width": 2, "height": 2, "fx": 2, "fy": 2, "cx": 1, "cy": 1}\n' >"$overrun/camera.json"  # the file's 2x2
for i in 000000 000001; do
  cp "$(dirname "${BASH_SOURCE[0]}")/../../fuzz/regressions/depth_png_fuzzer/ztxt_chunk_declares_2gb.png" "$overrun/depth/$i.png"
done
out="$("$MBTRACK" track --input "$overrun" --out "$faults/overrun.jsonl" --threads 2 2>&1)"; rc=$?
if [ $rc -eq 0 ] && grep -q 'warning: frame 1: .*depth/000001.png: .*chunk "zTXt" at byte 33 declares 2052348020 bytes' <<<"$out" &&
   grep -q '^unreadable_frames: 2$' <<<"$out" && grep -q '^frames_per_second: 0.0$' <<<"$out"; then
  echo "ok   faults_chunk_overrun_refused"
else
  echo "FAIL faults_chunk_overrun_refused: rc=$rc $out"; fail=1
fi
# eval counts the skipped frames as failures.
out="$("$MBTRACK" eval --poses "$faults/poses.jsonl" --groundtruth "$seq/groundtruth.jsonl" 2>&1)"
if grep -qE '^frames_failed: 3' <<<"$out"; then echo "ok   faults_eval_counts_skipped"; else echo "FAIL faults_eval_counts_skipped: $out"; fail=1; fi

# A run that stops with an error after the poses file was opened (a bad skin model is read
# after it) leaves the previous file untouched and no temporary file.
printf 'old\n' >"$faults/kept.jsonl"
printf '{"format": "mbtrack_skin_model"' >"$faults/bad_skin.json"
expect_fail faults_error_mid_run "bad_skin.json" "$MBTRACK" track --input "$seq" --out "$faults/kept.jsonl" \
  --skin-model "$faults/bad_skin.json" --threads 2
if [ "$(cat "$faults/kept.jsonl")" = old ]; then echo "ok   faults_old_output_kept"; else echo "FAIL faults_old_output_kept"; fail=1; fi
no_temporaries "$faults" faults_error_no_temporaries

# Outputs that cannot be written: a folder that does not exist, a path under a file, a folder
# as the file, and a full disk (/dev/full). Each is "mbtrack: error: <file>: ...".
printf 'x' >"$faults/a_file"
expect_fail faults_out_no_folder "error: .*nowhere/poses.jsonl: cannot write: no such folder" \
  "$MBTRACK" track --input "$seq" --out "$faults/nowhere/poses.jsonl" --max-frames 1 --threads 2
expect_fail faults_out_under_file "error: .*a_file/poses.jsonl: cannot write" \
  "$MBTRACK" track --input "$seq" --out "$faults/a_file/poses.jsonl" --max-frames 1 --threads 2
expect_fail faults_out_is_folder "error: .*faults: cannot write: is a folder" \
  "$MBTRACK" track --input "$seq" --out "$faults" --max-frames 1 --threads 2
if [ -w /dev/full ]; then
  expect_fail faults_track_disk_full "error: /dev/full: write failed: No space left on device" \
    "$MBTRACK" track --input "$seq" --out /dev/full --max-frames 1 --init groundtruth --threads 2
  expect_fail faults_render_disk_full "error: /dev/full: .*No space left on device" \
    "$MBTRACK" render --pose "$(dirname "${BASH_SOURCE[0]}")/../../data/examples/open_hand_pose.json" \
    --camera "$faults/small_camera.json" --out /dev/full
  expect_fail faults_eval_csv_disk_full "error: /dev/full: .*No space left on device" \
    "$MBTRACK" eval --poses "$faults/poses.jsonl" --groundtruth "$seq/groundtruth.jsonl" --per-frame /dev/full
  expect_ok faults_ball_synth "$MBTRACK" ball synth --out "$faults/ball" --seed 2 --duration-s 0.5
  expect_fail faults_ball_fit_disk_full "error: /dev/full: .*No space left on device" \
    "$MBTRACK" ball fit --observations "$faults/ball/observations3d.csv" --out /dev/full --generations 40 --population 16 --threads 2
fi
expect_fail faults_synth_under_file "error: .*a_file/seq: cannot create the sequence folder" \
  "$MBTRACK" synth --out "$faults/a_file/seq" --frames 1 --threads 2
# Not writable for a non-root user (root writes anyway, so this case runs only without root).
if [ "$(id -u)" -ne 0 ]; then
  mkdir -p "$faults/readonly" && chmod 555 "$faults/readonly"
  expect_fail faults_out_readonly "error: .*readonly/poses.jsonl: cannot write: Permission denied" \
    "$MBTRACK" track --input "$seq" --out "$faults/readonly/poses.jsonl" --max-frames 1 --threads 2
  chmod 755 "$faults/readonly"
fi
