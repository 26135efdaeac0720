#!/usr/bin/env bash
# docs/reliability.md's long runs (issue 14): memory and speed over a long session.
#   hand: a 10,000-frame synthetic sequence (`synth --frames 10000`) tracked by `mbtrack track`
#         while its resident memory (VmRSS) and the frames done are sampled every 2 s;
#   ball: 1,000 fits of real table-tennis throws (../shared/realdata/ball, each file with several
#         seeds) in one Python process (mbtrack.ball.fit), VmRSS sampled every 50 fits.
# Writes OUT/hand_rss.tsv, OUT/ball_rss.tsv and their plots; prints the RSS after warm-up and at
# the end, and the time per 1,000 frames / per 100 fits from the first to the last block.
#
#   scripts/long_runs.sh [hand|ball|all] [OUT]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
what="${1:-all}"
out="${2:-$root/out/long_runs}"
mbtrack="${MBTRACK:-$root/build/mbtrack}"
frames="${LONG_RUN_FRAMES:-10000}"
fits="${LONG_RUN_FITS:-1000}"
mkdir -p "$out"
rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status" 2>/dev/null || echo 0; }

hand() {
  [ -f "$out/seq/groundtruth.jsonl" ] && [ "$(wc -l <"$out/seq/groundtruth.jsonl")" = "$frames" ] ||
    "$mbtrack" synth --out "$out/seq" --frames "$frames" --seed 5 --threads 2 >/dev/null
  rm -f "$out/poses.jsonl" "$out"/.poses.tmp-*
  "$mbtrack" track --input "$out/seq" --out "$out/poses.jsonl" --threads 2 >"$out/hand_track.txt" &
  local pid=$! t0 now
  t0=$(date +%s)
  printf "seconds\tframes\trss_mb\n" >"$out/hand_rss.tsv"
  while kill -0 $pid 2>/dev/null; do
    now=$(date +%s)
    # The poses are flushed line by line to the hidden temporary file until the run commits.
    local done_frames
    done_frames=$( (cat "$out"/.poses.tmp-* 2>/dev/null || true) | wc -l)
    local rss
    rss=$(rss_kb $pid)
    [ "$rss" -gt 0 ] &&  # 0: the run ended between the check and the sample
      printf "%d\t%d\t%.1f\n" $((now - t0)) "$done_frames" "$(echo "$rss / 1024" | bc -l)" >>"$out/hand_rss.tsv"
    sleep 2
  done
  wait $pid
  # Tracking time per 1,000-frame block from the records' "ms".
  grep -o '"ms":[0-9.eE+-]*' "$out/poses.jsonl" | cut -d: -f2 |
    awk '{ s[int((NR - 1) / 1000)] += $1 } END { for (b in s) printf "block %d: %.1f s per 1000 frames\n", b, s[b] / 1000 }' |
    sort -k2 -n >"$out/hand_blocks.txt"
  awk -F'\t' 'NR > 1 && $2 >= 500 && !w { w = $3 } NR > 1 { last = $3; if ($3 > m) m = $3 }
    END { printf "hand_rss_after_500_frames_mb: %.1f\nhand_rss_max_mb: %.1f\nhand_rss_end_mb: %.1f\n", w, m, last }' \
    "$out/hand_rss.tsv"
  head -n 1 "$out/hand_blocks.txt" | sed 's/^/hand_first_/'
  tail -n 1 "$out/hand_blocks.txt" | sed 's/^/hand_last_/'
  grep -E '^(frames|lost|frames_per_second):' "$out/hand_track.txt" | sed 's/^/hand_/'
  "$mbtrack" plot --tsv "$out/hand_rss.tsv" --x frames --y rss_mb --out "$out/hand_rss.png" >/dev/null
}

ball() {
  /usr/bin/python3 - "$root/../shared/realdata/ball" "$fits" "$out/ball_rss.tsv" <<'PY'
import glob, os, sys, time
import mbtrack
data, fits, tsv = sys.argv[1], int(sys.argv[2]), sys.argv[3]
files = sorted(f for d in ("spindoe", "tt3d") for f in glob.glob(os.path.join(data, d, "*.csv"))
         if os.path.basename(f) != "index.csv")
throws = [mbtrack.ball.read_observations(f) for f in files]
def rss_mb():
    with open("/proc/self/status") as s:
        return next(int(l.split()[1]) for l in s if l.startswith("VmRSS:")) / 1024
with open(tsv, "w") as out:
    out.write("fits\tseconds\trss_mb\n")
    t0 = block = time.monotonic()
    for k in range(fits):
        times, positions = throws[k % len(throws)]
        mbtrack.ball.fit(times, positions, seed=1 + k // len(throws), threads=2)
        if (k + 1) % 50 == 0:
            now = time.monotonic()
            out.write(f"{k + 1}\t{now - t0:.1f}\t{rss_mb():.1f}\n")
            out.flush()
            block = now
print(f"ball_fits: {fits}\nball_files: {len(files)}\nball_seconds: {time.monotonic() - t0:.1f}")
PY
  awk -F'\t' 'NR == 3 { w = $3 } NR > 1 { last = $3; if ($3 > m) m = $3; s[NR] = $2 }
    END { printf "ball_rss_after_100_fits_mb: %.1f\nball_rss_max_mb: %.1f\nball_rss_end_mb: %.1f\n", w, m, last;
          printf "ball_first_100_fits_s: %.1f\nball_last_100_fits_s: %.1f\n", s[3], s[NR] - s[NR - 2] }' "$out/ball_rss.tsv"
  "$mbtrack" plot --tsv "$out/ball_rss.tsv" --x fits --y rss_mb --out "$out/ball_rss.png" >/dev/null
}

case "$what" in
  hand) hand ;;
  ball) PYTHONPATH="$root/build/python${PYTHONPATH:+:$PYTHONPATH}" ball ;;
  all) hand; PYTHONPATH="$root/build/python${PYTHONPATH:+:$PYTHONPATH}" ball ;;
  *) echo "long_runs: hand, ball or all" >&2; exit 2 ;;
esac
