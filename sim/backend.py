"""The PyBullet backend of the HAL: ``create_backend(robot=, world=, seed=, gui=, record=)``.

The simulation advances only in :meth:`SimBackend.step`: the robot's controllers run once, the
furniture's latches and seals are updated, and then ``round(dt * 240)`` physics steps of 1/240 s
run. Nothing depends on wall time, so one seed gives one trace. DIRECT (headless) by default;
``gui=True`` opens the PyBullet window; ``record=DIR`` writes a third-person view and the robot's
camera as PNG frames (10 per simulated second) and, at close, an MP4 of each.

Ground truth for tests and for explicitly named oracles lives in :class:`Oracle`
(``backend.oracle``): object poses, joint angles of doors and drawers, segmentation masks.
"""

from __future__ import annotations

import contextlib
import functools
import math
import os
import weakref
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pybullet as pb
from pybullet_utils.bullet_client import BulletClient

from engine.errors import HomebotError, SourceErrors
from robots.hal import Pose2D, RGBDImage
from robots.localisation.maps import world_map_path
from sim.render_worker import build_copy
from sim.robot import SimRobot
from sim.sensors import load_renderer, pose_matrix, release_copies, render, set_copy
from sim.world import PHYSICS_HZ, SimWorld, quiet_stdout
from sim.worlds import DEFAULT_WORLD
from sim.worlds.loader import World, load_world

PERSON_CLEARANCE = 0.3
"""How far (m) beyond the robot's footprint radius a walking person's centre keeps from the robot's
centre: their half-width (~0.25 m) and a few centimetres (``SimWorld.animate``)."""


def _say_to_stderr(line: str) -> None:
    """Speech goes to stderr: stdout belongs to the run's live view or its JSON Lines."""
    import sys

    print(line, file=sys.stderr)


class Oracle:
    """Ground truth, by name, for tests, benchmarks and skills that say they cheat."""

    def __init__(self, backend: "SimBackend") -> None:
        self._b = backend

    def object_pose(self, name: str) -> np.ndarray:
        bid = self._b.world.objects[name]
        return pose_matrix(*self._b.pc.getBasePositionAndOrientation(bid))

    def door_angles(self, name: str) -> tuple[float, float]:
        """(hinge, lever) angles in radians of a hinged door."""
        return self._b.world.doors[name].angles(self._b.pc)

    def drawer_opening(self, key: str) -> float:
        d = self._b.world.drawers[key]
        return self._b.pc.getJointState(d.body, d.joint)[0]

    def fridge_angle(self, name: str) -> float:
        d = self._b.world.fridge_doors[name]
        return self._b.pc.getJointState(d.body, d.joint)[0]

    def held_object(self) -> str | None:
        """The object the robot's hand truly holds (its hold, or both fingers squeezing it with its
        centre between the pads), by name; None for an empty hand. For judges, staging and the
        simulated people: the HAL's ``gripper.grasp_detected`` is only what the hand measures."""
        gripper = getattr(self._b.robot, "gripper", None)
        bid = gripper.held_body() if gripper is not None else None
        if bid is None:
            return None
        return next((n for n, b in self._b.world.objects.items() if b == bid), None)

    def in_hand(self, name: str) -> bool:
        """Whether ``name`` is the object the robot's hand truly holds (:meth:`held_object`)."""
        return self.held_object() == name

    def segmentation(self, camera: str | None = None) -> RGBDImage:
        """A capture with per-pixel body ids; ``names`` maps ids to object/furniture names."""
        robot = self._b.robot
        cam = robot.cameras[camera] if camera else robot.camera
        return cam.capture_with_segmentation()

    @property
    def names(self) -> dict[int, str]:
        return dict(self._b.world.names)

    def robot_pose(self) -> Pose2D:
        """The robot's true base pose (``robot.base.pose`` is only what the robot believes)."""
        return self._b.robot.base.true_pose()

    def localisation_error(self) -> tuple[float, float]:
        """(metres, radians) between the robot's estimate and its true pose."""
        t, e = self.robot_pose(), self._b.robot.base.pose
        return math.hypot(e.x - t.x, e.y - t.y), abs((e.yaw - t.yaw + math.pi) % (2 * math.pi) - math.pi)

    def set_door(self, name: str, open: bool, wedged: bool = True) -> None:  # noqa: A002
        """Open (unlatched, wide; wedged unless ``wedged=False``) or close (latched) a hinged door."""
        self._b.set_door(name, open, wedged)

    def occupancy_slice(self, origin: tuple[float, float], resolution: float, shape: tuple[int, int],
                        z: float | None = None) -> np.ndarray:
        """True occupancy of map cells at the lidar's height (default), for scoring built maps
        (:func:`sim.truth.occupancy_slice`)."""
        from sim.truth import lidar_height, occupancy_slice

        return occupancy_slice(self._b, origin, resolution, shape, lidar_height(self._b) if z is None else z)

    def teleport_robot(self, pose: Pose2D) -> None:
        """Kidnap the robot: put it at ``pose`` without its odometry or localiser noticing."""
        self._b.robot.base.teleport(pose)


