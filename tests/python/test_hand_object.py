"""The multi-view hand-object tracker from Python against `mbtrack track` on the same folder."""
import json
import subprocess

import numpy as np
import pytest

import mbtrack


@pytest.fixture(scope="module")
def multiview(mbtrack_cli, tmp_path_factory):
    """A 6-frame synthetic hand-object folder: a cuboid, 2 views (`mbtrack synth --object cuboid`)."""
    out = tmp_path_factory.mktemp("ho") / "ho"
    subprocess.run([str(mbtrack_cli), "synth", "--object", "cuboid", "--views", "2", "--frames", "6", "--seed", "3",
                    "--out", str(out)], check=True, capture_output=True)
    return out


def ground_truth(seq):
    with open(seq.groundtruth_path) as f:
        return [json.loads(line) for line in f]


def test_multiview_sequence(multiview):
    seq = mbtrack.read_multiview(str(multiview))
    assert len(seq) == 6 and seq.names == ["view0", "view1"] and seq.views == [0, 1]
    assert seq.has_depth  # synth writes depth too; the tracker's default cues are colour only
    colors, depths = seq[-1]
    assert len(colors) == 2 and len(depths) == 2
    cam = seq.cameras[1]
    assert colors[1].shape == (cam["height"], cam["width"], 3) and colors[1].dtype == np.uint8
    assert depths[1].shape == (cam["height"], cam["width"]) and depths[1].dtype == np.uint16
    assert 0 < np.count_nonzero(depths[1]) < depths[1].size
    assert len(cam["cam_from_world"]) == 4
    one = mbtrack.read_multiview(str(multiview), views=[1])
    assert one.names == ["view1"] and len(one[0][0]) == 1
    with pytest.raises(RuntimeError, match="nothing: no such multi-view folder"):
        mbtrack.read_multiview(str(multiview / "nothing"))
    with pytest.raises(RuntimeError, match="view 5 out of range"):
        mbtrack.read_multiview(str(multiview), views=[5])
    with pytest.raises(IndexError):
        seq[6]


def test_python_loop_matches_cli(mbtrack_cli, multiview, tmp_path):
    out = tmp_path / "poses.jsonl"
    subprocess.run([str(mbtrack_cli), "track", "--input", str(multiview), "--out", str(out), "--init", "groundtruth",
                    "--threads", "2"], check=True, capture_output=True)
    cli = [json.loads(line) for line in out.read_text().splitlines()]

    seq = mbtrack.read_multiview(str(multiview))
    first = ground_truth(seq)[0]
    hand, obj = first["hands"][0], first["objects"][0]
    tracker = mbtrack.HandObjectTracker(seq.cameras, object=obj["type"], side=hand["side"], threads=2)
    assert tracker.num_params == 27 + 7 + 3 and tracker.object == "cuboid"
    tracker.set_pose(hand["params"], np.array(obj["world_from_object"]), obj["size_mm"])
    assert len(cli) == len(seq)
    for i, rec in enumerate(cli):
        r = tracker.track(seq[i][0], frame=i)
        assert r.frame == rec["frame"] and r.status == rec["status"]
        np.testing.assert_allclose(r.keypoints_mm, rec["hands"][0]["keypoints_mm"], atol=0.01, rtol=0)
        np.testing.assert_allclose(r.object["world_from_object"], rec["objects"][0]["world_from_object"], atol=1e-6)
        assert r.object["type"] == "cuboid" and r.params.shape == (37,)
        assert r.terms["total"] == pytest.approx(r.objective)
        per_view = r.terms["skin_per_view"]
        assert len(per_view) == len(seq.cameras) and all(0 <= s <= 1 for s in per_view)
        assert sum(per_view) == pytest.approx(r.terms["skin"])
        rec.pop("ms")
        assert json.loads(r.to_json()) == rec  # the same poses.jsonl line, timing aside
    truth = np.array(ground_truth(seq)[-1]["hands"][0]["keypoints_mm"])
    assert np.linalg.norm(r.keypoints_mm - truth, axis=1).mean() < 10  # still on the hand


def test_search_budget_matches_cli(mbtrack_cli, multiview, tmp_path):
    out = tmp_path / "small.jsonl"
    subprocess.run([str(mbtrack_cli), "track", "--input", str(multiview), "--out", str(out), "--init", "groundtruth",
                    "--particles", "24", "--generations", "12", "--max-frames", "3", "--threads", "1"],
                   check=True, capture_output=True)
    cli = [json.loads(line) for line in out.read_text().splitlines()]
    seq = mbtrack.read_multiview(str(multiview))
    first = ground_truth(seq)[0]
    hand, obj = first["hands"][0], first["objects"][0]
    tracker = mbtrack.HandObjectTracker(seq.cameras, object=obj["type"], side=hand["side"], threads=1,
                                        particles=24, generations=12)
    tracker.set_pose(hand["params"], np.array(obj["world_from_object"]), obj["size_mm"])
    assert len(cli) == 3
    for i, rec in enumerate(cli):
        rec.pop("ms")
        assert json.loads(tracker.track(seq[i][0], frame=i).to_json()) == rec
    with pytest.raises(ValueError, match="particles"):
        mbtrack.HandObjectTracker(seq.cameras, particles=1)
    with pytest.raises(ValueError, match="generations"):
        mbtrack.HandObjectTracker(seq.cameras, generations=0)


def test_bad_input_gives_clear_errors(multiview):
    seq = mbtrack.read_multiview(str(multiview))
    colors, _ = seq[0]
    tracker = mbtrack.HandObjectTracker(str(multiview / "cameras.json"), object=None, threads=1)
    assert tracker.object is None and tracker.num_params == 27
    blank = [np.zeros_like(c) for c in colors]
    none = tracker.track(blank)  # no pose yet: the automatic start, which finds no hand
    assert none.status == "no_hand" and none.keypoints_mm is None and len(none.params) == 0
    with pytest.raises(RuntimeError, match="fewer than two views"):
        tracker.initialize(blank)
    with pytest.raises(ValueError, match="hand_params"):
        tracker.set_pose([0.0] * 5)
    with pytest.raises(ValueError, match="no object"):
        tracker.set_pose([0.0] * 27, np.eye(4), [10, 10, 10])
    with pytest.raises(ValueError, match="object"):
        mbtrack.HandObjectTracker(seq.cameras, object="teapot")
    with pytest.raises(ValueError, match="side"):
        mbtrack.HandObjectTracker(seq.cameras, side="middle")
    cube = mbtrack.HandObjectTracker(seq.cameras, object="cuboid", threads=1)
    with pytest.raises(ValueError, match="world_from_object"):
        cube.set_pose(ground_truth(seq)[0]["hands"][0]["params"], np.eye(3), [10, 10, 10])
    with pytest.raises(ValueError, match="size_mm"):
        cube.set_pose(ground_truth(seq)[0]["hands"][0]["params"], np.eye(4), [10, 10])
    cube.set_pose(ground_truth(seq)[0]["hands"][0]["params"], np.eye(4), [10, 10, 10])
    with pytest.raises(ValueError):
        cube.track(colors[:1])  # one image for two cameras
    with pytest.raises(ValueError):
        cube.track([colors[0][:100], colors[1]])  # wrong size
