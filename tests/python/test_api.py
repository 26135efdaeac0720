"""The module's surface: sequences, bad arrays, errors as exceptions, render, ball fits."""
import json
import pathlib
import subprocess

import numpy as np
import pytest

import mbtrack

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "data" / "examples"


def test_sequence(synth_sequence):
    seq = mbtrack.read_sequence(str(synth_sequence))
    assert len(seq) == 40 and seq.has_color
    cam = json.loads((synth_sequence / "camera.json").read_text())
    assert seq.camera == cam
    depth, color = seq[0]
    assert depth.dtype == np.uint16 and depth.shape == (cam["height"], cam["width"])
    assert color.dtype == np.uint8 and color.shape == (cam["height"], cam["width"], 3)
    assert (depth > 0).any()
    assert np.array_equal(seq[-40][0], depth)
    with pytest.raises(IndexError):
        seq[40]


def test_missing_sequence_names_the_folder(tmp_path):
    with pytest.raises(RuntimeError, match="nothing_here"):
        mbtrack.read_sequence(str(tmp_path / "nothing_here"))
    with pytest.raises(ValueError, match="format"):
        mbtrack.read_sequence(str(tmp_path), format="avi")


@pytest.fixture(scope="module")
def tracker_and_frame(synth_sequence):
    seq = mbtrack.read_sequence(str(synth_sequence))
    depth, color = seq[0]
    return mbtrack.HandTracker(seq.camera, threads=2), depth, color


@pytest.mark.parametrize("bad, error, match", [
    (lambda d: d.astype(np.int32), TypeError, "uint16 or float32"),
    (lambda d: d.astype(np.float64), TypeError, "uint16 or float32"),
    (lambda d: d.tolist(), TypeError, "numpy array"),
    (lambda d: d[..., None], ValueError, r"shape \(H, W\)"),
    (lambda d: np.asfortranarray(d), ValueError, "C-contiguous"),
    (lambda d: d[:, ::2], ValueError, "C-contiguous"),
    (lambda d: np.ascontiguousarray(d[:, ::2]), ValueError, "size|camera|match"),
])
def test_bad_depth(tracker_and_frame, bad, error, match):
    tracker, depth, _ = tracker_and_frame
    with pytest.raises(error, match=match):
        tracker.track(bad(depth))


@pytest.mark.parametrize("bad, error, match", [
    (lambda c: c.astype(np.float32), TypeError, "uint8"),
    (lambda c: c[..., :2].copy(), ValueError, r"\(H, W, 3\)"),
    (lambda c: c[..., ::-1], ValueError, "C-contiguous"),  # a BGR view
    (lambda c: c[:, :, 0].copy(), ValueError, r"\(H, W, 3\)"),
    (lambda c: np.ascontiguousarray(c[::2]), ValueError, "colour image"),
])
def test_bad_color(tracker_and_frame, bad, error, match):
    tracker, depth, color = tracker_and_frame
    with pytest.raises(error, match=match):
        tracker.track(depth, bad(color))


def test_bad_options_give_the_cli_messages(synth_sequence):
    cam = mbtrack.read_sequence(str(synth_sequence)).camera
    with pytest.raises(ValueError, match="--hands must be 1 or 2"):
        mbtrack.HandTracker(cam, hands=3)
    with pytest.raises(ValueError, match="--side must be right, left or auto"):
        mbtrack.HandTracker(cam, side="up")
    with pytest.raises(ValueError, match="camera: .*fx"):
        mbtrack.HandTracker({k: v for k, v in cam.items() if k != "fx"})
    with pytest.raises(TypeError):
        mbtrack.HandTracker(42)
    with pytest.raises(ValueError, match="27"):
        mbtrack.HandTracker(cam).set_pose([0.0] * 26)


def test_two_hands_tracker(synth_sequence):
    seq = mbtrack.read_sequence(str(synth_sequence))
    tracker = mbtrack.HandTracker(seq.camera, hands=2, threads=2)
    depth, color = seq[0]
    r = tracker.track(depth, color)
    assert tracker.hands == 2 and r.status in {"reinitialized", "tracking", "lost", "no_hand"}
    for h in r.hands:
        assert h.side in {"left", "right"} and h.keypoints_mm.shape == (21, 3)


def test_render_matches_the_cli(mbtrack_cli, tmp_path):
    pose = json.loads((EXAMPLES / "open_hand_pose.json").read_text())
    camera = str(EXAMPLES / "kinect_camera.json")
    depth, labels = mbtrack.render(pose["params"], camera, side=pose.get("side", "right"))
    assert depth.dtype == np.float32 and labels.dtype == np.uint8 and depth.shape == labels.shape
    p = subprocess.run([str(mbtrack_cli), "render", "--pose", str(EXAMPLES / "open_hand_pose.json"),
                        "--camera", camera, "--out", str(tmp_path / "d.png")],
                       check=True, capture_output=True, text=True)
    assert f"rendered {int((labels > 0).sum())} hand pixels" in p.stdout
    assert ((depth > 0) == (labels > 0)).all()
    with pytest.raises(ValueError, match="27"):
        mbtrack.render(pose["params"][:26], camera)
    with pytest.raises(ValueError, match="side"):
        mbtrack.render(pose["params"], camera, side="middle")


def test_ball_fit_matches_the_cli(mbtrack_cli, tmp_path):
    subprocess.run([str(mbtrack_cli), "ball", "synth", "--out", str(tmp_path), "--seed", "1"],
                   check=True, capture_output=True)
    obs = tmp_path / "observations3d.csv"
    subprocess.run([str(mbtrack_cli), "ball", "fit", "--observations", str(obs), "--out",
                    str(tmp_path / "fit.json"), "--threads", "2"], check=True, capture_output=True)
    cli = json.loads((tmp_path / "fit.json").read_text())
    t, xyz = mbtrack.ball.read_observations(str(obs))
    assert xyz.shape == (len(t), 3)
    fit = mbtrack.ball.fit(t, xyz, threads=2)
    for key in ["position_m", "velocity_m_s", "angular_velocity_rad_s", "restitution", "friction",
                "magnus_per_mass"]:
        np.testing.assert_allclose(fit[key], cli[key], rtol=1e-9, atol=1e-12)
    assert fit["fit"]["mean_observation_error"] == pytest.approx(cli["fit"]["mean_observation_error"])
    with pytest.raises(ValueError, match="too few observations"):
        mbtrack.ball.fit(t[:3], xyz[:3])
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        mbtrack.ball.fit(t, xyz[:, :2])
