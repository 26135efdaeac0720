# Sourced by tests/cli_test.sh: cameras and recordings through OpenNI2 (`track --input openni:`,
# `--input FILE.oni`, `mbtrack record`). Without a camera: the errors, and OpenNI2's DummyDevice
# (openni:Dummy) and recordings of it (MBTRACK_MAKE_DUMMY_ONI, tests/tools/make_dummy_oni.cc)
# end to end. CMake sets MBTRACK_OPENNI2=1 when mbtrack was built with OpenNI2, else 0: then
# every camera input must say so.
oni="$tmp/openni"
mkdir -p "$oni"

# expect_error_line NAME PATTERN CMD...: CMD must exit with 1 and print exactly one line, PATTERN.
expect_error_line() {
  local name="$1" pattern="$2"; shift 2
  local out rc
  out="$("$@" 2>&1)"; rc=$?
  if [ $rc -ne 1 ] || [ "$(wc -l <<<"$out")" -ne 1 ] || ! grep -qE "$pattern" <<<"$out"; then
    echo "FAIL $name: rc=$rc, wanted one line /$pattern/, got: $out"; fail=1
  else
    echo "ok   $name"
  fi
}

expect_error_line openni_unknown_scheme '^mbtrack: error: foo:bar: unknown input scheme "foo:"' \
  "$MBTRACK" track --input foo:bar --out "$oni/p.jsonl"
expect_error_line record_unknown_scheme 'unknown input scheme "foo:"' \
  "$MBTRACK" record --input foo:bar --out "$oni/r"
expect_error_line record_folder_input 'record reads a camera' \
  "$MBTRACK" record --input "$oni" --out "$oni/r"
expect_error_line openni_format_nyu '^mbtrack: error: openni: --format applies to sequence folders' \
  "$MBTRACK" track --input openni: --format nyu --out "$oni/p.jsonl"

if [ "${MBTRACK_OPENNI2:-1}" = 0 ]; then
  built_without='mbtrack was built without OpenNI2 \(install libopenni2-dev and rebuild\)$'
  expect_error_line openni_not_built "^mbtrack: error: openni: $built_without" \
    "$MBTRACK" track --input openni: --out "$oni/p.jsonl"
  expect_error_line openni_file_not_built "^mbtrack: error: $oni/missing.oni: $built_without" \
    "$MBTRACK" track --input "$oni/missing.oni" --out "$oni/p.jsonl"
  expect_error_line record_not_built "^mbtrack: error: openni: $built_without" \
    "$MBTRACK" record --input openni: --out "$oni/r"
else
  # No camera here (CI, this project's machines): the first device is missing.
  expect_error_line openni_no_device '^mbtrack: error: openni: no device found \(is the camera plugged in\?\)$' \
    "$MBTRACK" track --input openni: --out "$oni/p.jsonl"
  expect_error_line record_no_device 'openni: no device found' \
    "$MBTRACK" record --input openni: --out "$oni/r"
  expect_error_line openni_bad_uri "^mbtrack: error: openni:no-such-device: cannot open: .*no-such-device" \
    "$MBTRACK" track --input openni:no-such-device --out "$oni/p.jsonl"
  expect_error_line openni_missing_file "^mbtrack: error: $oni/missing.oni: no such file$" \
    "$MBTRACK" track --input "$oni/missing.oni" --out "$oni/p.jsonl"
  printf 'not a recording' >"$oni/garbage.oni"
  expect_error_line openni_bad_file "^mbtrack: error: $oni/garbage.oni: cannot open: " \
    "$MBTRACK" track --input "$oni/garbage.oni" --out "$oni/p.jsonl"
  [ -e "$oni/p.jsonl" ] && { echo "FAIL openni_errors_write_no_poses"; fail=1; }

  # The DummyDevice live: --max-frames bounds the run.
  expect_ok openni_dummy_track "$MBTRACK" track --input openni:Dummy --out "$oni/live.jsonl" --max-frames 3 --threads 2
  [ "$(wc -l <"$oni/live.jsonl")" -eq 3 ] || { echo "FAIL openni_dummy_track: pose lines"; fail=1; }
  # Ctrl-C ends a live run cleanly, the poses so far committed.
  "$MBTRACK" track --input openni:Dummy --out "$oni/interrupted.jsonl" --threads 2 >"$oni/interrupted.out" 2>&1 &
  pid=$!
  # Interrupted once frames flow (poses go to a temporary file until the run ends), not after a
  # fixed sleep, which a loaded machine may spend starting up.
  for _ in $(seq 600); do [ -n "$(find "$oni" -maxdepth 1 -name '.interrupted.tmp-*' -size +0c)" ] && break; sleep 0.05; done
  kill -INT $pid
  wait $pid; rc=$?
  if [ $rc -eq 0 ] && [ -s "$oni/interrupted.jsonl" ] && grep -qE '^frames: [1-9][0-9]*$' "$oni/interrupted.out"; then
    echo "ok   openni_dummy_interrupt ($(wc -l <"$oni/interrupted.jsonl") frames)"
  else
    echo "FAIL openni_dummy_interrupt: rc=$rc, $(cat "$oni/interrupted.out")"; fail=1
  fi

  # record -> track: the folder tracks like any sequence.
  out="$("$MBTRACK" record --input openni:Dummy --out "$oni/rec" --frames 5 2>&1)"
  if grep -qE '^frames: 5$' <<<"$out" && grep -qE "^sequence: $oni/rec$" <<<"$out" &&
     grep -q '^intrinsics: nominal$' <<<"$out" && [ -s "$oni/rec/recording.json" ]; then
    echo "ok   record_dummy"; else echo "FAIL record_dummy: $out"; fail=1; fi
  expect_ok record_dummy_track "$MBTRACK" track --input "$oni/rec" --out "$oni/rec.jsonl" --threads 2
  [ "$(wc -l <"$oni/rec.jsonl")" -eq 5 ] || { echo "FAIL record_dummy_track: pose lines"; fail=1; }
  expect_error_line record_used_folder 'exists and is not an empty folder' \
    "$MBTRACK" record --input openni:Dummy --out "$oni/rec" --frames 5

  # A recording: tracked directly, and recorded into a folder that gives the same frames.
  if "$MBTRACK_MAKE_DUMMY_ONI" "$oni/dummy.oni" 10; then
    out="$("$MBTRACK" track --input "$oni/dummy.oni" --out "$oni/oni.jsonl" --threads 2 2>&1)"
    frames="$(grep -E '^frames: ' <<<"$out" | awk '{print $2}')"
    if [ -n "$frames" ] && [ "$frames" -ge 5 ] && [ "$(wc -l <"$oni/oni.jsonl")" -eq "$frames" ]; then
      echo "ok   openni_file_track ($frames frames)"; else echo "FAIL openni_file_track: $out"; fail=1; fi
    out="$("$MBTRACK" record --input "$oni/dummy.oni" --out "$oni/from_oni" 2>&1)"
    if grep -qE "^frames: $frames$" <<<"$out" && grep -q '^intrinsics: device$' <<<"$out"; then
      echo "ok   record_file"; else echo "FAIL record_file ($frames frames tracked): $out"; fail=1; fi
    expect_ok record_file_track "$MBTRACK" track --input "$oni/from_oni" --out "$oni/from_oni.jsonl" --threads 2
  else
    echo "FAIL make_dummy_oni"; fail=1
  fi
fi
