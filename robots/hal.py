"""The robot hardware abstraction layer (HAL): what every backend implements, what skills use.

Skills talk to a robot only through these Protocols, so a skill written against the simulated
HSR runs unchanged on the simulated MSR-1 or on a future real (ROS) backend (paper section 2 and
4.2). Names and signatures follow the HSR's own Python interface ``hsrb_interface``
(``shared/reference/hsr.md`` section 5) so that HSR users feel at home: ``omni_base.go_abs``,
``whole_body.move_to_neutral``, ``gripper.apply_force``, ``suction.command``, ``tts.say``.

Two deliberate differences from ``hsrb_interface``:

* **Motions are non-blocking.** Skills are tick-driven and the simulation advances only when
  the runner calls ``backend.step(dt)``, so a blocking call would dead-lock. Every call that takes
  time *starts* an action and returns a :class:`MotionHandle` at once; the backend completes it
  as the world is stepped, and the skill polls ``handle.done`` / ``handle.succeeded`` each tick.
  A call whose goal is invalid (out of limits, unreachable) still returns a handle, already
  ``done`` with ``succeeded`` False and ``error`` saying why, so a skill has one code path.
* **Missing parts are explicit.** A robot that lacks a part (the MSR-1 has no suction and no
  head) exposes it as a :class:`MissingPart`: falsy like ``None``, ``robot.has(part)`` is False,
  and any use of it raises :class:`engine.errors.NotAvailable` with the reason, instead of an
  ``AttributeError`` on ``None``.

Frames follow ROS REP-103 (x forward, y left, z up; metres, radians). ``map`` is the world frame
of the simulation; ``base_footprint`` is the base centre on the floor; camera optical frames have
z forward, x right, y down. Poses in 3-D are 4x4 homogeneous ``numpy`` matrices.

This module is pure Python (typing, dataclasses, numpy): it imports no simulator.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Protocol, Sequence, runtime_checkable

import numpy as np

from engine.errors import NotAvailable

# ---------------------------------------------------------------------------------------------
# Messages
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Pose2D:
    """A planar pose: position (m) and heading ``yaw`` (rad, counter-clockwise from x)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0

    def matrix(self) -> np.ndarray:
        """The 4x4 homogeneous transform of this pose (z = 0)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[0, 3], T[1, 3] = self.x, self.y
        return T

    def compose(self, other: "Pose2D") -> "Pose2D":
        """``self * other``: ``other`` given in this pose's frame, returned in the parent frame.

        This is how ``go_rel(x, y, yaw)`` turns into an absolute goal.
        """
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose2D(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            normalize_angle(self.yaw + other.yaw),
        )


@dataclass(frozen=True, slots=True)
class LocalisationStatus:
    """What the robot's localiser believes and how sure it is (amcl's ``amcl_pose`` and more).

    ``state`` is ``"tracking"`` (the estimate follows the robot), ``"localising"`` (lost, or
    started without an initial pose: a global search is under way, the pose means nothing yet)
    or ``"dead_reckoning"`` (no map: odometry only). ``std_xy`` (m) and ``std_yaw`` (rad) are the
    particle cloud's spread; ``consistency`` (0..1) is the share of lidar beams the map explains
    when seen from the estimate; ``stamp`` is simulated time.
    """

    pose: Pose2D
    std_xy: float
    std_yaw: float
    state: str
    consistency: float
    stamp: float = 0.0

    @property
    def ok(self) -> bool:
        """The pose can be driven on (tracking, or odometry alone when there is no map)."""
        return self.state in ("tracking", "dead_reckoning")


@dataclass(frozen=True, slots=True)
class CameraIntrinsics:
    """Pinhole intrinsics without distortion (the simulator renders an ideal pinhole)."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @property
    def K(self) -> np.ndarray:
        """The 3x3 camera matrix, as OpenCV expects it."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def horizontal_fov(self) -> float:
        return 2.0 * math.atan2(self.width / 2.0, self.fx)

    @property
    def vertical_fov(self) -> float:
        return 2.0 * math.atan2(self.height / 2.0, self.fy)

    @classmethod
    def from_fov(cls, width: int, height: int, horizontal_fov: float) -> "CameraIntrinsics":
        """Square pixels, principal point at the centre (Gazebo's camera model)."""
        f = (width / 2.0) / math.tan(horizontal_fov / 2.0)
        return cls(fx=f, fy=f, cx=width / 2.0, cy=height / 2.0, width=width, height=height)


@dataclass(frozen=True, slots=True)
class RGBDImage:
    """One registered colour + depth capture.

    ``rgb`` is H x W x 3 ``uint8``; ``depth`` is H x W ``float32`` in metres along the optical z
    axis (``nan`` where nothing was hit within range); ``pose`` is the optical frame in ``map``
    (4x4) at capture time; ``stamp`` is simulated time in seconds.
    """

    rgb: np.ndarray
    depth: np.ndarray
    intrinsics: CameraIntrinsics
    pose: np.ndarray
    stamp: float = 0.0
    frame_id: str = ""
    segmentation: np.ndarray | None = None
    """Per-pixel body ids, only when the backend was asked for ground truth (named option)."""


@dataclass(frozen=True, slots=True)
class LaserScan:
    """A planar laser scan, as ``sensor_msgs/LaserScan``.

    Beam ``i`` points at ``angle_min + i * angle_increment`` in the sensor frame; ``ranges`` are
    metres, ``inf`` where nothing was hit below ``range_max``. ``pose`` is the sensor frame in
    ``map`` (4x4) at scan time.
    """

    ranges: np.ndarray
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    pose: np.ndarray = field(default_factory=lambda: np.eye(4))
    stamp: float = 0.0
    frame_id: str = ""

    @property
    def angles(self) -> np.ndarray:
        return self.angle_min + self.angle_increment * np.arange(len(self.ranges))

    @property
    def angle_max(self) -> float:
        return self.angle_min + self.angle_increment * (len(self.ranges) - 1)

    def points(self) -> np.ndarray:
        """The finite hits as an N x 2 array in the sensor frame."""
        r = np.asarray(self.ranges, dtype=float)
        a = self.angles
        ok = np.isfinite(r) & (r >= self.range_min) & (r <= self.range_max)
        return np.column_stack([r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])])


