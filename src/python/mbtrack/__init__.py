"""Model-based 3D hand tracking (mbtrack) from Python.

    seq = mbtrack.read_sequence("seq")
    tracker = mbtrack.HandTracker(seq.camera, seed=1)
    for i in range(len(seq)):
        depth, color = seq[i]
        r = tracker.track(depth, color)
        print(r.status, r.keypoints_mm)

The trackers are the command line's (`mbtrack track --init auto`) with its defaults. A hand
and the object it holds, seen by several calibrated cameras (attachment A):

    seq = mbtrack.read_multiview("ho")
    tracker = mbtrack.HandObjectTracker(seq.cameras, object="cuboid", threads=2)
    colors, depths = seq[0]
    r = tracker.initialize(colors)          # or tracker.set_pose(...) from a known start
    for i in range(1, len(seq)):
        r = tracker.track(seq[i][0])
        print(r.status, r.keypoints_mm, r.object["world_from_object"])
"""
from ._mbtrack import (Hand, HandObjectResult, HandObjectTracker, HandTracker, MultiViewSequence, Sequence,
                       TrackResult, read_multiview, read_sequence, render)
from . import ball

__all__ = ["Hand", "HandObjectResult", "HandObjectTracker", "HandTracker", "MultiViewSequence", "Sequence",
           "TrackResult", "ball", "read_multiview", "read_sequence", "render"]
