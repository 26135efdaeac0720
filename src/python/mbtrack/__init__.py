"""Model-based 3D hand tracking (mbtrack) from Python.

    seq = mbtrack.read_sequence("seq")
    tracker = mbtrack.HandTracker(seq.camera, seed=1)
    for i in range(len(seq)):
        depth, color = seq[i]
        r = tracker.track(depth, color)
        print(r.status, r.keypoints_mm)

The trackers are the command line's (`mbtrack track --init auto`) with its defaults.
"""
from ._mbtrack import Hand, HandTracker, Sequence, TrackResult, read_sequence, render
from . import ball

__all__ = ["Hand", "HandTracker", "Sequence", "TrackResult", "ball", "read_sequence", "render"]