@dataclass(frozen=True, slots=True)
class Wrench:
    """Force (N) and torque (N m) in the sensor frame (the HSR's ``wrist_ft_sensor_frame``)."""

    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    torque: tuple[float, float, float] = (0.0, 0.0, 0.0)
    stamp: float = 0.0


@dataclass(frozen=True, slots=True)
class ImuReading:
    """One IMU sample in the IMU frame, as ``sensor_msgs/Imu`` without orientation.

    ``angular_velocity`` (rad/s, x y z; ``[2]`` is the yaw rate of a level base) and
    ``linear_acceleration`` (m/s^2, specific force: a level robot at rest reads +9.81 on z),
    both with the sensor's noise and bias; ``stamp`` is simulated time in seconds.
    """

    angular_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    linear_acceleration: tuple[float, float, float] = (0.0, 0.0, 0.0)
    stamp: float = 0.0
    frame_id: str = ""

    @property
    def yaw_rate(self) -> float:
        return self.angular_velocity[2]


@dataclass(frozen=True, slots=True)
class JointState:
    """Joint names with positions (m or rad), velocities and efforts, as ``sensor_msgs/JointState``."""

    names: tuple[str, ...]
    positions: tuple[float, ...]
    velocities: tuple[float, ...] = ()
    efforts: tuple[float, ...] = ()
    stamp: float = 0.0


