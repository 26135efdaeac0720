# Sourced by tests/cli_test.sh: the render, demo and bench render commands.
data="$(dirname "${BASH_SOURCE[0]}")/../../data/examples"
pose="$data/open_hand_pose.json"
cam="$data/kinect_camera.json"

expect_ok render_example "$MBTRACK" render --pose "$pose" --camera "$cam" --out "$tmp/d.png" --labels "$tmp/l.png"
[ -s "$tmp/d.png" ] && [ -s "$tmp/l.png" ] || { echo "FAIL render_example: no PNGs"; fail=1; }
out="$("$MBTRACK" demo --out "$tmp/demo" --frames 8 2>&1)"
# The demo's error must be a number, and a good one (3.0 mm measured on these 8 frames).
demo_error="$(grep -E '^mean_keypoint_error_mm: ' <<<"$out" | awk '{print $2}')"
if awk -v e="$demo_error" 'BEGIN{exit !(e != "" && e + 0 == e && e < 6)}' && [ -s "$tmp/demo/poses.jsonl" ] &&
   [ -s "$tmp/demo/accuracy.txt" ] && [ -e "$tmp/demo/overlay.mp4" -o -d "$tmp/demo/overlay" ] &&
   [ "$(ls "$tmp/demo/model"/*.png 2>/dev/null | wc -l)" -eq 8 ]; then
  echo "ok   demo"
else
  echo "FAIL demo: $out"; fail=1
fi

out="$("$MBTRACK" bench render --tile 32 --batch 8 --threads 2 --seconds 0.2 2>&1)"
if tail -n 1 <<<"$out" | grep -qE '^hypotheses_per_second: [0-9]+$'; then echo "ok   bench_render_last_line"; else echo "FAIL bench_render_last_line: $out"; fail=1; fi

# Bad input: a clear message and a non-zero exit, never a crash.
echo '{"params": [1, 2, 3]}' >"$tmp/short.json"
expect_fail render_wrong_count "must have 27 numbers" "$MBTRACK" render --pose "$tmp/short.json" --camera "$cam" --out "$tmp/x.png"
# NaN is not JSON; infinity arrives as an out-of-range literal; strings are not numbers.
sed 's/0.174533/NaN/' "$pose" >"$tmp/nan.json"
expect_fail render_nan "invalid JSON" "$MBTRACK" render --pose "$tmp/nan.json" --camera "$cam" --out "$tmp/x.png"
sed 's/\[0, 0, 500/[1e999, 0, 500/' "$pose" >"$tmp/inf.json"
expect_fail render_inf "inf.json: invalid JSON.*overflow" "$MBTRACK" render --pose "$tmp/inf.json" --camera "$cam" --out "$tmp/x.png"
sed 's/\[0, 0, 500/["zero", 0, 500/' "$pose" >"$tmp/str.json"
expect_fail render_string "not a finite number" "$MBTRACK" render --pose "$tmp/str.json" --camera "$cam" --out "$tmp/x.png"
echo '{"params": [' >"$tmp/broken.json"
expect_fail render_invalid_json "invalid JSON" "$MBTRACK" render --pose "$tmp/broken.json" --camera "$cam" --out "$tmp/x.png"
expect_fail render_missing_file "cannot open" "$MBTRACK" render --pose "$tmp/nope.json" --camera "$cam" --out "$tmp/x.png"
echo '{"width": 640, "height": 480, "fx": -1, "fy": 500, "cx": 320, "cy": 240}' >"$tmp/badcam.json"
expect_fail render_bad_camera "fx and fy must be positive" "$MBTRACK" render --pose "$pose" --camera "$tmp/badcam.json" --out "$tmp/x.png"
echo '{"width": 640, "fx": 500, "fy": 500, "cx": 320, "cy": 240}' >"$tmp/nocam.json"
expect_fail render_camera_missing_field "missing \"height\"" "$MBTRACK" render --pose "$pose" --camera "$tmp/nocam.json" --out "$tmp/x.png"
expect_fail render_unwritable "cannot write" "$MBTRACK" render --pose "$pose" --camera "$cam" --out "/nonexistent/dir/x.png"
echo '{"params": [0,0,500,0,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0], "side": "middle"}' >"$tmp/side.json"
expect_fail render_bad_side "side" "$MBTRACK" render --pose "$tmp/side.json" --camera "$cam" --out "$tmp/x.png"
expect_fail bench_tile_zero "tile must be in" "$MBTRACK" bench render --tile 0
expect_fail bench_tile_huge "tile must be in" "$MBTRACK" bench render --tile 100000
expect_fail bench_bad_threads "threads" "$MBTRACK" bench render --threads -3
