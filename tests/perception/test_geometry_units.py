"""Perception geometry on synthetic clouds (runs everywhere): PCD reading, RANSAC planes and their
tracking, Euclidean clusters, PCA/ICP poses, height-map unknown objects, surfaces, handles, memory,
describe relations, and the ``homebot perceive`` command."""

from __future__ import annotations

import json
import math
import struct

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skills.perception.cluster import cluster_sizes, euclidean_clusters, knn_clusters
from skills.perception.furniture import find_handles, surfaces
from skills.perception.memory import ObjectMemory
from skills.perception.models import ObjectPose
from skills.perception.pcd import lzf_decompress, read_pcd
from skills.perception.planes import PlaneTracker, ransac_plane, segment_planes
from skills.perception.pose import fold_yaw, horizontal_yaw, icp, pca, yaw_error
from skills.perception.skills import related, superlative
from skills.perception.unknown import unknown_objects

RNG = np.random.default_rng(7)


def _plane(n: int, z: float = 0.0, half: float = 0.5, noise: float = 0.002, xy=(0.0, 0.0)) -> np.ndarray:
    return np.column_stack([RNG.uniform(-half, half, n) + xy[0], RNG.uniform(-half, half, n) + xy[1], z + RNG.normal(0, noise, n)])


def _blob(n: int, centre, size=0.03) -> np.ndarray:
    return RNG.uniform(-size, size, (n, 3)) + np.asarray(centre)


# ------------------------------------------------------------------------------------ PCD
def _lzf_literals(data: bytes) -> bytes:
    """A valid LZF stream of literal runs only (what a trivial encoder writes)."""
    out = bytearray()
    for i in range(0, len(data), 32):
        chunk = data[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def test_lzf_back_reference_and_overlap():
    # "abc" literal, then a back reference of length 6 at offset 3 (overlapping copy) -> "abcabcabc"
    stream = bytes([2]) + b"abc" + bytes([(4 << 5) | 0, 2])
    assert lzf_decompress(stream, 9) == b"abcabcabc"


@pytest.mark.parametrize("kind", ["ascii", "binary", "binary_compressed"])
def test_pcd_round_trip(tmp_path, kind):
    pts = RNG.normal(size=(50, 3)).astype(np.float32)
    pts[3] = np.nan
    label = np.arange(50, dtype=np.uint32)
    head = (f"# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
            f"WIDTH 10\nHEIGHT 5\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 50\nDATA {kind}\n").encode()
    if kind == "ascii":
        body = "\n".join(f"{x} {y} {z} {lab}" for (x, y, z), lab in zip(pts.tolist(), label.tolist())).encode() + b"\n"
    elif kind == "binary":
        rec = np.zeros(50, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("label", "<u4")])
        rec["x"], rec["y"], rec["z"], rec["label"] = pts[:, 0], pts[:, 1], pts[:, 2], label
        body = rec.tobytes()
    else:
        raw = pts[:, 0].tobytes() + pts[:, 1].tobytes() + pts[:, 2].tobytes() + label.tobytes()
        comp = _lzf_literals(raw)
        body = struct.pack("<II", len(comp), len(raw)) + comp
    f = tmp_path / f"c_{kind}.pcd"
    f.write_bytes(head + body)
    c = read_pcd(f)
    assert (c.width, c.height, c.data) == (10, 5, kind)
    assert c.xyz().shape == (49, 3)
    np.testing.assert_allclose(c.xyz(finite_only=False)[[0, 10, 49]], pts[[0, 10, 49]], rtol=1e-6)
    assert c.fields["label"].tolist() == label.tolist()