class SimBackend:
    """One robot in one world inside its own PyBullet client.

    Options beyond the contract: ``people=False`` leaves the people out, ``egl=False`` forces the
    TinyRenderer, ``start=(x, y, yaw_deg)`` overrides the world's ``robot_start``, ``echo`` is
    where speech is printed (None: silent), ``ideal_sensors=True`` turns off every sensor noise
    model (as the world file's or the robot file's ``ideal_sensors: true`` do).

    Localisation: the robot's localiser runs on ``map`` (a map_server YAML; default the world's
    map, :func:`robots.localisation.world_map_path`) from ``initial_pose`` (``(x, y, yaw_deg)``,
    ``"unknown"`` for a global localisation; default: where the robot starts, amcl's initial
    pose). ``open_doors=("bedroom door",)`` starts those hinged doors wide open and unlatched.
    """

    def __init__(self, robot: str = "hsr", world: str | Path | World = DEFAULT_WORLD, seed: int = 0, gui: bool = False,
                 record: str | Path | None = None, people: bool = True, echo: Any = _say_to_stderr, egl: bool = True,
                 start: tuple[float, float, float] | None = None, ideal_sensors: bool = False,
                 initial_pose: tuple[float, float, float] | str | None = None, open_doors: Sequence[str] = (),
                 map: str | Path | None = None) -> None:  # noqa: A002 - the name users know from map_server
        from robots import load_robot

        self.seed = int(seed)
        self.time = 0.0
        self.ticks = 0
        description = load_robot(robot)
        self.spec = world if isinstance(world, World) else load_world(world, seed=self.seed)
        self.world_path: Path | None = self.spec.path
        if gui and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) and os.name == "posix":
            raise HomebotError("--gui needs a display, and this session has none (DISPLAY is not set)",
                               hint="run without --gui (headless), or use --record DIR to get a video of the run")
        with quiet_stdout():
            self.pc = BulletClient(connection_mode=pb.GUI if gui else pb.DIRECT)
            if gui:
                self.pc.configureDebugVisualizer(pb.COV_ENABLE_GUI, 0)
            self.renderer, self.renderer_name = load_renderer(self.pc, prefer_egl=egl)
            if self.renderer_name == "egl":  # the plugin prints its GL vendor at the first frame
                view = pb.computeViewMatrix((0, 0, 1), (1, 0, 1), (0, 0, 1))
                proj = pb.computeProjectionMatrixFOV(60, 1.0, 0.1, 10)
                self.pc.getCameraImage(16, 16, view, proj, renderer=self.renderer, flags=pb.ER_NO_SEGMENTATION_MASK)
            self.world = SimWorld.build(self.spec, self.pc, with_people=people)
            problems = self.world.contact_problems()  # nothing may start inside another body
            if problems:
                self.world.close()
                self.pc.disconnect()
                raise SourceErrors(problems)
            sx, sy, syaw = start if start is not None else self.spec.geometry.robot_start  # yaw in degrees
            movable = list(self.world.objects.values())
            out = Path(record) if record else None
            if out is not None:
                out.mkdir(parents=True, exist_ok=True)
            self.robot = SimRobot(self.pc, description, self._now, Pose2D(sx, sy, math.radians(syaw)), self.renderer,
                                  self.seed, lambda: movable, out, echo,
                                  ideal_sensors=bool(ideal_sensors or self.spec.geometry.ideal_sensors))
        self.world.names[self.robot.body] = f"robot {description.name}"
        # a camera rendered from another thread draws in that thread's copy of the world (sim/sensors.py)
        set_copy(self.pc, functools.partial(_world_copy, weakref.ref(self), str(description.urdf())))
        self._open_doors(open_doors)
        self.map_path = Path(map) if map is not None else world_map_path(self.world_path)
        self.robot.map_path = self.map_path if self.map_path is not None and self.map_path.is_file() else None
        self.robot.use_map(self._localisation_map(), self._initial_pose(initial_pose, (sx, sy, syaw)))
        self.oracle = Oracle(self)
        from sim.oracle_skills import register

        register(self)
        from sim.people_agents import PeopleAgents  # the people hear, answer, follow and take things

        self.agents = PeopleAgents(self, self.seed)
        self.record_dir = Path(record) if record else None
        self._frames = 0
        self._next_frame = 0.0
        self._closed = False
        for _ in range(int(0.25 * PHYSICS_HZ)):  # let objects settle before the first tick
            self.world.before_tick()
            self.robot.control(0.0, 1.0 / PHYSICS_HZ)
            self.pc.stepSimulation()
        self.robot.after_tick()
        # objects at rest go to sleep (Bullet wakes them when anything touches them): a home full
        # of things standing on shelves then costs nothing until the robot handles one
        for bid in self.world.objects.values():
            self.pc.changeDynamics(bid, -1, activationState=pb.ACTIVATION_STATE_SLEEP)

    def _now(self) -> float:
        return self.time

    def open_doors(self, names: Sequence[str] | None = None) -> list[str]:
        """Open hinged doors wide (None: every one), e.g. to build a map of the rooms behind them;
        returns their names."""
        names = sorted(self.world.doors) if names is None else list(names)
        self._open_doors(names)
        return names

    def _open_doors(self, names: Sequence[str]) -> None:
        for name in names:
            self.set_door(name, True)

    def set_door(self, name: str, open: bool, wedged: bool = True) -> None:  # noqa: A002 - reads as the door's state
        """Swing a hinged door wide open (unlatched) or shut (latched): a stage hand's move, for
        tests and acceptance runs (the robot has to open doors itself otherwise). An open door is
        wedged (held, so a brush of the robot does not swing it into the doorway) unless
        ``wedged=False``: then only its hinge friction holds it, as for a door a robot must close."""
        door = self.world.doors.get(name)
        if door is None:
            raise HomebotError(f"no hinged door {name!r} in world {self.spec.name!r}",
                               hint=f"doors: {', '.join(sorted(self.world.doors)) or 'none'}")
        upper = self.pc.getJointInfo(door.body, door.hinge)[9]
        # open: about 86 degrees into the room (wider, the leaf meets the jamb and bounces back),
        # wedged there so a brush of the robot does not swing it into the doorway
        self.pc.resetJointState(door.body, door.hinge, min(1.5, 0.86 * upper) if open else 0.0, 0.0)
        door.latched = not open
        force = door.friction if open and not wedged else 5000.0
        self.pc.setJointMotorControl2(door.body, door.hinge, pb.VELOCITY_CONTROL, targetVelocity=0.0, force=force)

    def _localisation_map(self):  # type: ignore[no-untyped-def]
        """The occupancy grid the robot localises in, or None (dead reckoning) when there is none."""
        if self.map_path is None or not self.map_path.is_file():
            return None
        from robots.localisation.maps import load_localisation_map  # sim never imports skills

        return load_localisation_map(self.map_path)

    @staticmethod
    def _initial_pose(option, start: tuple[float, float, float]) -> Pose2D | None:  # type: ignore[no-untyped-def]
        if option is None:
            option = start
        if isinstance(option, str):
            if option.strip().lower() == "unknown":
                return None
            raise HomebotError(f"initial pose {option!r} is neither x,y,yaw_deg nor 'unknown'",
                               hint="e.g. --initial-pose 4.5,2,90 or --initial-pose unknown")
        x, y, yaw = (float(v) for v in option)
        return Pose2D(x, y, math.radians(yaw))

    def trace_fields(self) -> dict[str, Any]:
        """Per-tick trace fields: the robot's estimate and, under its own key, the truth."""
        st = self.robot.base.localisation
        t = self.oracle.robot_pose()
        r4 = lambda v: round(float(v), 4)  # noqa: E731
        return {"estimate": {"pose": [r4(st.pose.x), r4(st.pose.y), r4(st.pose.yaw)], "std_xy": r4(st.std_xy),
                             "std_yaw": r4(st.std_yaw), "state": st.state, "consistency": r4(st.consistency)},
                "oracle": {"pose": [r4(t.x), r4(t.y), r4(t.yaw)]}}

    def step(self, dt: float) -> None:
        """Advance the world by ``dt`` seconds of simulated time (the only way it advances)."""
        if self._closed:
            raise HomebotError("the simulation backend is closed")
        n = max(1, int(round(dt * PHYSICS_HZ)))
        self.robot.control(self.time, dt)
        self.world.before_tick()
        for _ in range(n):
            self.pc.stepSimulation()
        self.time += n / PHYSICS_HZ
        self.ticks += 1
        rp = self.oracle.robot_pose()  # the simulated people see where the robot truly is
        self.world.animate(self.time, (rp.x, rp.y), self.robot.description.footprint_radius + PERSON_CLEARANCE)
        self.agents.step(self.time, dt)
        self.robot.after_tick()
        if self.record_dir is not None and self.time + 1e-9 >= self._next_frame:
            self._record_frame()
            self._next_frame += 0.1

    # -- recording -------------------------------------------------------------------------
    def third_person_view(self, width: int = 640, height: int = 480) -> np.ndarray:
        """An RGB image from up to 2.5 m behind and 1.9 m above the robot, looking at it; pulled in
        front of a wall that would stand between the camera and the robot."""
        from robots.hal import CameraIntrinsics

        p = self.robot.base.true_pose()
        eye = np.array([p.x - 2.5 * math.cos(p.yaw), p.y - 2.5 * math.sin(p.yaw), 1.9])
        target = np.array([p.x, p.y, 0.7])
        head = np.array([p.x, p.y, 1.9])
        hit = self.pc.rayTest(head.tolist(), eye.tolist())[0]
        if hit[0] >= 0 and hit[0] != self.robot.body:
            eye = head + max(hit[2] - 0.08, 0.1) * (eye - head)
        z = (target - eye) / np.linalg.norm(target - eye)
        x = np.cross(z, [0, 0, 1.0])
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        T = np.eye(4)
        T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, eye
        rgb, _, _ = render(self.pc, T, CameraIntrinsics.from_fov(width, height, math.radians(70)), 0.05, 30.0, self.renderer)
        return rgb

    def _record_frame(self) -> None:
        import cv2

        assert self.record_dir is not None
        third = self.third_person_view()
        cam = self.robot.camera.capture().rgb
        cv2.imwrite(str(self.record_dir / f"third_{self._frames:05d}.png"), cv2.cvtColor(third, cv2.COLOR_RGB2BGR))
        cv2.imwrite(str(self.record_dir / f"camera_{self._frames:05d}.png"), cv2.cvtColor(cam, cv2.COLOR_RGB2BGR))
        self._frames += 1

    def _write_videos(self) -> None:
        import cv2

        assert self.record_dir is not None
        for kind in ("third", "camera"):
            frames = sorted(self.record_dir.glob(f"{kind}_*.png"))
            if not frames:
                continue
            first = cv2.imread(str(frames[0]))
            h, w = first.shape[:2]
            writer = cv2.VideoWriter(str(self.record_dir / f"{kind}.mp4"), cv2.VideoWriter_fourcc(*"mp4v"), 10.0, (w, h))
            for f in frames:
                writer.write(cv2.imread(str(f)))
            writer.release()

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self.record_dir is not None:
            self._write_videos()
        self.world.close()
        release_copies(self.pc)
        with contextlib.suppress(Exception), quiet_stdout():
            self.pc.disconnect()


def _world_copy(ref: weakref.ref[SimBackend], urdf: str) -> Any:
    """A copy of a backend's world for another thread's renders (held weakly: a backend left
    unclosed can still be collected)."""
    b = ref()
    if b is None:
        raise HomebotError("the simulation backend is gone")
    return build_copy(b.spec, bool(b.world.people), urdf, b.renderer_name == "egl")[0]


def create_backend(robot: str | None = None, world: str | None = None, seed: int = 0, gui: bool = False,
                   record: str | None = None, **options: Any) -> SimBackend:
    """Factory registered as backend ``sim`` (defaults: robot ``hsr``, world ``apartment``)."""
    return SimBackend(robot=robot or "hsr", world=world or DEFAULT_WORLD, seed=seed, gui=gui, record=record, **options)
