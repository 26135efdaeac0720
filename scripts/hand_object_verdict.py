#!/usr/bin/env python3
"""The hand-object verdict, measured: how often a rule calls a wrong fit lost, and a right one.

Wrong fits are made by starting the tracker off the first frame's pose (hand and object moved
together by 40, 80 or 150 mm, two random directions each, plus the true start) with
re-initialization off, and tracking 30 frames. Every frame is labelled by its hand error (mean
over keypoints 2-20): wrong above 30 mm, right below 15 mm, the frames between left out. Each
rule is scored on both: detection (wrong frames it calls lost) and false alarms (right frames
it calls lost). Rules are chosen on the "choose" set and reported on the "report" set.

    build/mbtrack ...   # the build the Python module comes from
    PYTHONPATH=build/python python3 scripts/hand_object_verdict.py --out out/verdict

Writes OUT/frames.tsv (one row per frame: its features and label) and prints the rules' table.
With --compare T1,T2 it instead tracks the same starts with re-initialization on (after 3 lost
frames, the default) under each threshold of the mean skin term, and prints per case the mean
and worst hand error and the frames called lost. With --flipped it tracks, instead of the moved
starts, the true start and the hand turned in place (180 degrees about its own finger axis, palm
and back swapped; and about its palm normal, upside down), and prints per start the frames
still wrong after 30 frames and their features against the right frames'.
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

import mbtrack

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REAL = os.path.join(ROOT, "..", "shared", "realdata", "hand-object")
WRONG_MM, RIGHT_MM = 30.0, 15.0
FRAMES = 30


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def groundtruth(folder):
    with open(os.path.join(folder, "groundtruth.jsonl")) as f:
        return [json.loads(line) for line in f]


def start_params(mbtrack_bin, folder, views, out):
    """The first frame's hand parameters: the record's, else the CLI's fit to its keypoints."""
    first = groundtruth(folder)[0]
    if "params" in first["hands"][0]:
        return first["hands"][0]["params"]
    poses = os.path.join(out, "start.jsonl")
    cmd = [mbtrack_bin, "track", "--input", folder, "--out", poses, "--init", "groundtruth", "--max-frames", "1",
           "--threads", "2"]
    if views:
        cmd += ["--views", ",".join(map(str, views))]
    run(cmd)
    with open(poses) as f:
        return json.loads(f.readline())["hands"][0]["params"]