def test_pcd_errors_name_the_file(tmp_path):
    from engine.errors import HomebotError

    f = tmp_path / "bad.pcd"
    f.write_bytes(b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n")
    with pytest.raises(HomebotError, match="bad.pcd.*1 data lines"):
        read_pcd(f)


# ------------------------------------------------------------------------------------ planes
def test_ransac_plane_recovers_a_tilted_plane_among_outliers():
    n = np.array([0.1, 0.8, 0.59])
    n /= np.linalg.norm(n)
    base = _plane(5000, noise=0.003)
    R = np.linalg.qr(np.column_stack([np.cross(n, [1, 0, 0]), np.cross(n, np.cross(n, [1, 0, 0])), n]))[0]
    pts = np.vstack([base @ R.T + n * 1.2, RNG.uniform(-1, 1, (2000, 3))])
    fit = ransac_plane(pts, 0.01, 300, rng=1)
    assert fit is not None
    assert math.degrees(math.acos(min(1.0, abs(float(fit.normal @ n))))) < 0.5
    assert abs(abs(fit.d) - 1.2) < 0.005
    assert 4900 <= fit.count <= 5100


def test_segment_planes_extracts_two_planes_biggest_first():
    pts = np.vstack([_plane(6000, 0.0), _plane(3000, 0.7, half=0.3), _blob(500, (0.0, 0.0, 0.85))])
    planes, left = segment_planes(pts, 0.01, 300, remaining=0.05, max_planes=2, rng=0)
    assert [round(-p.d / p.normal[2], 2) for p in planes] == [0.0, 0.7]
    assert abs(planes[0].count - 6000) < 100 and abs(planes[1].count - 3000) < 60
    assert left.sum() == pytest.approx(500, abs=60)


def test_plane_tracker_keeps_one_track_across_frames_and_refines_it():
    tr = PlaneTracker(min_inliers=300)
    for k in range(3):
        frame = np.vstack([_plane(4000, 0.75, half=0.4, xy=(1.0 + 0.05 * k, 0.0)), _blob(300, (1.0, 0.0, 0.85))])
        owner = tr.update(frame, stamp=float(k))
        assert (owner[:4000] == tr.tracks[0].track_id).mean() > 0.97
    hz = [t for t in tr.tracks if t.kind == "horizontal"]
    assert len(hz) == 1 and hz[0].frames == 3
    assert abs(-hz[0].d / hz[0].normal[2] - 0.75) < 0.002


def test_plane_tracker_ignores_small_faces():
    tr = PlaneTracker(min_inliers=100)
    tr.update(_plane(2000, 0.9, half=0.1))  # a 20 x 20 cm box top: an object, not a surface of the room
    assert tr.tracks == []


# ------------------------------------------------------------------------------------ clusters
def test_euclidean_clusters_sizes_order_and_limits():
    pts = np.vstack([_blob(400, (0, 0, 0)), _blob(200, (1, 0, 0)), _blob(50, (0, 1, 0)), _blob(900, (2, 2, 0), 0.05)])
    lab = euclidean_clusters(pts, 0.02, 100, 800)
    assert cluster_sizes(lab) == [400, 200]  # 50 is too small, 900 too big: dropped as in PCL
    assert (lab[:400] == 0).all() and (lab[400:600] == 1).all() and (lab[600:] == -1).all()


def test_knn_clusters_agree_with_euclidean_on_dense_crops():
    g = np.stack(np.meshgrid(np.arange(0, 0.1, 0.002), np.arange(0, 0.1, 0.002)), -1).reshape(-1, 2)
    a = np.column_stack([g, np.zeros(len(g))])  # two 10 cm patches 3 cm apart, 2 mm sampling
    pts = np.vstack([a, a + [0.13, 0, 0]])
    assert cluster_sizes(knn_clusters(pts, 0.01, 8, 20)) == cluster_sizes(euclidean_clusters(pts, 0.01, 20, None)) == [2500, 2500]


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 10_000))
def test_clusters_do_not_depend_on_point_order(seed):
    rng = np.random.default_rng(seed)
    pts = np.vstack([rng.uniform(-0.03, 0.03, (60, 3)) + c for c in ((0, 0, 0), (0.3, 0, 0), (0, 0.3, 0.1))])
    perm = rng.permutation(len(pts))
    a = euclidean_clusters(pts, 0.02, 5, None)
    b = euclidean_clusters(pts[perm], 0.02, 5, None)
    assert sorted(cluster_sizes(a)) == sorted(cluster_sizes(b))
    # same partition: points together in one labelling are together in the other
    inv = np.argsort(perm)
    bb = b[inv]
    for k in range(a.max() + 1):
        assert len(set(bb[a == k].tolist())) == 1


# ------------------------------------------------------------------------------------ poses
def test_pca_axes_and_horizontal_yaw_of_an_elongated_box():
    yaw = math.radians(35)
    local = RNG.uniform([-0.1, -0.02, 0], [0.1, 0.02, 0.03], (3000, 3))
    R = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
    pts = local @ R.T + [1, 2, 0.7]
    p = pca(pts)
    assert abs(abs(p.axes[0] @ R[:, 0]) - 1) < 1e-3
    assert p.extent[0] == pytest.approx(0.2, abs=0.005)
    y, elong = horizontal_yaw(pts)
    assert yaw_error(y, yaw) < math.radians(0.5) and elong > 3
    assert yaw_error(fold_yaw(yaw + math.pi), yaw) < 1e-9


