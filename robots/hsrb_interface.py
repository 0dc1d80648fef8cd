"""An ``hsrb_interface``-style facade over any HAL robot, so HSR users' scripts read as at home.

    from robots.hsrb_interface import Robot
    with Robot(backend.robot) as robot:
        whole_body = robot.get("whole_body")
        omni_base = robot.get("omni_base")
        h = omni_base.go_abs(1.0, 0.5, 0.0)      # a MotionHandle: poll h.done as the sim steps
        whole_body.move_to_neutral()
        robot.get("default_tts").say("Hello")

Item names are those of ``hsrb_interface`` ``settings.py`` (shared/reference/hsr.md section 5).
Unlike the real interface the calls do not block: they return the HAL's handles, because the
simulation advances only when the runner steps it. An item the robot lacks (the MSR-1's
``suction``) raises :class:`engine.errors.NotAvailable` from ``get`` and is ``None`` from
``try_get``, as on the HSR.
"""

from __future__ import annotations

from typing import Any, Sequence

from engine.errors import NotAvailable

ITEMS: dict[str, tuple[str, str]] = {
    # item name -> (HAL part, hsrb_interface item type)
    "whole_body": ("arm", "joint_group"),
    "omni_base": ("base", "mobile_base"),
    "gripper": ("gripper", "end_effector"),
    "suction": ("suction", "end_effector"),
    "default_tts": ("speech", "text_to_speech"),
    "head_rgbd_sensor": ("head_camera", "camera"),
    "hand_rgbd_sensor": ("camera", "camera"),
    "base_scan": ("lidar", "laser_scan"),
    "wrist_wrench": ("wrist_ft", "force_torque"),
}
"""RGB-D items give the HAL camera (``capture()`` returns colour and depth together) instead of
the real interface's separate ``head_rgbd_sensor_rgb`` / ``_depth`` image topics."""


class WholeBody:
    """``whole_body``: the HAL arm, plus ``gaze_point`` through the head (hsrb_interface puts
    the head joints in the whole-body joint group)."""

    def __init__(self, robot: Any) -> None:
        self._robot = robot
        self._arm = robot.part("arm")

    def __getattr__(self, name: str) -> Any:
        return getattr(self._arm, name)

    def gaze_point(self, point: Sequence[float] = (0.0, 0.0, 0.0), ref_frame_id: str = "map") -> Any:
        """Point the head camera at ``point``; a robot without a head raises NotAvailable."""
        return self._robot.part("head").look_at(point, ref_frame_id)


class Robot:
    """``hsrb_interface.Robot`` look-alike wrapping a HAL :class:`robots.hal.Robot`."""

    def __init__(self, robot: Any) -> None:
        self._robot = robot

    def __enter__(self) -> "Robot":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def ok(self) -> bool:
        return True

    def close(self) -> None:
        """Nothing to shut down: the backend owns the robot."""

    def list(self, typ: str | None = None) -> list[tuple[str, str]]:
        """The items this robot has, as (name, type), optionally of one type."""
        out = []
        for name, (part, kind) in ITEMS.items():
            if (typ is None or typ == kind) and self._robot.has(part):
                out.append((name, kind))
        return out

    def get(self, name: str, typ: str | None = None) -> Any:
        if name not in ITEMS:
            from engine.registry import unknown_name_hint

            raise NotAvailable(f"unknown item {name!r}", hint=unknown_name_hint(name, set(ITEMS), "items"))
        part, kind = ITEMS[name]
        if typ is not None and typ != kind:
            raise NotAvailable(f"item {name!r} is a {kind}, not a {typ}")
        if name == "whole_body":
            return WholeBody(self._robot)
        return self._robot.part(part)

    def try_get(self, name: str, typ: str | None = None, msg: str = "Ignored") -> Any:
        """Like :meth:`get`, but None (and nothing raised) when the item is missing."""
        try:
            return self.get(name, typ)
        except NotAvailable:
            return None
