# Sourced by tests/cli_test.sh: determinism across thread counts (issue 14). A multi-frame run
# with the automatic start, a loss (the hand leaves the view) and a recovery writes the same
# poses file with 1 and 2 threads, byte for byte except the timing field "ms"; a ball fit writes
# the same fit.json except "fit_seconds" and the "threads" it records.
det="$tmp/determinism"
expect_ok det_synth_hand "$MBTRACK" synth --out "$det/seq" --frames 7 --seed 13 --threads 2
expect_ok det_synth_empty "$MBTRACK" synth --out "$det/empty" --frames 7 --seed 13 --no-hands --threads 2
# Frames 2 and 3: the empty scene (the hand has left the view); it comes back in frame 4.
for i in 000002 000003; do
  cp "$det/empty/depth/$i.png" "$det/seq/depth/$i.png"
  [ -d "$det/seq/color" ] && cp "$det/empty/color/$i.png" "$det/seq/color/$i.png"
done
for t in 1 2; do
  expect_ok "det_track_threads_$t" "$MBTRACK" track --input "$det/seq" --out "$det/poses_$t.jsonl" --threads "$t"
  sed -E 's/"ms":[-+0-9.eE]+,?//' "$det/poses_$t.jsonl" >"$det/poses_$t.stripped"
done
statuses="$(grep -o '"status":"[a-z_]*"' "$det/poses_1.jsonl" | tr '\n' ' ')"
if cmp -s "$det/poses_1.stripped" "$det/poses_2.stripped" && [ -s "$det/poses_1.stripped" ] &&
   [ "$(grep -c '"status":"reinitialized"' "$det/poses_1.jsonl")" -ge 2 ] &&
   grep -q '"status":"no_hand"' "$det/poses_1.jsonl"; then
  echo "ok   det_track_1_vs_2_threads ($statuses)"
else
  echo "FAIL det_track_1_vs_2_threads: $statuses; $(diff "$det/poses_1.stripped" "$det/poses_2.stripped" | head -c 400)"; fail=1
fi

expect_ok det_ball_synth "$MBTRACK" ball synth --out "$det/ball" --seed 4 --noise-m 0.01 --duration-s 1.5
for t in 1 2; do
  expect_ok "det_ball_fit_threads_$t" "$MBTRACK" ball fit --observations "$det/ball/observations3d.csv" \
    --out "$det/fit_$t.json" --threads "$t" --seed 3 --generations 40 --population 24
  grep -vE '"(fit_seconds|threads)"' "$det/fit_$t.json" >"$det/fit_$t.stripped"
done
if cmp -s "$det/fit_1.stripped" "$det/fit_2.stripped" && [ -s "$det/fit_1.stripped" ]; then
  echo "ok   det_ball_fit_1_vs_2_threads"
else
  echo "FAIL det_ball_fit_1_vs_2_threads: $(diff "$det/fit_1.stripped" "$det/fit_2.stripped" | head -c 400)"; fail=1
fi
