# Sourced by tests/cli_test.sh: synth sensor presets and the person scene, bench selection.
expect_ok synth_person_kinect1 "$MBTRACK" synth --out "$tmp/person" --scene person --sensor kinect1 --frames 2 --seed 4 --distance-mm 700 --threads 1
for f in camera.json depth/000001.png color/000001.png mask/000001.png label/000001.png groundtruth.jsonl; do
  [ -s "$tmp/person/$f" ] || { echo "FAIL synth_person_kinect1: no $f"; fail=1; }
done
expect_ok synth_person_two_hands "$MBTRACK" synth --out "$tmp/person2" --scene person --hands 2 --frames 1 --threads 1
expect_ok synth_no_hands "$MBTRACK" synth --out "$tmp/nohand" --scene person --no-hands --frames 2 --threads 1
if grep -q '"status":"no_hand"' "$tmp/nohand/groundtruth.jsonl"; then echo "ok   synth_no_hands_groundtruth"; else echo "FAIL synth_no_hands_groundtruth: $(head -c 200 "$tmp/nohand/groundtruth.jsonl")"; fail=1; fi
# The default sensor is the project's recorded one: naming it changes nothing.
"$MBTRACK" synth --out "$tmp/sensor_a" --frames 2 --seed 5 --threads 1 >/dev/null 2>&1
"$MBTRACK" synth --out "$tmp/sensor_b" --frames 2 --seed 5 --threads 1 --sensor default >/dev/null 2>&1
if cmp -s "$tmp/sensor_a/depth/000001.png" "$tmp/sensor_b/depth/000001.png" && cmp -s "$tmp/sensor_a/color/000001.png" "$tmp/sensor_b/color/000001.png"; then
  echo "ok   synth_sensor_default_identical"; else echo "FAIL synth_sensor_default_identical"; fail=1; fi
expect_fail synth_bad_sensor "unknown sensor" "$MBTRACK" synth --out "$tmp/x" --sensor kinect2
expect_fail synth_clean_contradicts_kinect1 "contradicts" "$MBTRACK" synth --out "$tmp/x" --sensor kinect1 --clean
expect_fail synth_bad_scene "wall_desk, none or person" "$MBTRACK" synth --out "$tmp/x" --scene beach
out="$("$MBTRACK" bench selection --scenes 3 --seed 1 2>&1)"
if tail -n 1 <<<"$out" | grep -qE '^selection_correct_pct: [0-9.]+$'; then echo "ok   bench_selection_last_line"; else echo "FAIL bench_selection_last_line: $out"; fail=1; fi
out="$("$MBTRACK" bench selection --scenes 0 --real "$tmp/person" 2>&1)"
if tail -n 1 <<<"$out" | grep -qE '^real_accepted_pct: 100.0$'; then echo "ok   bench_selection_real"; else echo "FAIL bench_selection_real: $out"; fail=1; fi
expect_fail bench_selection_nothing "scenes N > 0 or --real" "$MBTRACK" bench selection --scenes 0
expect_fail bench_selection_bad_box "positive width" "$MBTRACK" bench selection --scenes 1 --init-box 0,0,0,10
