"""Generic motion skills over the HAL: drive, named arm poses, hand to a Cartesian point, gripper,
look at a point. They work on any robot of robots.hal (the simulated HSR and MSR-1 alike).

Each one starts a HAL motion in ``initialise`` and polls its handle in ``update`` (never blocks);
halted, it cancels the motion. ``look_at`` uses the head when the robot has one and otherwise
turns the wrist so the hand camera's optical axis passes through the point (MSR-1).
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED, Skill


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _HandleSkill(Skill):
    """Start a motion, then report the handle's end: succeeded, or failed with its error."""

    def start(self) -> Any:
        raise NotImplementedError

    def initialise(self) -> None:
        self._handle = self.start()

    def update(self) -> str:
        h = self._handle
        if not h.done:
            return RUNNING
        if h.succeeded:
            return SUCCEEDED
        self.outcome_msg = h.error or "failed"
        self.ctx.log(f"{self.name}: {self.outcome_msg}")
        return FAILED

    def terminate(self, outcome: str) -> None:
        if outcome == HALTED and getattr(self, "_handle", None) is not None:
            self._handle.cancel()


class GoAbsParams(_P):
    x: float
    y: float
    yaw_deg: float = 0.0
    timeout: float = Field(0.0, ge=0.0, description="simulated seconds; 0 = none")


class GoAbs(_HandleSkill):
    """Drive the base to ``(x, y, yaw_deg)`` in ``map`` (HSR ``omni_base.go_abs``), no planning."""

    name = "go_abs"
    Params = GoAbsParams
    requires = ("base",)

    def start(self) -> Any:
        p = self.params
        return self.ctx.robot.base.go_abs(p.x, p.y, math.radians(p.yaw_deg), p.timeout)


class ArmPoseParams(_P):
    pose: Literal["neutral", "go"]


class ArmPose(_HandleSkill):
    """Move the arm to a named pose of the robot description (``neutral`` or ``go``)."""

    name = "arm_pose"
    Params = ArmPoseParams
    requires = ("arm",)

    def start(self) -> Any:
        arm = self.ctx.robot.arm
        return arm.move_to_neutral() if self.params.pose == "neutral" else arm.move_to_go()


class MoveHandParams(_P):
    position: tuple[float, float, float] | None = Field(None, description="palm position in base_footprint (m)")
    offset: tuple[float, float, float] | None = Field(None, description="or: displacement from the current palm position")


class MoveHandTo(_HandleSkill):
    """Move the palm to a Cartesian point through the robot's analytic IK, keeping its orientation.

    Exactly one of ``position`` (in ``base_footprint``) and ``offset`` (from where the palm is).
    """

    name = "move_hand_to"
    Params = MoveHandParams
    requires = ("arm",)

    def start(self) -> Any:
        arm = self.ctx.robot.arm
        T = np.array(arm.get_end_effector_pose("base_footprint"), float)
        p = self.params
        if (p.position is None) == (p.offset is None):
            from robots.hal import ActionHandle

            return ActionHandle.failed("give exactly one of position and offset", "arm")
        T[:3, 3] = p.position if p.position is not None else T[:3, 3] + np.array(p.offset)
        return arm.move_end_effector_pose(T, "base_footprint")


class GripperParams(_P):
    command: Literal["open", "close", "grasp"]
    effort: float = Field(5.0, gt=0.0, le=100.0, description="N, for grasp")


class Gripper(_HandleSkill):
    """Open or close the hand; ``grasp`` closes with ``effort`` and fails if nothing is held."""

    name = "gripper"
    Params = GripperParams
    requires = ("gripper",)

    def start(self) -> Any:
        g = self.ctx.robot.gripper
        d = self.ctx.robot.description.gripper
        if self.params.command == "open":
            return g.command(d.command_range[1])
        if self.params.command == "close":
            return g.command(max(d.command_range[0], 0.0))
        return g.apply_force(self.params.effort)


class LookAtParams(_P):
    point: tuple[float, float, float] = Field(description="xyz in map (m)")


class LookAt(_HandleSkill):
    """Point the main camera at a point: the head's pan/tilt, or the wrist camera (no head)."""

    name = "look_at"
    Params = LookAtParams
    requires = ("camera",)

    def start(self) -> Any:
        robot = self.ctx.robot
        if robot.has("head"):
            return robot.head.look_at(self.params.point, "map")
        return self._wrist_look(robot)

    def _wrist_look(self, robot: Any) -> Any:
        """Orient the palm so the wrist camera's optical z passes through the point, palm kept."""
        from robots.hal import ActionHandle

        desc = robot.description
        world_T_base = robot.base.pose.matrix()
        target = (np.linalg.inv(world_T_base) @ np.array([*self.params.point, 1.0]))[:3]
        arm = robot.arm
        T_ee = np.array(arm.get_end_effector_pose("base_footprint"), float)
        T_cam = np.linalg.inv(world_T_base) @ robot.camera.pose()
        ee_T_cam = np.linalg.inv(T_ee) @ T_cam
        # Try a few palm positions near the current one; keep the first the IK reaches.
        for dz in (0.0, -0.05, 0.05, -0.1):
            pos = T_ee[:3, 3] + np.array([0.0, 0.0, dz])
            R_ee = T_ee[:3, :3]
            for _ in range(4):  # the camera sits off the tool axis: re-aim from where it will be
                z = target - (pos + R_ee @ ee_T_cam[:3, 3])
                if np.linalg.norm(z) < 1e-6:
                    break
                z /= np.linalg.norm(z)
                up = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.95 else np.array([1.0, 0.0, 0.0])
                x = np.cross(-up, z)
                x /= np.linalg.norm(x)
                R_cam = np.column_stack([x, np.cross(z, x), z])
                R_ee = R_cam @ ee_T_cam[:3, :3].T
            T = np.eye(4)
            T[:3, :3] = R_ee
            T[:3, 3] = pos
            kin = desc.kinematics
            if kin.ik(T, seed=[0.0] + [robot.arm.joint_positions[n] for n in kin.joint_names[1:]]):
                return arm.move_end_effector_pose(T, "base_footprint")
        return ActionHandle.failed("unreachable", "arm")
