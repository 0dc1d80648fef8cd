"""The home in PyBullet: build a validated world, drive its articulations, check its start state.

``SimWorld`` loads the floor and walls, every piece of furniture (URDF of primitives, fixed to
the floor), the hinged doors, the objects (free rigid bodies with the library's mass and friction)
and the people (kinematic articulated bodies), and then runs the furniture's own mechanics before
every physics step:

* a hinged door is **latched** (its hinge held at zero) while it is closed and its lever is turned
  less than ``latch_angle_deg``; the lever is a joint with a return spring (torque -k q - c q');
* a refrigerator door has a **magnetic closure**: a restoring torque that grows as the door comes
  within a few degrees of closed, nothing beyond;
* drawers slide on prismatic joints with Coulomb-like friction (a velocity motor of small force).

:func:`check_world` builds a world headless and reports any object that starts inside another
body as a located problem naming both. This is the only module family, with ``sim.backend``, that
imports pybullet.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import pybullet as pb
from pybullet_utils.bullet_client import BulletClient

from engine.errors import SourceErrors
from sim.objects import object_links
from sim.quiet import quiet_stdout  # the one implementation; sim modules and tests import it from here
from sim.people import R_ELBOW, Walker, base_height, gesture_angles, posed_links
from sim.urdfgen import write_urdf
from sim.worlds.layout import LinkSpec, Part, PieceSpec
from sim.worlds.loader import World, seat_height

PHYSICS_HZ = 240.0
SOLVER_ITERATIONS = 30
"""Fewer than PyBullet's 50: resting stacks and grasps stay stable at 240 Hz, and a tick costs less."""


@dataclass
class LeverDoor:
    """A hinged door latched until its spring-returned lever is turned past the latch angle."""

    body: int
    hinge: int
    lever: int | None
    latch_angle: float
    spring: float
    friction: float
    name: str
    latched: bool = True

    def setup(self, pc: BulletClient) -> None:
        if self.lever is not None:
            # The return spring: a position motor towards 0 whose torque saturates at `spring` N m,
            # so a hand pressing harder turns the lever and letting go returns it.
            pc.setJointMotorControl2(self.body, self.lever, pb.POSITION_CONTROL, targetPosition=0.0,
                                     force=self.spring, positionGain=0.3, velocityGain=1.0)
        self.before_tick(pc)

    def before_tick(self, pc: BulletClient) -> None:
        q = pc.getJointState(self.body, self.hinge)[0]
        lever = pc.getJointState(self.body, self.lever)[0] if self.lever is not None else math.inf
        # The bolt catches only when the leaf is (nearly) shut and the lever is up.
        was = self.latched
        if lever >= self.latch_angle:
            self.latched = False
        elif q < 0.02:
            self.latched = True
        if self.latched != was or not hasattr(self, "_set"):
            self._set = True
            force = 5000.0 if self.latched else self.friction
            pc.setJointMotorControl2(self.body, self.hinge, pb.VELOCITY_CONTROL, targetVelocity=0.0, force=force)

    def angles(self, pc: BulletClient) -> tuple[float, float]:
        hinge = pc.getJointState(self.body, self.hinge)[0]
        lever = pc.getJointState(self.body, self.lever)[0] if self.lever is not None else 0.0
        return hinge, lever


@dataclass
class MagneticDoor:
    """A refrigerator door: a magnetic seal pulls it shut within ``zone`` rad of closed."""

    body: int
    joint: int
    name: str
    strength: float = 3.0  # N m at closed
    zone: float = math.radians(8.0)
    damping: float = 0.3  # N m of hinge friction outside the seal's zone

    def setup(self, pc: BulletClient) -> None:
        self._in_zone: bool | None = None
        self.before_tick(pc)

    def before_tick(self, pc: BulletClient) -> None:
        # Within the zone the seal pulls the door shut (a saturating spring to 0); beyond it the
        # door swings freely against hinge friction. Switched once per tick, not per physics step.
        q = pc.getJointState(self.body, self.joint)[0]
        in_zone = q < self.zone
        if in_zone != self._in_zone:
            self._in_zone = in_zone
            if in_zone:
                pc.setJointMotorControl2(self.body, self.joint, pb.POSITION_CONTROL, targetPosition=0.0,
                                         force=self.strength, positionGain=0.5, velocityGain=1.0)
            else:
                pc.setJointMotorControl2(self.body, self.joint, pb.VELOCITY_CONTROL, targetVelocity=0.0, force=self.damping)


@dataclass
class Drawer:
    body: int
    joint: int
    name: str
    friction: float = 3.0  # N

    def setup(self, pc: BulletClient) -> None:
        pc.setJointMotorControl2(self.body, self.joint, pb.VELOCITY_CONTROL, targetVelocity=0.0, force=self.friction)

    def before_tick(self, pc: BulletClient) -> None:  # the motor setting persists
        pass


@dataclass
class PersonBody:
    body: int
    spec: object
    walker: Walker
    seat: float


