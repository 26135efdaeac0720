# End-to-end tests of `mbtrack ball ...` (issue 5). Sourced by tests/cli_test.sh, which defines
# expect_ok, expect_fail, $MBTRACK and $tmp.
ball="$tmp/ball"
mkdir -p "$ball"

expect_ok ball_synth "$MBTRACK" ball synth --out "$ball/s" --seed 3 --noise-m 0.03 --duration-s 2
for f in observations3d.csv cameras.json cam0.csv cam3.csv groundtruth.json; do
  if [ ! -s "$ball/s/$f" ]; then echo "FAIL ball_synth_files: $f missing"; fail=1; fi
done

# A short fit: the printed contract lines come last.
out="$("$MBTRACK" ball fit --observations "$ball/s/observations3d.csv" --out "$ball/fit.json" \
  --threads 2 --seed 1 --generations 60 --population 24 2>&1)"
if [ $? -ne 0 ] || ! tail -n 2 <<<"$out" | head -n 1 | grep -qE '^fit_seconds: [0-9.]+$' ||
   ! tail -n 1 <<<"$out" | grep -qE '^mean_observation_error_m: [0-9.e-]+$'; then
  echo "FAIL ball_fit_3d: $out"; fail=1
else
  echo "ok   ball_fit_3d"
fi
out="$("$MBTRACK" ball eval --fit "$ball/fit.json" --groundtruth "$ball/s/groundtruth.json" 2>&1)"
if ! tail -n 1 <<<"$out" | grep -qE '^mean_trajectory_error_m: [0-9.]+$' ||
   ! grep -q '^spin_error_rad_s: ' <<<"$out"; then
  echo "FAIL ball_eval: $out"; fail=1
else
  echo "ok   ball_eval"
fi
out="$("$MBTRACK" ball fit --observations2d "$ball/s/cam0.csv" --cameras "$ball/s/cameras.json" \
  --camera 0 --scene "$ball/s/groundtruth.json" --out "$ball/fit2d.json" --generations 40 \
  --population 24 2>&1)"
if ! tail -n 1 <<<"$out" | grep -qE '^mean_observation_error_px: [0-9.e-]+$'; then
  echo "FAIL ball_fit_2d: $out"; fail=1
else
  echo "ok   ball_fit_2d"
fi
expect_ok ball_plot_3d "$MBTRACK" ball plot --fit "$ball/fit.json" \
  --observations "$ball/s/observations3d.csv" --groundtruth "$ball/s/groundtruth.json" \
  --out "$ball/plot3d.png"
expect_ok ball_plot_2d "$MBTRACK" ball plot --fit "$ball/fit2d.json" \
  --observations2d "$ball/s/cam0.csv" --cameras "$ball/s/cameras.json" --camera 0 \
  --out "$ball/plot2d.png"
[ -s "$ball/plot3d.png" ] && [ -s "$ball/plot2d.png" ] || { echo "FAIL ball_plot_files"; fail=1; }

# Detection on rendered frames of a synchronised rig, then triangulation.
expect_ok ball_synth_images "$MBTRACK" ball synth --out "$ball/img" --seed 2 --duration-s 0.2 \
  --fps 30 --sync --images
out="$("$MBTRACK" ball detect --images "$ball/img/images" --cameras "$ball/img/cameras.json" \
  --out "$ball/det" 2>&1)"
if ! grep -q '^detections: 28$' <<<"$out" || [ ! -s "$ball/det/observations3d.csv" ]; then
  echo "FAIL ball_detect: $out"; fail=1
else
  echo "ok   ball_detect"
fi

# Bad input: clear errors, never a crash.
printf '' >"$ball/empty.csv"
printf 't,x,y,z\n0,0,0,0.3\n' >"$ball/one.csv"
printf 't,x,y,z\n0,0,0,0.3\n0.1,nan,0,0.3\n0.2,0,0,0.3\n' >"$ball/nan.csv"
printf 't,x,y,z\n0,0,0,0.3\n0.2,0,0,0.3\n0.1,0,0,0.3\n' >"$ball/unsorted.csv"
expect_fail ball_fit_empty "empty.csv.*empty file" "$MBTRACK" ball fit --observations "$ball/empty.csv" --out "$ball/x.json"
expect_fail ball_fit_one_row "one.csv.*at least 2" "$MBTRACK" ball fit --observations "$ball/one.csv" --out "$ball/x.json"
expect_fail ball_fit_nan "nan.csv:3.*not finite" "$MBTRACK" ball fit --observations "$ball/nan.csv" --out "$ball/x.json"
expect_fail ball_fit_unsorted "unsorted.csv:4.*increase" "$MBTRACK" ball fit --observations "$ball/unsorted.csv" --out "$ball/x.json"
expect_fail ball_fit_missing "nowhere.csv.*cannot open" "$MBTRACK" ball fit --observations "$ball/nowhere.csv" --out "$ball/x.json"
expect_fail ball_fit_camera "unknown camera index 7" "$MBTRACK" ball fit --observations2d "$ball/s/cam0.csv" \
  --cameras "$ball/s/cameras.json" --camera 7 --out "$ball/x.json"
expect_fail ball_fit_both "either --observations" "$MBTRACK" ball fit --observations "$ball/s/observations3d.csv" \
  --observations2d "$ball/s/cam0.csv" --out "$ball/x.json"
expect_fail ball_fit_variant "variant" "$MBTRACK" ball fit --observations "$ball/s/observations3d.csv" \
  --variant sideways --out "$ball/x.json"
expect_fail ball_synth_occlude "occlude.*T0,T1" "$MBTRACK" ball synth --out "$ball/o" --occlude 2,1
expect_fail ball_synth_duration "duration_s" "$MBTRACK" ball synth --out "$ball/o" --duration-s -1
expect_fail ball_eval_missing "nothing.json.*cannot open" "$MBTRACK" ball eval --fit "$ball/nothing.json" \
  --groundtruth "$ball/s/groundtruth.json"
expect_fail ball_detect_folder "cam0.*no such folder" "$MBTRACK" ball detect --images "$ball/none" \
  --cameras "$ball/s/cameras.json" --out "$ball/d"
# Missing required options are named (CLI11's message, or ours for the either/or inputs).
expect_fail ball_fit_no_out "out is required" "$MBTRACK" ball fit --observations "$ball/s/observations3d.csv"
expect_fail ball_fit_no_input "either --observations" "$MBTRACK" ball fit --out "$ball/x.json"
expect_fail ball_fit_no_cameras "needs --cameras" "$MBTRACK" ball fit --observations2d "$ball/s/cam0.csv" \
  --out "$ball/x.json"
expect_fail ball_eval_no_groundtruth "groundtruth is required" "$MBTRACK" ball eval --fit "$ball/fit.json"
expect_fail ball_synth_no_out "out is required" "$MBTRACK" ball synth --seed 1
expect_fail ball_fit_restarts "restarts must be >= 1" "$MBTRACK" ball fit \
  --observations "$ball/s/observations3d.csv" --restarts 0 --out "$ball/x.json"
expect_fail ball_fit_loss "loss must be squared or distance" "$MBTRACK" ball fit \
  --observations "$ball/s/observations3d.csv" --loss cubic --out "$ball/x.json"