def test_icp_recovers_a_small_rigid_motion():
    src = RNG.uniform(-0.05, 0.05, (800, 3)) * [1, 2, 0.5]
    th = math.radians(6)
    R = np.array([[math.cos(th), -math.sin(th), 0], [math.sin(th), math.cos(th), 0], [0, 0, 1]])
    dst = src @ R.T + [0.01, -0.004, 0.006]
    T, fitness, rmse = icp(src, dst, iterations=40, max_distance=0.03)
    np.testing.assert_allclose(T[:3, :3], R, atol=2e-3)
    np.testing.assert_allclose(T[:3, 3], [0.01, -0.004, 0.006], atol=1e-3)
    assert fitness > 0.99 and rmse < 1e-3


# ------------------------------------------------------------------------------------ 3.2 / 3.3
def test_unknown_objects_from_the_height_map():
    table = _plane(20000, 0.7, half=0.5, xy=(1.0, 0.0), noise=0.001)
    box = RNG.uniform([0.9, -0.025, 0.7], [1.1, 0.025, 0.8], (4000, 3))
    objs = unknown_objects(np.vstack([table, box]), 0.7)
    assert len(objs) == 1
    o = objs[0]
    assert o.label == "unknown"
    np.testing.assert_allclose(o.position[:2], [1.0, 0.0], atol=0.01)
    assert o.extent[0] == pytest.approx(0.2, abs=0.015) and o.extent[1] == pytest.approx(0.05, abs=0.015)
    assert o.extent[2] == pytest.approx(0.1, abs=0.01)
    assert len(o.grasp_points) >= 2  # a 20 cm object gets several grips along it


def test_table_surface_centre_corners_and_approach():
    tr = PlaneTracker(min_inliers=200)
    tr.update(_plane(6000, 0.75, half=0.4, xy=(2.0, 1.0)))
    (s,) = surfaces(tr, robot_xy=np.array([3.2, 1.0]))
    assert s.kind == "table" and s.height == pytest.approx(0.75, abs=0.003)
    np.testing.assert_allclose(s.centre[:2], [2.0, 1.0], atol=0.01)
    assert len(s.corners) == 4
    assert s.edge_point[0] == pytest.approx(2.4, abs=0.01)
    assert abs(math.remainder(s.approach_yaw - math.pi, 2 * math.pi)) < math.radians(1)  # face it along -x


def test_handle_standing_off_a_drawer_front():
    # a drawer front in the plane y = 0 facing -y (the camera at y = -1), a bar 4 cm in front of it
    front = np.column_stack([RNG.uniform(-0.4, 0.4, 8000), RNG.normal(0, 0.001, 8000), RNG.uniform(0.1, 0.7, 8000)])
    bar = np.column_stack([RNG.uniform(-0.09, 0.09, 600), -0.045 + RNG.normal(0, 0.001, 600), RNG.uniform(0.44, 0.46, 600)])
    hs = find_handles(np.vstack([front, bar]), np.array([0.0, -1.0, 0.6]))
    assert len(hs) == 1
    h = hs[0]
    assert h.kind == "drawer"
    np.testing.assert_allclose(h.position, [0.0, -0.035, 0.45], atol=0.006)
    np.testing.assert_allclose(h.surface_normal, [0, -1, 0], atol=0.01)
    np.testing.assert_allclose(h.opening_direction, [0, -1, 0], atol=0.01)


# ------------------------------------------------------------------------------------ memory / describe
def _pose(label, xyz, cat=None):
    return ObjectPose(label=label, category=cat, position=list(xyz), extent=[0.05, 0.05, 0.1])