def normalize_angle(a: float) -> float:
    """Wrap an angle to [-pi, pi) (``hsrb_interface.geometry.normalize_angle``)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


# ---------------------------------------------------------------------------------------------
# Action handles
# ---------------------------------------------------------------------------------------------


class ActionStatus(str, enum.Enum):
    ACTIVE = "active"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    CANCELLED = "cancelled"


@runtime_checkable
class MotionHandle(Protocol):
    """What every starting call returns: a way to poll and cancel the motion it started.

    ``done`` is True once the motion ended for any reason; ``succeeded`` is True only if it
    reached its goal; ``error`` is None or a one-line reason (``"unreachable"``, ``"timeout"``,
    ``"collision"``, ``"cancelled"``, ``"preempted"``). A newer command to the same part
    preempts the older one, whose handle then ends with ``error == "preempted"``.
    """

    @property
    def done(self) -> bool: ...

    @property
    def succeeded(self) -> bool: ...

    @property
    def error(self) -> str | None: ...

    def cancel(self) -> None:
        """Stop the motion where it is (the base brakes, the arm holds). Idempotent."""
        ...


class ActionHandle:
    """A ready-made :class:`MotionHandle` for backends: the backend ends it, the skill polls it.

    ``on_cancel`` is called once when a still-active handle is cancelled, so the backend can
    brake. Backends call :meth:`succeed` or :meth:`fail` from ``step()``.
    """

    __slots__ = ("status", "_error", "_on_cancel", "label")

    def __init__(self, label: str = "", on_cancel: Callable[[], None] | None = None) -> None:
        self.label = label
        self.status = ActionStatus.ACTIVE
        self._error: str | None = None
        self._on_cancel = on_cancel

    @classmethod
    def failed(cls, error: str, label: str = "") -> "ActionHandle":
        """A handle that is already over, for goals rejected up front (e.g. unreachable)."""
        h = cls(label)
        h.fail(error)
        return h

    @classmethod
    def completed(cls, label: str = "") -> "ActionHandle":
        """A handle that already succeeded, for instantaneous commands."""
        h = cls(label)
        h.succeed()
        return h

    @property
    def done(self) -> bool:
        return self.status is not ActionStatus.ACTIVE

    @property
    def succeeded(self) -> bool:
        return self.status is ActionStatus.SUCCEEDED

    @property
    def error(self) -> str | None:
        return self._error

    def succeed(self) -> None:
        if self.status is ActionStatus.ACTIVE:
            self.status = ActionStatus.SUCCEEDED

    def fail(self, error: str) -> None:
        if self.status is ActionStatus.ACTIVE:
            self.status = ActionStatus.FAILED
            self._error = error

    def cancel(self) -> None:
        if self.status is ActionStatus.ACTIVE:
            self.status = ActionStatus.CANCELLED
            self._error = "cancelled"
            if self._on_cancel is not None:
                self._on_cancel()

    def __repr__(self) -> str:
        extra = f", error={self._error!r}" if self._error else ""
        return f"ActionHandle({self.label!r}, {self.status.value}{extra})"


# ---------------------------------------------------------------------------------------------
# Body parts
# ---------------------------------------------------------------------------------------------


@runtime_checkable
class MobileBase(Protocol):
    """The holonomic base (``hsrb_interface`` ``omni_base``): HSR omni base, MSR-1 mecanum base.

    Speeds and accelerations are limited by the robot description
    (``description.base.max_linear_speed`` etc.); goals are reached by the backend's base
    controller, not by a planner: obstacle avoidance is the navigation skills' job.
    """

    def go_abs(self, x: float = 0.0, y: float = 0.0, yaw: float = 0.0, timeout: float = 0.0) -> MotionHandle:
        """Start driving to (x, y, yaw) in ``map``. Returns at once with a handle that succeeds
        when the base is within the backend's tolerance of the goal and stopped, and fails with
        ``"timeout"`` if ``timeout`` > 0 simulated seconds pass first (0 = no timeout), or with
        ``"collision"`` if the base is blocked."""
        ...

    def go_rel(self, x: float = 0.0, y: float = 0.0, yaw: float = 0.0, timeout: float = 0.0) -> MotionHandle:
        """Like :meth:`go_abs` with the goal given in the robot frame at the time of the call."""
        ...

    def follow_trajectory(self, poses: Sequence[Pose2D], time_from_starts: Sequence[float] = ()) -> MotionHandle:
        """Track a sequence of ``map`` poses (timed if ``time_from_starts`` is given, seconds)."""
        ...

    def command_velocity(self, vx: float, vy: float, wz: float) -> None:
        """Hold a body-frame twist (m/s, m/s, rad/s), clipped to the robot's limits, until the
        next command, :meth:`stop` or a goal call. Preempts a running goal. Instantaneous."""
        ...

    def stop(self) -> None:
        """Brake to rest (within the acceleration limits) and drop any goal."""
        ...

    @property
    def pose(self) -> Pose2D:
        """The base pose in ``map`` as the robot believes it: the estimate of the robot's
        localisation service (amcl on the real HSR), never the simulator's truth."""
        ...

    @property
    def odometry(self) -> Pose2D:
        """The wheel-odometry pose in ``odom`` (drifts from ``pose`` when the backend models
        slip); what a localiser fuses with the lidar."""
        ...

    @property
    def localisation(self) -> LocalisationStatus:
        """The localiser's state: estimate, spread, consistency with the scans."""
        ...

    def set_initial_pose(self, pose: Pose2D, std_xy: float = 0.05, std_yaw: float = 0.05) -> None:
        """Tell the localiser where the robot is, with a doubt (amcl's ``/initialpose``)."""
        ...

    def global_localisation(self) -> None:
        """Tell the localiser the pose is unknown: it searches the whole map (amcl's
        ``global_localization``); ``localisation.state`` is ``"localising"`` until it converges."""
        ...

    def is_moving(self) -> bool: ...


