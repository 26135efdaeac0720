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
# 3 cm observation noise, a short fit: the trajectory within 3 cm of the truth (8 mm measured).
trajectory="$(tail -n 1 <<<"$out" | awk '/^mean_trajectory_error_m:/ {print $2}')"
if ! awk -v e="$trajectory" 'BEGIN{exit !(e != "" && e < 0.03)}' || ! grep -q '^spin_error_rad_s: ' <<<"$out"; then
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
# Noise-free pixels, the scene known: the 3D trajectory from one camera within 1 cm (1 um measured).
out="$("$MBTRACK" ball eval --fit "$ball/fit2d.json" --groundtruth "$ball/s/groundtruth.json" 2>&1)"
trajectory="$(awk '/^mean_trajectory_error_m:/ {print $2}' <<<"$out")"
if awk -v e="$trajectory" 'BEGIN{exit !(e != "" && e < 0.01)}'; then echo "ok   ball_fit_2d_accuracy ($trajectory m)"
else echo "FAIL ball_fit_2d_accuracy: $out"; fail=1; fi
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

# Real layouts (issue 11): SpinDOE-style rows `t;x;y;z` without header, a repeated time merged
# with a warning naming its lines, the table estimated from the bounce, the observable spin.
awk 'BEGIN { g = 9.81; zt = -0.02 + 0.02; z0 = 0.3; vz = 0.5; t0 = -1;
  for (i = 0; i < 60; i++) { t = i / 144; x = 0.1; y = 1.0 - 5 * t;
    # Bounce where z first reaches the contact height (restitution 0.9).
    if (t0 < 0) { z = z0 + vz * t - g * t * t / 2; if (z <= zt) { t0 = t; v0 = -(vz - g * t) * 0.9; z = zt } }
    else { d = t - t0; z = zt + v0 * d - g * d * d / 2 }
    printf "%.4f;%.5f;%.5f;%.5f\n", t, x, y, z; if (i == 5) printf "%.4f;%.5f;%.5f;%.5f\n", t, x, y, z } }' \
  >"$ball/spindoe.csv"
out="$("$MBTRACK" ball fit --observations "$ball/spindoe.csv" --out "$ball/real.json" --threads 1 \
  --generations 120 --population 24 2>&1)"
if [ $? -ne 0 ] || ! grep -qE 'warning: .*spindoe.csv: lines 6 7 repeat the time' <<<"$out" ||
   ! grep -qE '^table_z_m: -0\.0[0-9]+ \(estimated from 1 observed bounce\)' <<<"$out" ||
   ! grep -q '"angular_velocity_observable_rad_s"' "$ball/real.json"; then
  echo "FAIL ball_fit_spindoe: $out"; fail=1
else
  echo "ok   ball_fit_spindoe"
fi
printf '0.0;0;0;0.3\n0.01;0;0.1;0.3\n0.02;0;0.2;0.3\n0.03;0;0.3;0.3\n' >"$ball/few.csv"
printf '0.0;0;0;0.3\n0.01;0;0.1;0.3\n0.005;0;0.2;0.3\n' >"$ball/back.csv"
awk 'BEGIN { for (i = 0; i < 20; i++) { t = i / 144; printf "%.4f;0;%.4f;%.4f\n", t, -5 * t, 0.4 + t - 4.9 * t * t } }' \
  >"$ball/flight.csv"
expect_fail ball_fit_few "few.csv: too few observations" "$MBTRACK" ball fit --observations "$ball/few.csv" --out "$ball/x.json"
expect_fail ball_fit_back "back.csv:3: time must increase" "$MBTRACK" ball fit --observations "$ball/back.csv" --out "$ball/x.json"
expect_fail ball_fit_no_bounce "flight.csv: no bounce found" "$MBTRACK" ball fit --observations "$ball/flight.csv" \
  --table-z-m auto --out "$ball/x.json"
expect_fail ball_fit_format "format must be auto, csv, tt3d or spindoe" "$MBTRACK" ball fit \
  --observations "$ball/flight.csv" --format xyz --out "$ball/x.json"
expect_fail ball_fit_wrong_format "expected the header 'Timestamp,X,Y,Z'" "$MBTRACK" ball fit \
  --observations "$ball/flight.csv" --format tt3d --out "$ball/x.json"
expect_fail ball_fit_table_xy "table-xy-m must be 4" "$MBTRACK" ball fit --observations "$ball/flight.csv" \
  --table-xy-m 1,2 --out "$ball/x.json"
# A real short throw without bounce (once a fit that never ended) ends, when the data are here.
real="$(dirname "$0")/../../shared/realdata/ball/spindoe/136.csv"
if [ -f "$real" ]; then
  expect_ok ball_fit_real_short timeout 60 "$MBTRACK" ball fit --observations "$real" --out "$ball/x.json" --threads 1
else
  echo "skip ball_fit_real_short: $real not present"
fi
# The real-data experiments on a miniature copy of the layout (one file per dataset).
mkdir -p "$ball/realdata/spindoe" "$ball/realdata/tt3d"
cp "$ball/spindoe.csv" "$ball/realdata/spindoe/100.csv"
printf 'traj_file,x_spin,y_spin,z_spin\n100,-150,0,0\n' >"$ball/realdata/spindoe/index.csv"
{ echo 'Timestamp,X,Y,Z'; tr ';' ',' <"$ball/spindoe.csv" | awk -F, '!seen[$1]++ { printf "%s,%s,%s,%.5f\n", $1, $2, $3, $4 + 0.02 }'; } \
  >"$ball/realdata/tt3d/100.csv"
out="$("$MBTRACK" ball experiments --real "$ball/realdata" --out "$ball/realout" --threads 1 2>&1)"
if [ $? -ne 0 ] || [ ! -s "$ball/realout/real.md" ] || [ ! -s "$ball/realout/real_runs.csv" ] ||
   ! grep -q '^| with a bounce (target set) | 1 |' "$ball/realout/real.md" ||
   ! grep -q '^| all with a bounce | 1 |' "$ball/realout/real.md"; then
  echo "FAIL ball_experiments_real: $out"; fail=1
else
  echo "ok   ball_experiments_real"
fi
# Far from one throw: a span of minutes is refused, a long one stops at the time limit.
awk 'BEGIN { for (i = 0; i < 50; i++) printf "%.3f;%g;%g;%g\n", i * 20, sin(i), cos(i), 0.3 + i % 3 * 0.1 }' >"$ball/minutes.csv"
expect_fail ball_fit_span "minutes.csv: the observations span 980 s" "$MBTRACK" ball fit \
  --observations "$ball/minutes.csv" --out "$ball/x.json"
awk 'BEGIN { for (i = 0; i < 400; i++) printf "%.3f;%g;%g;%g\n", i * 0.1, sin(i), cos(i), 0.3 + i % 3 * 0.1 }' >"$ball/long.csv"
out="$("$MBTRACK" ball fit --observations "$ball/long.csv" --out "$ball/x.json" --threads 1 --time-limit-s 0.5 2>&1)"
if [ $? -ne 0 ] || ! grep -q 'stopped at its time limit' <<<"$out" || ! grep -q '"timed_out": true' "$ball/x.json"; then
  echo "FAIL ball_fit_time_limit: $out"; fail=1
else
  echo "ok   ball_fit_time_limit"
fi