def test_memory_follows_a_moved_object_and_forgets_a_taken_one():
    m = ObjectMemory()
    m.update([_pose("cola", (1, 0, 0.8)), _pose("milk", (1, 0.3, 0.8))], 1.0, "kitchen table")
    m.update([_pose("cola", (1.05, 0.02, 0.8))], 2.0, "kitchen table")  # small move: the same entry
    assert len(m.where("cola")) == 1 and m.where("cola")[0].times_seen == 2
    cam, axis = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, -0.2]) / np.linalg.norm([1, 0, -0.2])
    m.update([_pose("cola", (1.6, -0.5, 0.8))], 3.0, "counter", viewed=(cam, axis, math.radians(40)))
    # the cola is now where it was seen last; the milk, in full view and not seen, is gone
    assert [e.pose.position for e in m.where("cola")] == [[1.6, -0.5, 0.8]]
    assert m.where("milk") == []


def test_memory_fuses_views_of_an_object_that_stayed_and_restarts_when_it_moves():
    m = ObjectMemory()
    rng = np.random.default_rng(0)
    true = np.array([1.0, 0.0, 0.8])
    views = true + rng.normal(0, 0.01, (6, 3))  # six views, each 1 cm off (noise, the localiser's error)
    for k, v in enumerate(views):
        m.update([_pose("cola", v)], float(k), "kitchen table")
    (e,) = m.where("cola")
    assert e.fused == 6 and e.times_seen == 6
    np.testing.assert_allclose(e.pose.position, views.mean(axis=0), atol=1e-9)
    assert np.linalg.norm(np.array(e.pose.position) - true) < np.median(np.linalg.norm(views - true, axis=1))
    m.update([_pose("cola", (1.08, 0.0, 0.8))], 7.0, "kitchen table")  # moved 8 cm: the new view alone
    (e,) = m.where("cola")
    assert e.fused == 1 and e.pose.position == [1.08, 0.0, 0.8]


def test_superlatives_and_relations():
    from skills.perception.library import ObjectClass
    from robots.hal import Pose2D

    lib = {"cola": ObjectClass("cola", "cylinder", (0.066, 0.066, 0.122), 0.35, "drinks"),
           "water": ObjectClass("water", "cylinder", (0.065, 0.065, 0.22), 0.5, "drinks"),
           "spoon": ObjectClass("spoon", "utensil", (0.17, 0.035, 0.012), 0.04, "cutlery")}
    robot = Pose2D(0, 0, 0)  # looking along +x: +y is the robot's left
    objs = [_pose("cola", (1, 0.2, 0.8)), _pose("water", (1, 0.0, 0.8)), _pose("spoon", (1, -0.2, 0.75))]
    assert superlative(objs, "heaviest", lib, robot).label == "water"
    assert superlative(objs, "lightest", lib, robot).label == "spoon"
    assert superlative(objs, "thinnest", lib, robot).label == "spoon"
    assert superlative(objs, "biggest", lib, robot).label == "water"
    assert superlative(objs, "left most", lib, robot).label == "cola"
    assert superlative(objs, "right most", lib, robot).label == "spoon"
    assert [o.label for o in related(objs, "at the left of", objs[1], robot)] == ["cola"]
    assert [o.label for o in related(objs, "next to", objs[1], robot)] == ["cola", "spoon"]
    top = _pose("cola", (1.0, 0.0, 0.95))
    assert related([top], "on top of", objs[1], robot) == [top]
    behind = _pose("cola", (1.2, 0.0, 0.8))
    assert related([behind], "behind", objs[1], robot) == [behind]


# ------------------------------------------------------------------------------------ CLI
def test_perceive_cli_planes_and_clusters(tmp_path, capsys):
    pts = np.vstack([_plane(5000, 0.0), _blob(400, (0.1, 0.1, 0.1)), _blob(300, (-0.2, 0.1, 0.1))])
    f = tmp_path / "scene.pcd"
    f.write_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %d\nHEIGHT 1\nPOINTS %d\nDATA ascii\n%s\n"
                 % (len(pts), len(pts), "\n".join(" ".join(f"{v:.5f}" for v in p) for p in pts)))
    from engine.cli import main

    assert main(["perceive", str(f), "--planes", "--clusters", "--jsonl", "--remaining", "0.2", "--max-planes", "1"]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["kind"] for r in rows] == ["cloud", "plane", "cluster", "cluster"]
    assert abs(rows[1]["inliers"] - 5000) < 50 and abs(abs(rows[1]["coefficients"][2]) - 1) < 1e-3
    assert [r["size"] for r in rows[2:]] == [400, 300]
    assert main(["perceive", str(tmp_path / "nope.pcd")]) == 1
    err = capsys.readouterr().err
    assert "nope.pcd" in err and "Traceback" not in err
