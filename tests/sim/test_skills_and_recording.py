"""The motion skills on the simulated robots, and what --record writes."""

from __future__ import annotations

import math
from types import SimpleNamespace

import cv2
import numpy as np
import pytest

from engine.registry import skill
from engine.skill import RUNNING, SUCCEEDED


def _run_skill(b, name: str, **params) -> str:  # type: ignore[no-untyped-def]
    cls = skill(name)
    ctx = SimpleNamespace(robot=b.robot, clock=SimpleNamespace(now=lambda: b.time), blackboard={}, log=lambda m: None)
    s = cls(cls.Params(**params), ctx)
    s.initialise()
    for _ in range(600):
        out = s.update()
        if out != RUNNING:
            s.terminate(out)
            return out
        b.step(0.05)
    return RUNNING


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_look_at_points_the_main_camera_with_head_or_wrist(make_backend, robot: str) -> None:
    b = make_backend(robot)
    point = np.array([1.0, 2.0, 0.75])  # the work table in front of the start pose
    assert _run_skill(b, "arm_pose", pose="neutral") == SUCCEEDED
    assert _run_skill(b, "look_at", point=tuple(point)) == SUCCEEDED
    T = b.robot.camera.pose()
    ray = point - T[:3, 3]
    assert math.degrees(math.acos(float(ray @ T[:3, 2]) / np.linalg.norm(ray))) < 5.0


def test_go_abs_skill_and_gripper_skill(make_backend) -> None:
    b = make_backend("msr1")
    assert _run_skill(b, "go_abs", x=2.5, y=2.5, yaw_deg=90) == SUCCEEDED
    p = b.robot.base.pose
    assert math.hypot(p.x - 2.5, p.y - 2.5) < 0.02
    assert _run_skill(b, "gripper", command="open") == SUCCEEDED
    assert b.robot.gripper.opening > 0.09
    assert _run_skill(b, "gripper", command="close") == SUCCEEDED
    assert b.robot.gripper.opening < 0.01


def test_record_writes_frames_and_videos(make_backend, tmp_path) -> None:
    out = tmp_path / "rec"
    b = make_backend("hsr", record=str(out))
    for _ in range(6):  # 0.3 s: frames at 0.05, 0.1, 0.2, 0.3 (the first tick, then 10 per second)
        b.step(0.05)
    b.close()
    assert len(list(out.glob("third_*.png"))) == 4 and len(list(out.glob("camera_*.png"))) == 4
    for kind in ("third", "camera"):
        cap = cv2.VideoCapture(str(out / f"{kind}.mp4"))
        assert cap.isOpened() and int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == 4
        ok, frame = cap.read()
        assert ok and frame.shape == (480, 640, 3) and frame.std() > 5  # a picture, not a blank
        cap.release()