@runtime_checkable
class Arm(Protocol):
    """The arm with its lift and the base yaw (``hsrb_interface`` ``whole_body``).

    ``joint_names`` are the URDF names of the arm's joints (HSR: ``arm_lift_joint``,
    ``arm_flex_joint``, ``arm_roll_joint``, ``wrist_flex_joint``, ``wrist_roll_joint``).
    End-effector poses are 4x4 matrices of ``description.ee_link`` in ``base_footprint``.
    """

    @property
    def joint_names(self) -> list[str]: ...

    @property
    def joint_positions(self) -> dict[str, float]:
        """Current positions of every joint of the robot, by URDF name."""
        ...

    @property
    def joint_state(self) -> JointState: ...

    def move_to_joint_positions(self, goals: Mapping[str, float] | None = None, **kwargs: float) -> MotionHandle:
        """Start a joint-space motion of the named joints (others hold). A goal outside the joint
        limits is rejected: the handle is already failed with the joint and limit named."""
        ...

    def move_to_neutral(self) -> MotionHandle:
        """The named pose ``neutral`` of the description (HSR: arm up, wrist forward)."""
        ...

    def move_to_go(self) -> MotionHandle:
        """The named pose ``go`` (arm tucked for driving)."""
        ...

    def move_end_effector_pose(self, pose: np.ndarray, ref_frame_id: str = "base_footprint") -> MotionHandle:
        """Move ``ee_link`` to the 4x4 ``pose`` through the robot's analytic IK
        (``description.kinematics.ik``; the base yaw, theta1, may turn). The solution nearest to
        the current configuration is used. An unreachable pose gives a failed handle with
        ``error == "unreachable"``. ``ref_frame_id`` is ``base_footprint`` or ``map``."""
        ...

    def get_end_effector_pose(self, ref_frame_id: str = "base_footprint") -> np.ndarray:
        """The current 4x4 pose of ``ee_link``."""
        ...

    def follow_trajectory(
        self, joint_names: Sequence[str], points: Sequence[Sequence[float]], time_from_starts: Sequence[float]
    ) -> MotionHandle:
        """Track a joint trajectory: ``points[k]`` reached at ``time_from_starts[k]`` seconds."""
        ...

    def is_moving(self) -> bool: ...


@runtime_checkable
class Gripper(Protocol):
    """The parallel gripper (``hsrb_interface`` ``gripper``)."""

    def command(self, open_angle: float, motion_time: float = 1.0) -> MotionHandle:
        """Drive the hand motor to ``open_angle`` rad (HSR: 1.2 fully open, 0 closed), clamped to
        ``description.gripper``'s range, in ``motion_time`` s. Succeeds when it arrives or stalls
        on an object."""
        ...

    def apply_force(self, effort: float, delicate: bool = False) -> MotionHandle:
        """Close with ``effort`` N. Succeeds when the fingers stall on an object (a grasp);
        fails with ``"empty"`` if they close fully on nothing."""
        ...

    def get_distance(self) -> float:
        """Finger-tip distance in metres (the opening)."""
        ...

    @property
    def opening(self) -> float:
        """Same as :meth:`get_distance`."""
        ...

    @property
    def grasp_detected(self) -> bool:
        """What the hand measures, as a real one would: after a close (``apply_force`` or a closing
        ``command``) has finished, the finger gap stayed open short of where the fingers were sent
        (they stalled on something). Never contact points or an object's pose: whether an object
        really is in the hand is ground truth (the simulator's ``backend.oracle.held_object()``)."""
        ...

    def is_moving(self) -> bool: ...


