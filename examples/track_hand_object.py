#!/usr/bin/env python3
"""Tracks a hand and the object it holds through a multi-view folder from Python and writes
poses.jsonl like `mbtrack track` on that folder (the same tracker and defaults, so the same poses).

    build/mbtrack synth --object cuboid --views 4 --frames 30 --out ho
    PYTHONPATH=build/python python3 examples/track_hand_object.py ho --out poses.jsonl --threads 2
    PYTHONPATH=build/python python3 examples/track_hand_object.py ../shared/realdata/hand-object/21 \\
        --views 0,2,4,6 --init auto --object cuboid
"""
import argparse
import json
import time

import numpy as np

import mbtrack


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", help="multi-view folder (cameras.json, viewK/color/)")
    ap.add_argument("--out", help="poses.jsonl to write")
    ap.add_argument("--views", help="cameras to use, e.g. 0,3,5 (default: all)")
    ap.add_argument("--object", help="ellipsoid | cuboid | cylinder | none (default: the ground truth's type)")
    ap.add_argument("--init", default="groundtruth", help="groundtruth (the first record) | auto (first frame alone)")
    ap.add_argument("--side", default="right", help="right | left (with --init auto)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=0, help="0 = all cores")
    args = ap.parse_args()

    views = [int(v) for v in args.views.split(",")] if args.views else None
    seq = mbtrack.read_multiview(args.folder, views=views)
    first = None
    if seq.groundtruth_path:
        with open(seq.groundtruth_path) as f:
            first = json.loads(f.readline())
    if args.init == "groundtruth" and first is None:
        raise SystemExit(f"{args.folder}: --init groundtruth needs groundtruth.jsonl")
    obj_type = args.object or (first["objects"][0]["type"] if first and first.get("objects") else "none")
    side = first["hands"][0]["side"] if args.init == "groundtruth" else args.side
    tracker = mbtrack.HandObjectTracker(seq.cameras, object=None if obj_type == "none" else obj_type, side=side,
                                        seed=args.seed, threads=args.threads)
    if args.init == "groundtruth":
        hand = first["hands"][0]
        if "params" not in hand:
            raise SystemExit("the first record has no hand parameters: use `mbtrack track --init groundtruth`, "
                             "which fits them to the keypoints")
        if tracker.object is None:
            tracker.set_pose(hand["params"])
        else:
            obj = first["objects"][0]
            if obj["type"] != obj_type:
                raise SystemExit(f"the ground truth's object is a {obj['type']}; start a {obj_type} with --init auto")
            tracker.set_pose(hand["params"], np.array(obj["world_from_object"]), obj["size_mm"])
    out = open(args.out, "w") if args.out else None
    seconds = 0.0
    for i in range(len(seq)):
        colors, _ = seq[i]
        t0 = time.perf_counter()
        if i == 0 and args.init == "auto":
            r = tracker.initialize(colors, frame=0)
        else:
            r = tracker.track(colors, frame=i)
        seconds += time.perf_counter() - t0
        if out:
            out.write(r.to_json() + "\n")
        if i % 10 == 0:
            where = r.object["world_from_object"][:3, 3] if r.object else None
            print(f"frame {r.frame}: {r.status}, E = {r.objective:.3f}, wrist at {np.round(r.keypoints_mm[0])} mm"
                  + (f", {r.object['type']} at {np.round(where)} mm" if r.object else ""))
    print(f"frames: {len(seq)}\nseconds_per_frame: {seconds / len(seq):.3f}")


if __name__ == "__main__":
    main()