@dataclass
class SimWorld:
    """The built world inside one PyBullet client."""

    world: World
    pc: BulletClient
    names: dict[int, str] = field(default_factory=dict)
    objects: dict[str, int] = field(default_factory=dict)
    pieces: dict[str, int] = field(default_factory=dict)
    doors: dict[str, LeverDoor] = field(default_factory=dict)
    drawers: dict[str, Drawer] = field(default_factory=dict)
    fridge_doors: dict[str, MagneticDoor] = field(default_factory=dict)
    people: dict[str, PersonBody] = field(default_factory=dict)
    house: int = -1
    _tmp: tempfile.TemporaryDirectory | None = None

    @classmethod
    def build(cls, world: World, pc: BulletClient, with_people: bool = True) -> "SimWorld":
        self = cls(world, pc)
        self._tmp = tempfile.TemporaryDirectory(prefix="homebot-world-")
        tmp = Path(self._tmp.name)
        pc.setGravity(0, 0, -9.81)
        pc.setPhysicsEngineParameter(fixedTimeStep=1.0 / PHYSICS_HZ, numSolverIterations=SOLVER_ITERATIONS)
        plan = world.geometry.floorplan
        house_parts = []
        for r in plan.rooms.values():
            cx, cy = (r.min[0] + r.max[0]) / 2, (r.min[1] + r.max[1]) / 2
            hx, hy = (r.max[0] - r.min[0]) / 2 + plan.wall_thickness / 2, (r.max[1] - r.min[1]) / 2 + plan.wall_thickness / 2
            house_parts.append(Part("box", (cx, cy, -0.05), (hx, hy, 0.05), plan.floor_colour))
        for w in world.walls:
            house_parts.append(Part("box", (w.cx, w.cy, w.z0 + w.hz), (w.hx, w.hy, w.hz), plan.wall_colour))
        # Static things are plain static rigid bodies (maximal coordinates): a fixed multibody is
        # not "static" to Bullet's island builder and would keep every resting object awake.
        self.house = self._load(tmp, "house", [LinkSpec("house", house_parts)], (0, 0, 0), 0.0, "house", maximal=True)
        for spec in world.pieces.values():
            bid = self._load(tmp, f"piece_{spec.name}", spec.links, (spec.x, spec.y, 0.0), spec.yaw, spec.name,
                             maximal=len(spec.links) == 1)
            self.pieces[spec.name] = bid
            self._articulations(bid, spec)
        for spec in world.doors:
            bid = self._load(tmp, f"door_{spec.name}", spec.links, (spec.x, spec.y, 0.0), spec.yaw, spec.name)
            self.pieces[spec.name] = bid
            self._articulations(bid, spec)
        for o in world.objects:
            # free objects as plain rigid bodies (maximal coordinates): they rest, sleep and cost
            # a tenth of a one-link multibody in contact
            bid = self._load(tmp, f"object_{o.name}", object_links(o.model), (o.x, o.y, o.z), o.yaw, o.name, fixed=False,
                             maximal=True)
            pc.changeDynamics(bid, -1, lateralFriction=o.model.friction, rollingFriction=0.0005, spinningFriction=0.001,
                              restitution=0.0, linearDamping=0.04, angularDamping=0.04,
                              activationState=pb.ACTIVATION_STATE_ENABLE_SLEEPING)
            self.objects[o.name] = bid
        if with_people:
            for person in world.geometry.people:
                self._person(tmp, person)
        for art in self._all_articulations():
            art.setup(pc)
        return self

    def _load(self, tmp: Path, file: str, links: list[LinkSpec], pos: tuple[float, float, float], yaw: float,
              label: str, fixed: bool = True, orn: tuple[float, ...] | None = None, merge: bool = False,
              maximal: bool = False) -> int:
        path = write_urdf(tmp, file, links)
        q = orn if orn is not None else self.pc.getQuaternionFromEuler((0.0, 0.0, yaw))
        flags = pb.URDF_USE_INERTIA_FROM_FILE | (pb.URDF_MERGE_FIXED_LINKS if merge else 0)
        bid = self.pc.loadURDF(str(path), pos, q, useFixedBase=fixed, flags=flags, useMaximalCoordinates=maximal)
        if fixed:
            self.pc.changeDynamics(bid, -1, lateralFriction=0.8)
        self.names[bid] = label
        return bid

    def _articulations(self, bid: int, spec: PieceSpec) -> None:
        roles = {i - 1: link for i, link in enumerate(spec.links) if i > 0}
        lever = next((j for j, link in roles.items() if link.role == "lever"), None)
        for j, link in roles.items():
            if link.role == "door":
                d = next(dw.door for dw in self.world.geometry.floorplan.doorways if (dw.name or "") == spec.name or (dw.door and spec.name.startswith("door ")))
                self.doors[spec.name] = LeverDoor(bid, j, lever, math.radians(d.latch_angle_deg), d.lever_spring, d.hinge_friction, spec.name)
            elif link.role == "drawer":
                self.drawers[f"{spec.name}/{link.name}"] = Drawer(bid, j, f"{spec.name}/{link.name}")
            elif link.role == "fridge_door":
                self.fridge_doors[spec.name] = MagneticDoor(bid, j, spec.name)
            self.pc.changeDynamics(bid, j, lateralFriction=0.8)

    def _person(self, tmp: Path, person) -> None:  # type: ignore[no-untyped-def]
        links = posed_links(person)
        seat = seat_height(self.world, person.seat)
        walker = Walker(person)
        x, y, yaw = person.pose[0], person.pose[1], math.radians(person.pose[2])
        bid = self._load(tmp, f"person_{person.name}", links, (x, y, base_height(person, seat)), yaw, f"person {person.name}",
                         orn=self._person_orn(person, yaw), merge=True)
        for j in range(self.pc.getNumJoints(bid)):
            self.pc.setJointMotorControl2(bid, j, pb.VELOCITY_CONTROL, force=0.0)
        self.people[person.name] = PersonBody(bid, person, walker, seat)
        self._pose_person(self.people[person.name], 0.0)

    def _person_orn(self, person, yaw: float) -> tuple[float, ...]:  # type: ignore[no-untyped-def]
        if person.posture == "lying":
            rz = self.pc.getQuaternionFromEuler((0, 0, yaw))
            ry = self.pc.getQuaternionFromEuler((0, -math.pi / 2, 0))
            return self.pc.multiplyTransforms((0, 0, 0), rz, (0, 0, 0), ry)[1]
        return self.pc.getQuaternionFromEuler((0, 0, yaw))

    def _pose_person(self, pb_person: PersonBody, t: float, robot_xy: tuple[float, float] | None = None,
                     clearance: float = 0.0) -> None:
        p = pb_person.spec
        walking = pb_person.walker.active
        if p.gesture == "waving" and self.pc.getNumJoints(pb_person.body) > 0:
            self.pc.resetJointState(pb_person.body, 0, gesture_angles(p, t)[R_ELBOW])
        if walking:
            w = pb_person.walker
            x, y, yaw = w.at(t - w.held)
            if robot_xy is not None and clearance > 0.0 and w.last_t is not None:
                (cx, cy, _z), _ = self.pc.getBasePositionAndOrientation(pb_person.body)
                d_next, d_now = math.dist((x, y), robot_xy), math.dist((cx, cy), robot_xy)
                if d_next < clearance and d_next < d_now:
                    # the way is taken by the robot: wait (the walk's clock stops) rather than step into it
                    w.held += t - w.last_t
                    w.last_t = t
                    return
            w.last_t = t
            self.pc.resetBasePositionAndOrientation(pb_person.body, (x, y, base_height(p, pb_person.seat)), self._person_orn(p, yaw))

    # ------------------------------------------------------------------------------------
    def _all_articulations(self) -> list:
        return [*self.doors.values(), *self.drawers.values(), *self.fridge_doors.values()]

    def before_tick(self) -> None:
        """Update the latches and seals from the joint states (once per control tick)."""
        for art in self.doors.values():
            art.before_tick(self.pc)
        for art in self.fridge_doors.values():
            art.before_tick(self.pc)

    def animate(self, t: float, robot_xy: tuple[float, float] | None = None, clearance: float = 0.0) -> None:
        """Kinematic motion of people (gestures, walks) at simulated time ``t``, once per tick.

        A walking person whose next step would come within ``clearance`` of the robot's centre
        (``robot_xy``) waits until the way is free, as a person would: a kinematic walk went
        straight through the robot and shoved it 5 cm at 390 N as it stood at its goal (tour
        seed 1, the coffee table: the leg was judged 5.02 cm off)."""
        for person in self.people.values():
            if person.walker.active or person.spec.gesture == "waving":
                self._pose_person(person, t, robot_xy, clearance)

    def contact_problems(self) -> list:
        """Objects that start inside another body (penetration deeper than 5 mm), named both ways."""
        self.pc.performCollisionDetection()
        problems = []
        index = {pl.object: i for i, pl in enumerate(self.world.geometry.placements)}
        seen: set[tuple[int, int]] = set()
        for name, bid in self.objects.items():
            for c in self.pc.getContactPoints(bodyA=bid):
                other = c[2]
                if c[8] < -0.005 and (other, bid) not in seen:
                    seen.add((bid, other))
                    other_name = self.names.get(other, f"body {other}")
                    at = ("placements", index[name]) if name in index else ("placements",)
                    doc = self.world.doc
                    if doc is not None:
                        problems.append(doc.problem(at, f"{name!r} starts inside {other_name!r} ({-c[8] * 1000:.0f} mm deep)",
                                                    "move it: choose another surface, `at` offset or pose"))
        return problems

    def close(self) -> None:
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None


def check_world(world: World) -> None:
    """Build ``world`` headless and raise :class:`SourceErrors` if any object starts inside a body."""
    with quiet_stdout():
        pc = BulletClient(connection_mode=pb.DIRECT)
        try:
            sim = SimWorld.build(world, pc)
            problems = sim.contact_problems()
            sim.close()
        finally:
            pc.disconnect()
    if problems:
        raise SourceErrors(problems)
