"""The HAL's shared pieces: action handles, missing parts, messages."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.errors import NotAvailable
from robots import hal


def test_action_handle_lifecycle():
    braked = []
    h = hal.ActionHandle("go_abs", on_cancel=lambda: braked.append(True))
    assert isinstance(h, hal.MotionHandle)
    assert not h.done and not h.succeeded and h.error is None
    h.cancel()
    h.cancel()
    assert h.done and not h.succeeded and h.error == "cancelled" and braked == [True]
    h.succeed()  # too late: a finished handle never changes
    assert not h.succeeded
    ok = hal.ActionHandle.completed("say")
    assert ok.done and ok.succeeded
    bad = hal.ActionHandle.failed("unreachable")
    assert bad.done and not bad.succeeded and bad.error == "unreachable"


class _Msr1(hal.RobotBase):
    name = "msr1"
    missing_reasons = {"suction": "the MSR-1 has a parallel gripper only"}

    def __init__(self) -> None:
        self.base = object()


def test_missing_part_is_falsy_and_fails_with_reason():
    r = _Msr1()
    assert r.has("base") and not r.has("suction") and not r.has("head")
    assert not r.suction
    with pytest.raises(NotAvailable) as err:
        r.suction.command(True)
    assert "msr1" in err.value.message and "suction" in err.value.message
    assert "parallel gripper" in err.value.message
    with pytest.raises(NotAvailable):
        r.part("head")
    assert r.part("base") is r.base
    with pytest.raises(NotAvailable):
        r.has("jetpack")
    with pytest.raises(AttributeError):
        r.not_a_part  # noqa: B018


def test_pose2d_compose_is_go_rel():
    start = hal.Pose2D(1.0, 2.0, math.pi / 2)
    goal = start.compose(hal.Pose2D(0.5, 0.0, math.pi))
    assert (goal.x, goal.y) == pytest.approx((1.0, 2.5))
    assert goal.yaw == pytest.approx(-math.pi / 2)
    np.testing.assert_allclose(start.matrix() @ hal.Pose2D(0.5, 0, math.pi).matrix(), goal.matrix(), atol=1e-12)
    assert hal.normalize_angle(3 * math.pi) == pytest.approx(-math.pi)


def test_laser_scan_points_skip_misses():
    scan = hal.LaserScan(np.array([1.0, np.inf, 2.0]), angle_min=-math.pi / 2, angle_increment=math.pi / 2,
                         range_min=0.05, range_max=10.0)
    np.testing.assert_allclose(scan.points(), [[0.0, -1.0], [0.0, 2.0]], atol=1e-12)
    assert scan.angle_max == pytest.approx(math.pi / 2)


def test_camera_intrinsics_from_fov():
    k = hal.CameraIntrinsics.from_fov(640, 480, 1.047)
    assert k.fx == pytest.approx(554.38, abs=0.01) and k.K[0, 2] == 320
    assert k.horizontal_fov == pytest.approx(1.047)
    assert math.degrees(k.vertical_fov) == pytest.approx(46.8, abs=0.1)


def test_hsrb_interface_facade_names_and_missing_items():
    from robots.hsrb_interface import Robot

    class Arm:
        def move_to_neutral(self):
            return hal.ActionHandle.completed("arm")

    class Head:
        def look_at(self, point, ref_frame_id="map"):
            self.looked = (tuple(point), ref_frame_id)
            return hal.ActionHandle.completed("head")

    class Hsr(hal.RobotBase):
        name = "hsr"

        def __init__(self):
            self.arm, self.base, self.head = Arm(), object(), Head()

    class Msr(hal.RobotBase):
        name = "msr1"
        missing_reasons = {"suction": "no suction on the MSR-1"}

        def __init__(self):
            self.arm, self.base = Arm(), object()

    with Robot(Hsr()) as robot:
        wb = robot.get("whole_body")
        assert wb.move_to_neutral().succeeded
        assert wb.gaze_point((1, 2, 0.5)).succeeded
        assert robot.get("omni_base") is robot._robot.base
        assert ("omni_base", "mobile_base") in robot.list()
    r = Robot(Msr())
    assert r.try_get("suction") is None
    with pytest.raises(NotAvailable) as err:
        r.get("suction")
    assert "no suction on the MSR-1" in err.value.message
    with pytest.raises(NotAvailable):
        r.get("whole_body").gaze_point((1, 0, 0))
    with pytest.raises(NotAvailable) as err:
        r.get("omni_bas")
    assert "omni_base" in err.value.hint


def test_missing_part_behaves_like_a_missing_attribute():
    import copy

    r = _Msr1()
    assert not hasattr(r.suction, "command")
    assert getattr(r.suction, "command", None) is None
    copy.deepcopy(r.suction)  # no NotAvailable from dunder lookups
    with pytest.raises(hal.MissingPartError):
        r.suction.pressure_sensor  # noqa: B018
