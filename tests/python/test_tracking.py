"""The Python loop against `mbtrack track`: same keypoints, comparable frame rate."""
import json
import subprocess
import time

import numpy as np
import pytest

import mbtrack


def run_cli(mbtrack_cli, seq, out):
    """`mbtrack track --init auto --seed 1 --threads 2`: its records and frames_per_second."""
    p = subprocess.run([str(mbtrack_cli), "track", "--input", str(seq), "--out", str(out), "--init", "auto",
                        "--seed", "1", "--threads", "2"], check=True, capture_output=True, text=True)
    fps = float(next(l for l in p.stdout.splitlines() if l.startswith("frames_per_second:")).split()[1])
    return [json.loads(l) for l in out.read_text().splitlines()], fps


def run_python(seq_path):
    """The same run as a Python loop; frames per second over the track() calls (as the CLI's
    frames_per_second: skin detection + tracking, not reading)."""
    seq = mbtrack.read_sequence(str(seq_path))
    tracker = mbtrack.HandTracker(seq.camera, seed=1, threads=2)
    results, seconds = [], 0.0
    for i in range(len(seq)):
        depth, color = seq[i]
        t0 = time.perf_counter()
        r = tracker.track(depth, color, frame=seq.first_index + i)
        seconds += time.perf_counter() - t0
        results.append(r)
    return results, len(seq) / seconds


def test_python_loop_matches_cli(mbtrack_cli, synth_sequence, tmp_path):
    cli_records, cli_fps = run_cli(mbtrack_cli, synth_sequence, tmp_path / "poses.jsonl")
    results, py_fps = run_python(synth_sequence)
    if py_fps < 0.9 * cli_fps:  # a shared machine: measure both once more before judging
        cli_records, cli_fps2 = run_cli(mbtrack_cli, synth_sequence, tmp_path / "poses2.jsonl")
        results, py_fps2 = run_python(synth_sequence)
        cli_fps, py_fps = max(cli_fps, cli_fps2), max(py_fps, py_fps2)
    print(f"frames_per_second cli {cli_fps:.1f} python {py_fps:.1f}")
    assert len(results) == len(cli_records)
    tracked = 0
    for r, rec in zip(results, cli_records):
        assert r.frame == rec["frame"]
        assert r.status == rec["status"]
        if "keypoints_mm" in rec:
            tracked += 1
            assert r.keypoints_mm.shape == (21, 3)
            np.testing.assert_allclose(r.keypoints_mm, np.array(rec["keypoints_mm"]), atol=0.01, rtol=0)
            assert r.hands[0].side == rec.get("side", "right")
            np.testing.assert_allclose(r.hands[0].params, rec["params"], atol=1e-9, rtol=0)
        else:
            assert r.keypoints_mm is None
        rec.pop("ms")
        assert json.loads(r.to_json()) == rec  # the same poses.jsonl line, timing aside
    assert tracked >= len(results) - 2
    assert py_fps >= 0.9 * cli_fps, f"python {py_fps:.1f} frames/s, cli {cli_fps:.1f}"


def test_result_arrays_are_views(synth_sequence):
    seq = mbtrack.read_sequence(str(synth_sequence))
    tracker = mbtrack.HandTracker(seq.camera, seed=1, threads=2)
    depth, color = seq[0]
    r = tracker.track(depth, color)
    assert r.keypoints_mm.dtype == np.float64 and not r.keypoints_mm.flags.writeable
    assert r.keypoints_mm.base is not None  # no copy: the result owns the memory
    hand = r.hands[0]
    assert hand.params.shape == (27,) and hand.status == r.status
    assert set(hand.fit) == {"explained", "confirmed", "unexplained_core"}


def test_depth_only_and_float_depth(synth_sequence):
    seq = mbtrack.read_sequence(str(synth_sequence))
    depth, _ = seq[0]
    a = mbtrack.HandTracker(seq.camera, seed=1, threads=2).track(depth)
    b = mbtrack.HandTracker(seq.camera, seed=1, threads=2).track(depth.astype(np.float32))
    assert a.to_json() == b.to_json()