def quat_mul(a, b):
    """Hamilton product of quaternions (w, x, y, z)."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return [w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2]


# The hand turned in place, in its own frame (+y wrist to middle finger, +z out of the palm).
FLIPS = {"true": None, "palm-back": [0.0, 0.0, 1.0, 0.0], "upside-down": [0.0, 0.0, 0.0, 1.0]}


def track(folder, views, hand, obj, offset_mm, threads, reinit_after=0, lost_skin_term=None, flip=None,
          doubtful_skin_term=None):
    seq = mbtrack.read_multiview(folder, views=views)
    gt = groundtruth(folder)
    tracker = mbtrack.HandObjectTracker(seq.cameras, object=obj["type"], side=gt[0]["hands"][0]["side"],
                                        threads=threads, reinit_after=reinit_after, lost_skin_term=lost_skin_term,
                                        doubtful_skin_term=doubtful_skin_term)
    hand = list(hand)
    for i in range(3):
        hand[i] += offset_mm[i]
    if flip is not None:
        hand[3:7] = quat_mul(hand[3:7], flip)
    world_from_object = np.array(obj["world_from_object"], dtype=float)
    world_from_object[:3, 3] += offset_mm
    tracker.set_pose(hand, world_from_object=world_from_object, size_mm=obj["size_mm"])
    rows = []
    for i in range(min(FRAMES, len(seq))):
        colors, _ = seq[i]
        r = tracker.track(colors)
        truth = np.array(gt[i]["hands"][0]["keypoints_mm"])
        error = float(np.mean(np.linalg.norm(r.keypoints_mm[2:] - truth[2:], axis=1)))
        t = r.terms
        views_n = len(t["skin_per_view"])
        skins = sorted(t["skin_per_view"], reverse=True)
        rows.append({
            "frame": i, "error_mm": error, "lost": r.status == "lost", "views": views_n, "mean_skin": t["skin"] / views_n,
            "max_skin": skins[0], "second_skin": skins[1] if views_n > 1 else skins[0],
            "views_over_half": sum(s > 0.5 for s in skins) / views_n, "mean_edge": t["edge"] / views_n,
        })
    return rows


RULES = [("mean_skin > 0.5 (current)", lambda r: r["mean_skin"] > 0.5)]
RULES += [(f"mean_skin > {t}", lambda r, t=t: r["mean_skin"] > t) for t in (0.2, 0.25, 0.3, 0.4)]
RULES += [(f"max_skin > {t}", lambda r, t=t: r["max_skin"] > t) for t in (0.3, 0.4, 0.5, 0.7)]
RULES += [(f"second_skin > {t}", lambda r, t=t: r["second_skin"] > t) for t in (0.25, 0.3, 0.4, 0.5)]
RULES += [(f"views_over_half >= {t}", lambda r, t=t: r["views_over_half"] >= t) for t in (0.25, 0.5)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "verdict"))
    ap.add_argument("--mbtrack", default=os.path.join(ROOT, "build", "mbtrack"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--compare", help="thresholds of the mean skin term to compare, e.g. 0.5,0.2")
    ap.add_argument("--cases", help="only the cases whose name contains one of these, e.g. synth,-4v")
    ap.add_argument("--flipped", action="store_true", help="starts turned in place instead of moved")
    ap.add_argument("--reinit-after", type=int, default=0, help="with --flipped: re-initialization (0 = off)")
    ap.add_argument("--doubtful", type=float, help="with --flipped: the doubtful threshold of the mean skin term")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    cases = []  # (set, name, folder, views)
    for seed, set_name in ((2, "choose"), (3, "report")):
        for obj in ("cuboid", "ellipsoid", "cylinder"):
            folder = os.path.join(args.out, f"synth-{obj}-seed{seed}")
            if not os.path.exists(os.path.join(folder, "groundtruth.jsonl")):
                run([args.mbtrack, "synth", "--object", obj, "--views", "4", "--frames", str(FRAMES), "--seed",
                     str(seed), "--out", folder])
            cases.append((set_name, f"synth-{obj}-seed{seed}-4v", folder, None))
    for views in ([0, 4], [0, 2, 4, 6], list(range(8))):
        cases.append(("choose", f"real-19-{len(views)}v", os.path.join(REAL, "19"), views))
        cases.append(("report", f"real-21-{len(views)}v", os.path.join(REAL, "21"), views))
    if args.cases:
        cases = [c for c in cases if any(k in c[1] for k in args.cases.split(","))]
    rng = np.random.default_rng(7)
    offsets = [np.zeros(3)]
    for d in (40.0, 80.0, 150.0):
        for _ in range(2):
            u = rng.normal(size=3)
            offsets.append(d * u / np.linalg.norm(u))
    if args.compare:
        compare(args, cases, offsets, [float(t) for t in args.compare.split(",")])
        return
    if args.flipped:
        flipped(args, cases)
        return
    frames = []
    for set_name, name, folder, views in cases:
        hand = start_params(args.mbtrack, folder, views, args.out)
        obj = groundtruth(folder)[0]["objects"][0]
        for k, off in enumerate(offsets):
            rows = track(folder, views, hand, obj, off, args.threads)
            for r in rows:
                r.update({"set": set_name, "case": name, "offset_mm": float(np.linalg.norm(off)), "start": k})
            frames += rows
            worst = max(r["error_mm"] for r in rows)
            print(f"{name} start {k} offset {np.linalg.norm(off):.0f} mm: last {rows[-1]['error_mm']:.1f} mm, "
                  f"worst {worst:.1f} mm", file=sys.stderr)
    keys = list(frames[0].keys())
    with open(os.path.join(args.out, "frames.tsv"), "w") as f:
        f.write("\t".join(keys) + "\n")
        for r in frames:
            f.write("\t".join(str(r[k]) for k in keys) + "\n")
    print("| rule | set | wrong frames | detected | right frames | false alarms |")
    print("|---|---|---|---|---|---|")
    for label, rule in RULES:
        for set_name in ("choose", "report"):
            wrong = [r for r in frames if r["set"] == set_name and r["error_mm"] > WRONG_MM]
            right = [r for r in frames if r["set"] == set_name and r["error_mm"] < RIGHT_MM]
            det = sum(rule(r) for r in wrong)
            fa = sum(rule(r) for r in right)
            pct = lambda a, b: f"{100.0 * a / b:.1f}%" if b else "-"
            print(f"| {label} | {set_name} | {len(wrong)} | {det} ({pct(det, len(wrong))}) | {len(right)} | "
                  f"{fa} ({pct(fa, len(right))}) |")


def flipped(args, cases):
    """Starts turned in place: do they stay wrong, and what do the verdict's features say of them?"""
    print("| set | case | start | last frame's error mm | wrong frames (> 30 mm) | their mean_skin | their mean_edge "
          "| right frames' mean_skin (max) | right frames' mean_edge (max) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for set_name, name, folder, views in cases:
        hand = start_params(args.mbtrack, folder, views, args.out)
        obj = groundtruth(folder)[0]["objects"][0]
        runs = {k: track(folder, views, hand, obj, np.zeros(3), args.threads, flip=q, reinit_after=args.reinit_after,
                         doubtful_skin_term=args.doubtful) for k, q in FLIPS.items()}
        right = [r for rows in runs.values() for r in rows if r["error_mm"] < RIGHT_MM]
        for k, rows in runs.items():
            wrong = [r for r in rows if r["error_mm"] > WRONG_MM]
            rng = lambda xs: f"{min(xs):.3f}-{max(xs):.3f}" if xs else "-"
            print(f"| {set_name} | {name} | {k} | {rows[-1]['error_mm']:.1f} | {len(wrong)} of {len(rows)} | "
                  f"{rng([r['mean_skin'] for r in wrong])} | {rng([r['mean_edge'] for r in wrong])} | "
                  f"{max([r['mean_skin'] for r in right], default=0):.3f} | "
                  f"{max([r['mean_edge'] for r in right], default=0):.3f} |", flush=True)


def compare(args, cases, offsets, thresholds):
    print("| set | case | lost_skin_term | mean hand error mm | worst run's mean | worst frame | frames lost |")
    print("|---|---|---|---|---|---|---|")
    for set_name, name, folder, views in cases:
        hand = start_params(args.mbtrack, folder, views, args.out)
        obj = groundtruth(folder)[0]["objects"][0]
        for t in thresholds:
            runs = [track(folder, views, hand, obj, off, args.threads, reinit_after=3, lost_skin_term=t)
                    for off in offsets]
            errors = [r["error_mm"] for rows in runs for r in rows]
            run_means = [np.mean([r["error_mm"] for r in rows]) for rows in runs]
            lost = sum(r["lost"] for rows in runs for r in rows)
            print(f"| {set_name} | {name} | {t} | {np.mean(errors):.2f} | {max(run_means):.2f} | {max(errors):.1f} | "
                  f"{lost} of {len(errors)} |", flush=True)


if __name__ == "__main__":
    main()
