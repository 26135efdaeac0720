#!/usr/bin/env python3
"""Writes the hand-made part of the seed corpora under fuzz/corpus/ (run once; the files are
committed). The rest of the seeds are copies of the repository's data files (data/)."""
import json, os, shutil, struct, zlib

root = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(root)


def put(target, name, content):
    d = os.path.join(root, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode())


def png(width, height, bit_depth, color_type, rows):
    """A PNG from raw rows (bytes per row, filter byte added here)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    raw = b"".join(b"\0" + r for r in rows)
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


# JSON inputs.
put("json_camera_fuzzer", "kinect.json", open(os.path.join(repo, "data/examples/kinect_camera.json")).read())
put("json_camera_fuzzer", "extrinsics.json", json.dumps({"width": 4, "height": 3, "fx": 4, "fy": 4, "cx": 2, "cy": 1.5, "depth_scale_mm": 0.5,
    "cam_from_world": [1, 0, 0, 10, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}))
pose = open(os.path.join(repo, "data/examples/open_hand_pose.json")).read()
put("json_hand_pose_fuzzer", "open_hand.json", pose)
put("json_hand_pose_fuzzer", "left.json", json.dumps({"side": "left", "params": [0.0] * 27}))
put("json_hand_spec_fuzzer", "spec.json", json.dumps({"scale": 1.1, "palm": {"half_width_mm": 42, "half_thickness_mm": 12},
    "index": {"lengths_mm": [41, 24, 16], "radii_mm": [9, 8, 7], "base_mm": [20, 80, 0], "rest_flexion_deg": 5}}))
put("json_hand_spec_fuzzer", "empty.json", "{}")
bins = 2
put("skin_model_fuzzer", "small.json", json.dumps({"format": "mbtrack_skin_model", "version": 1, "bins": bins, "skin_prior": 0.2,
    "chrominance": "bt601_cbcr_intensity_normalised", "skin": [0.1, 0.2, 0.3, 0.4], "nonskin": [0.4, 0.3, 0.2, 0.1]}))
kp = [[i, 2 * i, 500 + i] for i in range(21)]
put("pose_records_fuzzer", "one_hand.jsonl", "\n".join(json.dumps(r) for r in [
    {"frame": 0, "keypoints_mm": kp, "params": [0.0] * 27, "objective": 0.4, "ms": 3.0, "status": "tracking",
     "fit": {"explained": 0.9, "confirmed": 0.8, "unexplained_core": 0.1}},
    {"frame": 1, "status": "no_hand"},
    {"frame": 2, "keypoints_mm": kp, "status": "lost", "side": "left"}]) + "\n")
put("pose_records_fuzzer", "two_hands.jsonl", json.dumps({"frame": 5, "hands": [
    {"side": "left", "keypoints_mm": kp, "status": "tracking"}, {"side": "right", "keypoints_mm": kp, "params": [0.0] * 27}],
    "objective": 1.0, "status": "reinitialized"}) + "\n")

# PNGs: 16-bit grey depth (4x3, the fuzzers' camera), 8-bit grey, RGB, RGBA; NYU 640x480 RGB.
row16 = b"".join(struct.pack(">H", v) for v in (0, 500, 501, 65535))
put("depth_png_fuzzer", "depth16.png", png(4, 3, 16, 0, [row16] * 3))
put("depth_png_fuzzer", "depth8.png", png(4, 3, 8, 0, [bytes([0, 1, 2, 255])] * 3))
put("depth_png_fuzzer", "depth16_wrong_size.png", png(2, 2, 16, 0, [row16[:4]] * 2))
put("color_png_fuzzer", "rgb.png", png(4, 3, 8, 2, [bytes(range(12))] * 3))
put("color_png_fuzzer", "rgba.png", png(4, 3, 8, 6, [bytes(range(16))] * 3))
put("color_png_fuzzer", "grey.png", png(4, 3, 8, 0, [bytes([0, 128, 200, 255])] * 3))
put("nyu_frame_fuzzer", "nyu.png", png(640, 480, 8, 2, [bytes([0, 3, 200] * 640)] * 480))
put("nyu_frame_fuzzer", "small.png", png(4, 3, 8, 2, [bytes(range(12))] * 3))

# Ball CSVs: first byte picks the reader (0 csv, 1 tt3d, 2 spindoe, 3 detect, 4 2D).
put("ball_csv_fuzzer", "csv", b"\0" + b"t,x,y,z\n0,0,0,0.3\n0.01,0.02,0,0.29\n0.01,0.02,0,0.29\n0.03,0.06,0.01,0.25\n")
put("ball_csv_fuzzer", "tt3d", b"\1" + b"Timestamp,X,Y,Z\n0.0,1.0,0.5,0.2\n0.005,1.01,0.5,0.21\n")
put("ball_csv_fuzzer", "spindoe", b"\2" + b"0.0;1.0;0.5;0.2\n0.005;1.01;0.5;0.21\n0.010;1.02;0.5;0.22\n")
put("ball_csv_fuzzer", "detect", b"\3" + b"Timestamp,X,Y,Z\n0.0,1.0,0.5,0.2\n0.005,1.01,0.5,0.21\n")
put("ball_csv_fuzzer", "csv2d", b"\4" + b"t,u,v\n0,320,240\n0.01,321,239.5\n")

# The PNG decoder's differential target: byte 0 even, a file (its checksums recomputed by the
# target); byte 0 odd, a recipe (width, height, depth index, colour type, interlace, level,
# IDAT chunks, size tweak, then the filtered rows).
for src in ["color_png_fuzzer", "depth_png_fuzzer"]:
    d = os.path.join(root, "corpus", src)
    for name in sorted(os.listdir(d)):
        put("png_decoder_fuzzer", "file_%s_%s" % (src.split("_")[0], name), b"\0" + open(os.path.join(d, name), "rb").read())
for i, (depth, colour) in enumerate([(0, 0), (1, 0), (0, 2), (1, 2), (0, 6), (1, 6), (0, 3), (0, 4), (4, 0)]):
    rows = bytes((j * 37 + i) % 256 if j % 7 else j % 5 for j in range(300))
    put("png_decoder_fuzzer", "recipe_%d" % i, bytes([1, 11 + i, 7 + i, depth, colour, 1, 6, i % 4, 0]) + rows)
