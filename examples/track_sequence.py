#!/usr/bin/env python3
"""Tracks a hand through a sequence folder from Python and writes poses.jsonl like
`mbtrack track --init auto` (the same trackers and defaults, so the same poses).

    build/mbtrack synth --out seq --frames 100 --seed 1
    PYTHONPATH=build/python python3 examples/track_sequence.py seq --out poses.jsonl --threads 2
"""
import argparse
import time

import mbtrack


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sequence", help="sequence folder (mbtrack synth output or your own)")
    ap.add_argument("--out", help="poses.jsonl to write")
    ap.add_argument("--hands", type=int, default=1)
    ap.add_argument("--side", default="right", help="right | left | auto")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=0, help="0 = all cores")
    args = ap.parse_args()

    seq = mbtrack.read_sequence(args.sequence)
    tracker = mbtrack.HandTracker(seq.camera, hands=args.hands, side=args.side, seed=args.seed,
                                  threads=args.threads)
    out = open(args.out, "w") if args.out else None
    seconds = 0.0
    for i in range(len(seq)):
        depth, color = seq[i]
        t0 = time.perf_counter()
        r = tracker.track(depth, color, frame=seq.first_index + i)
        seconds += time.perf_counter() - t0
        if out:
            out.write(r.to_json() + "\n")
        if r.keypoints_mm is not None and i % 10 == 0:
            tip = r.keypoints_mm[12]  # middle fingertip (the 21-point order)
            print(f"frame {r.frame}: {r.status}, E = {r.objective:.2f}, middle tip at "
                  f"({tip[0]:.0f}, {tip[1]:.0f}, {tip[2]:.0f}) mm")
    print(f"frames: {len(seq)}\nframes_per_second: {len(seq) / seconds:.1f}")


if __name__ == "__main__":
    main()