@runtime_checkable
class Suction(Protocol):
    """The suction nozzle on the HSR's left finger (``hsrb_interface`` ``suction``)."""

    def command(self, command: bool) -> MotionHandle:
        """Turn the vacuum on or off; the handle succeeds once the pump state changed."""
        ...

    @property
    def pressure_sensor(self) -> bool:
        """True while the nozzle holds something (vacuum built up)."""
        ...

    @property
    def holding(self) -> bool:
        """Same as :attr:`pressure_sensor`."""
        ...


@runtime_checkable
class Head(Protocol):
    """The pan/tilt head that carries the HSR's RGB-D camera."""

    @property
    def pan(self) -> float: ...

    @property
    def tilt(self) -> float:
        """Radians, negative looks down (HSR ``head_tilt_joint``)."""
        ...

    def move_to(self, pan: float, tilt: float) -> MotionHandle:
        """Start moving to the angles, clipped to the joint limits."""
        ...

    def look_at(self, point: Sequence[float], ref_frame_id: str = "map") -> MotionHandle:
        """Point the head camera's optical axis at ``point`` (xyz), like ``whole_body.gaze_point``;
        angles are clipped to the limits (the handle still succeeds, as on the HSR)."""
        ...


@runtime_checkable
class RGBDCamera(Protocol):
    """A registered RGB-D camera (HSR head Xtion; MSR-1 wrist camera)."""

    @property
    def name(self) -> str: ...

    @property
    def frame_id(self) -> str:
        """The URDF link of the optical frame."""
        ...

    @property
    def intrinsics(self) -> CameraIntrinsics: ...

    def capture(self) -> RGBDImage:
        """Render (or read) one colour + depth pair now. Instantaneous in simulated time."""
        ...

    def pose(self) -> np.ndarray:
        """The optical frame in ``map``, 4x4."""
        ...


@runtime_checkable
class Lidar(Protocol):
    """The 2-D base laser (HSR Hokuyo ``base_scan``)."""

    @property
    def frame_id(self) -> str: ...

    def scan(self) -> LaserScan:
        """One sweep now (simulated ray casts)."""
        ...


@runtime_checkable
class ForceTorque(Protocol):
    """The wrist force-torque sensor (``hsrb_interface`` ``wrist_wrench``)."""

    @property
    def wrench(self) -> Wrench:
        """The reading minus the offset stored by :meth:`reset`."""
        ...

    @property
    def raw(self) -> Wrench: ...

    def reset(self) -> None:
        """Zero the sensor at the current reading (before a contact task)."""
        ...


@runtime_checkable
class Imu(Protocol):
    """The base's inertial measurement unit (``hsrb_interface`` ``base_imu``): yaw rate and
    linear acceleration, with white noise and a wandering bias, sampled once per tick."""

    @property
    def frame_id(self) -> str: ...

    @property
    def data(self) -> ImuReading:
        """The latest sample (``hsrb_interface``'s ``IMU.data``)."""
        ...

    @property
    def yaw_rate(self) -> float:
        """rad/s about the base's z axis (``data.angular_velocity[2]``)."""
        ...

    @property
    def linear_acceleration(self) -> tuple[float, float, float]:
        """m/s^2 in the IMU frame (specific force, gravity included)."""
        ...


@runtime_checkable
class Speech(Protocol):
    """Speech out (``hsrb_interface`` ``default_tts``) and in (:meth:`heard`: text)."""

    def say(self, text: str) -> MotionHandle:
        """Start speaking; the handle succeeds when the utterance is over (the simulator
        takes a duration proportional to its length and records the text)."""
        ...

    def heard(self) -> str | None:
        """Speech in: the next utterance heard since the last call, as text, or None.

        The default input is typed or simulated text (a simulated person's reply); an offline
        recogniser is a plug-in of the same call. Utterances are queued in the order heard."""
        ...


# ---------------------------------------------------------------------------------------------
# Missing parts and the robot
# ---------------------------------------------------------------------------------------------

PARTS: tuple[str, ...] = (
    "base",
    "arm",
    "gripper",
    "suction",
    "head",
    "head_camera",
    "camera",
    "lidar",
    "wrist_ft",
    "speech",
    "imu",
)
"""The part names ``Robot.has`` and ``Robot.part`` accept."""


