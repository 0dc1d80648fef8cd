"""Perception skills on the simulated robot's own noisy camera, judged by the oracle (looser floors
than ``homebot bench perception``): object positions from ``detect_objects``, an object moved
between two frames is seen (and remembered) where it now is, ``find_object`` from where the robot
stands, handle grasp points of the drawer cabinet, table surfaces."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("pybullet")

from engine.node import SkillNode  # noqa: E402
from engine.runner import Runner  # noqa: E402
from sim.backend import SimBackend  # noqa: E402
from skills.perception import scene as scene_mod  # noqa: E402


def _run(backend, skill: str, params: dict, limit: int = 400):
    r = Runner(SkillNode(skill, params), backend=backend)
    r.setup()
    s = "running"
    for _ in range(limit):
        s = r.step()
        if s != "running":
            break
    return s, r.blackboard


def _look(b, target):
    h = b.robot.head.look_at(target)
    for _ in range(60):
        b.step(0.05)
        if h.done:
            break
    for _ in range(10):
        b.step(0.05)


@pytest.fixture(scope="module")
def table():
    b = SimBackend("hsr", seed=3, people=False, echo=None, start=(2.35, 6.2, 180))
    _look(b, [1.5, 6.2, 0.75])
    yield b
    b.close()


def test_detect_objects_locates_the_table_objects(table):
    b = table
    out, bb = _run(b, "detect_objects", {"detector": "oracle"})
    assert out == "succeeded"
    objs = bb.get("objects")
    assert len({o.label for o in objs} & {"cup", "bowl", "plate", "mug"}) >= 3
    errs = [float(np.linalg.norm(np.array(o.position) - b.oracle.object_pose(o.label)[:3, 3])) for o in objs]
    # map frame, the localiser's error included (the bench's floor is 1.5 cm in the camera frame)
    assert float(np.median(errs)) < 0.03 and max(errs) < 0.06, errs
    assert bb.get("object").label == objs[0].label and all(o.frame == "map" for o in objs)


def test_an_object_moved_between_two_frames_is_seen_where_it_now_is(table):
    b = table
    _run(b, "detect_objects", {"detector": "oracle", "what": "cup"})
    before = np.array(b.oracle.object_pose("cup")[:3, 3])
    bid = b.world.objects["cup"]
    pos, orn = b.pc.getBasePositionAndOrientation(bid)
    b.pc.resetBasePositionAndOrientation(bid, [pos[0] + 0.12, pos[1] - 0.10, pos[2]], orn)
    for _ in range(10):
        b.step(0.05)
    after = np.array(b.oracle.object_pose("cup")[:3, 3])
    assert np.linalg.norm(after - before) > 0.1
    out, bb = _run(b, "detect_objects", {"detector": "oracle", "what": "cup"})
    assert out == "succeeded"
    seen = np.array(bb.get("object").position)
    assert np.linalg.norm(seen - after) < 0.04
    mem = scene_mod.scene_for(b.robot).memory.where("cup")
    assert len(mem) == 1 and np.linalg.norm(np.array(mem[0].pose.position) - after) < 0.04


def test_find_object_from_here_and_count_and_describe(table):
    b = table
    out, bb = _run(b, "find_object", {"detector": "oracle", "what": "dishes", "navigate": False})
    assert out == "succeeded"
    assert bb.get("object").category == "dishes"
    n_seen = len(bb.get("objects"))
    out, bb = _run(b, "count_objects", {"detector": "oracle", "what": "dishes"})
    assert out == "succeeded" and bb.get("count") == n_seen >= 3
    out, bb = _run(b, "describe_objects", {"detector": "oracle", "what": "dishes", "superlative": "heaviest"})
    assert out == "succeeded" and bb.get("object").label == "plate"  # 0.40 kg in the library
    out, bb = _run(b, "find_object", {"detector": "oracle", "what": "cola", "navigate": False, "max_views": 2})
    assert out == "not_found"


def test_detect_surfaces_finds_the_table_top(table):
    out, bb = _run(table, "detect_surfaces", {"frames": 2})
    assert out == "succeeded"
    s = bb.get("surface")
    assert s.kind == "table" and abs(s.height - 0.75) < 0.02
    assert math.hypot(s.centre[0] - 1.5, s.centre[1] - 6.2) < 0.25
    # the robot stands east of the table: the approach faces west
    assert abs(math.remainder(s.approach_yaw - math.pi, 2 * math.pi)) < math.radians(10)
    assert all(o.label == "unknown" and len(o.grasp_points) >= 1 for o in bb.get("unknown_objects"))
    assert len(bb.get("unknown_objects")) >= 2  # the moved cup may touch its neighbour


def test_oracle_detector_boxes_what_the_camera_really_saw(table):
    """The capture is posed from the localiser's estimate; the oracle's segmentation must still be
    of the picture really rendered (the true pose), not shifted by the localisation error."""
    from robots.hal import Pose2D
    from skills.perception.detectors import load_detector

    b = table
    true = b.oracle.robot_pose()
    est0 = b.robot.base.pose
    b.robot.base.set_initial_pose(Pose2D(true.x + 0.08, true.y - 0.06, true.yaw + 0.03), 0.001, 0.001)
    try:
        img = b.robot.camera.capture()
        assert img.segmentation is None
        det = load_detector("oracle", robot=b.robot)  # as the skills load it: sim finds the backend
        got = {d.label: d.box for d in det.detect(img)}
        truth = {d.label: d.box for d in det.detect(b.oracle.segmentation())}  # rendered at the true pose
        assert len(truth) >= 2 and set(got) == set(truth)
        assert all(np.abs(np.subtract(got[k], truth[k])).max() <= 1.0 for k in truth), (got, truth)
        # rendered at the believed pose instead, the boxes would move by many pixels
        from sim.sensors import render

        mount = b.robot.camera._mount  # noqa: SLF001
        _, _, seg = render(b.pc, img.pose, img.intrinsics, mount.near, mount.far, b.robot.renderer, True)
        shifted = {d.label: d.box for d in det.detect(dataclasses.replace(img, segmentation=seg))}
        assert max(np.abs(np.subtract(shifted[k], truth[k])).max() for k in truth if k in shifted) > 5
    finally:
        b.robot.base.set_initial_pose(est0, 0.01, 0.01)


def test_drawer_handles_in_the_camera_frame():
    from sim.sensors import pose_matrix

    b = SimBackend("hsr", seed=0, people=False, echo=None, start=(8.0, 1.05, -90))
    try:
        _look(b, [8.0, 0.5, 0.45])
        out, bb = _run(b, "detect_handles", {})
        assert out == "succeeded"
        hs = bb.get("handles")
        assert len(hs) == 3 and {h.kind for h in hs} == {"drawer"}
        # truth: each drawer's bar centre; compare in the camera frame (perception alone)
        img = b.robot.camera.capture()
        est, true = b.robot.base.pose.matrix(), b.oracle.robot_pose().matrix()
        T_true = true @ np.linalg.inv(est) @ img.pose
        from skills.perception.cloud import camera_pose

        T_est = camera_pose(b.robot, img)
        errs = []
        for d in b.world.drawers.values():
            ls = b.pc.getLinkState(d.body, d.joint, computeForwardKinematics=True)
            h = (0.8 - 0.06 - 0.02) / 3 - 0.01
            p = (pose_matrix(ls[4], ls[5]) @ np.array([0.035, 0.0, 0.6 * h, 1.0]))
            pc_true = np.linalg.inv(T_true) @ p
            errs.append(min(float(np.linalg.norm((np.linalg.inv(T_est) @ np.append(hh.position, 1.0))[:3] - pc_true[:3]))
                            for hh in hs))
        assert max(errs) < 0.015, errs
    finally:
        b.close()