class MissingPartError(NotAvailable, AttributeError):
    """Using a part the robot lacks. A :class:`NotAvailable` (the CLI prints it as one line with a
    hint) that is also an ``AttributeError``, so ``hasattr(robot.suction, "command")`` is False
    and ``copy``/``getattr(..., default)`` behave as with any missing attribute."""


class MissingPart:
    """Stands in for a part the robot does not have.

    Falsy (``if robot.suction:`` reads like a ``None`` check), and every attribute access raises
    :class:`NotAvailable` naming the robot, the part and why, so a skill that needs the part
    fails with that reason rather than an ``AttributeError``.
    """

    __slots__ = ("robot_name", "part_name", "reason")

    def __init__(self, robot_name: str, part_name: str, reason: str = "") -> None:
        object.__setattr__(self, "robot_name", robot_name)
        object.__setattr__(self, "part_name", part_name)
        object.__setattr__(self, "reason", reason)

    def __bool__(self) -> bool:
        return False

    def __getattr__(self, attr: str) -> Any:
        if attr.startswith("__"):
            raise AttributeError(attr)
        raise self.error()

    def error(self) -> NotAvailable:
        why = f" ({self.reason})" if self.reason else ""
        return MissingPartError(
            f"robot {self.robot_name!r} has no {self.part_name}{why}",
            hint=f"check robot.has({self.part_name!r}) before using it, or run with a robot that has one",
            reference="missing-part",
        )

    def __repr__(self) -> str:
        return f"MissingPart({self.robot_name!r}, {self.part_name!r})"


@runtime_checkable
class Robot(Protocol):
    """A robot as skills see it: its parts and its description.

    ``head_camera`` is the HSR's head RGB-D camera; ``camera`` is the robot's main RGB-D camera
    for perception (HSR: the head camera; MSR-1: the wrist camera); ``cameras`` maps every
    camera's name to it. A part the robot lacks is a :class:`MissingPart`.
    ``description`` is the :class:`robots.description.RobotDescription` (kinematics, limits,
    sensor mounts).
    """

    name: str
    description: Any
    base: MobileBase
    arm: Arm
    gripper: Gripper
    suction: Suction
    head: Head
    head_camera: RGBDCamera
    camera: RGBDCamera
    cameras: Mapping[str, RGBDCamera]
    lidar: Lidar
    wrist_ft: ForceTorque
    speech: Speech
    imu: Imu
    map_path: Any
    """The map file the robot's localiser uses (the map server's map on a real robot), or None:
    planners must plan on the map the robot localises in."""

    def has(self, part: str) -> bool: ...

    def part(self, part: str) -> Any:
        """The part, or raise :class:`NotAvailable` if the robot lacks it."""
        ...


class RobotBase:
    """Shared implementation of :meth:`Robot.has` and :meth:`Robot.part` for backends.

    A backend subclasses this, sets ``name``/``description`` and assigns its parts; parts left
    unassigned become :class:`MissingPart` with the reason in ``missing_reasons``.
    """

    name: str = "robot"
    description: Any = None
    map_path: Any = None
    missing_reasons: Mapping[str, str] = {}

    def __getattr__(self, attr: str) -> Any:
        # only reached for attributes never assigned: a part this robot does not have
        if attr in PARTS:
            return MissingPart(self.name, attr, self.missing_reasons.get(attr, ""))
        raise AttributeError(attr)

    def has(self, part: str) -> bool:
        if part not in PARTS:
            raise NotAvailable(f"unknown robot part {part!r}", hint=f"known parts: {', '.join(PARTS)}")
        return not isinstance(getattr(self, part), MissingPart)

    def part(self, part: str) -> Any:
        if not self.has(part):
            raise getattr(self, part).error()
        return getattr(self, part)


__all__ = [
    "ActionHandle",
    "ActionStatus",
    "Arm",
    "CameraIntrinsics",
    "ForceTorque",
    "Gripper",
    "Head",
    "Imu",
    "ImuReading",
    "JointState",
    "LaserScan",
    "Lidar",
    "LocalisationStatus",
    "MissingPart",
    "MissingPartError",
    "MobileBase",
    "MotionHandle",
    "PARTS",
    "Pose2D",
    "RGBDCamera",
    "RGBDImage",
    "Robot",
    "RobotBase",
    "Speech",
    "Suction",
    "Wrench",
    "normalize_angle",
]
