"""A simulated person's hand in a hand-over: taking what the robot holds out, giving into the
robot's open hand (Give Me a Hand; the ``hand_over`` and ``take_from_person`` skills).

The hand is part of the simulator, like the people in :mod:`sim.people_agents`: it acts on the
world's truth and the robot learns of it only through its own sensors (the wrist force-torque
sensor feels the pull and the weight, the finger gap what the hand closed on). It holds an object
by a fixed constraint of limited force from the object to a point in the world (the hand), moved
a little every tick, so what it does is physics the robot's hand and wrist take part in:

* **taking** (:meth:`PersonHand.take`): the person waits until an object held in the robot's
  hand is held out within their reach (``REACH`` m of their chest, ``HELD_OUT_Z``-1.4 m up) and has been
  held still there for ``STILL_S``; then their hand closes on it where it is and draws it toward
  them by ``PULL_M`` with a force that builds up to ``PULL_N`` newtons over ``PULL_RISE_S`` (a robot that does not let go keeps it: the
  person lets go again after ``GIVE_UP_S``); once the robot's hand has let go, the object is
  carried to the person's hand point and held there.
* **giving** (:meth:`PersonHand.give`): the person holds the object at their hand point; when
  the robot's hand is open, palm up, within reach and still for ``STILL_S``, they move the object
  over ``PLACE_S`` to just above the palm and let go of it there (it settles in the open hand).

Use :meth:`PersonHand.hook` as a :class:`engine.runner.Runner` hook (once per tick).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

REACH = 0.85
"""How far from their chest (m, horizontally) a person reaches for an object or an open hand."""
STILL_S = 1.2
"""How long (s) what is held out must be still before the person reaches for it."""
PULL_M = 0.12
"""How far (m) the person draws an object toward themselves once they hold it."""
PULL_N = 30.0
"""The most force (N) the person's grip and pull carry."""
PULL_RISE_S = 1.0
"""The pull builds up from nothing to ``PULL_N`` over this long (s)."""
HELD_OUT_Z = 0.8
"""An object is held out to be taken at chest height: above this (m), not carried low past them."""
GIVE_UP_S = 15.0
"""A robot hand that does not let go within this long after the pull keeps the object."""
PLACE_S = 1.0
"""How long (s) the person takes to move an object into the open hand."""


@dataclass
class _Held:
    body: int
    cid: int
    frm: np.ndarray
    to: np.ndarray
    t0: float
    dur: float


class PersonHand:
    """The hand of the world's person ``person`` (a name in the world file's ``people``, or an
    ``(x, y, yaw)`` where a person stands when the world has none)."""

    def __init__(self, backend: Any, person: str | tuple[float, float, float]) -> None:
        self.b = backend
        self.person = person
        self.mode = "idle"  # idle | take | give
        self.obj: str | None = None
        self.held: _Held | None = None
        self.phase = ""  # take: waiting | pulling | carrying | holding; give: holding | placing | given
        self._still_since: float | None = None
        self._last: np.ndarray | None = None
        self.events: list[tuple[float, str]] = []

    # -- where the person is ------------------------------------------------------------------
    def stance(self) -> tuple[float, float, float]:
        if isinstance(self.person, str):
            pbp = self.b.world.people[self.person]
            (x, y, _z), orn = self.b.pc.getBasePositionAndOrientation(pbp.body)
            return x, y, self.b.pc.getEulerFromQuaternion(orn)[2]
        return tuple(float(v) for v in self.person)  # type: ignore[return-value]

    def hand_point(self) -> np.ndarray:
        """Where the person holds what they hold: 0.35 m in front of them at 1.0 m."""
        x, y, yaw = self.stance()
        return np.array([x + 0.35 * math.cos(yaw), y + 0.35 * math.sin(yaw), 1.0])

    def _reachable(self, p: np.ndarray, low: float = 0.6) -> bool:
        x, y, _ = self.stance()
        return math.hypot(p[0] - x, p[1] - y) < REACH and low < p[2] < 1.4

    # -- what the episode asks ----------------------------------------------------------------
    def take(self) -> None:
        """Wait to take whatever the robot holds out within reach."""
        self.mode, self.phase, self._still_since, self._last = "take", "waiting", None, None

    def give(self, name: str) -> None:
        """Hold ``name`` in the hand now, and put it into the robot's open hand held out."""
        self.mode, self.obj, self.phase, self._still_since, self._last = "give", name, "holding", None, None
        bid = self.b.world.objects[name]
        p = self.hand_point()
        self.b.pc.resetBasePositionAndOrientation(bid, p.tolist(), (0.0, 0.0, 0.0, 1.0))
        self.b.pc.resetBaseVelocity(bid, (0, 0, 0), (0, 0, 0))
        self._grip(bid, p, p, 0.0, 0.05)  # held there (kinematically) until it is given

    def holds(self, name: str, tol: float = 0.1) -> bool:
        """Truth for judging: ``name`` is in this person's hand (held by it, at its point)."""
        if self.held is None or self.obj != name or self.phase not in ("holding", "carrying"):
            return False
        p = np.array(self.b.pc.getBasePositionAndOrientation(self.b.world.objects[name])[0])
        return float(np.linalg.norm(p - self.held.to)) < tol

    # -- the hand's physics -------------------------------------------------------------------
    def _grip(self, bid: int, frm: np.ndarray, to: np.ndarray, t: float, dur: float, pull: bool = False) -> None:
        """Close the person's hand on ``bid``. ``pull``: the hand grips it where it is and draws
        it toward ``to`` - a fixed constraint of at most ``PULL_N`` newtons from the object to a
        body without mass or shape at ``to``, so the robot's hand and wrist feel it. Otherwise the
        hand carries it kinematically from ``frm`` to ``to`` over ``dur`` (as people move here)."""
        import pybullet as pb

        self._let_go()
        self.b.pc.changeDynamics(bid, -1, activationState=pb.ACTIVATION_STATE_WAKE_UP)  # a sleeping object ignores a constraint
        cid = None
        if pull:
            q = self.b.pc.getBasePositionAndOrientation(bid)[1]
            self._hand_body = self.b.pc.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=-1, basePosition=list(map(float, to)))
            cid = self.b.pc.createConstraint(self._hand_body, -1, bid, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], [0, 0, 0],
                                             childFrameOrientation=q)
            self.b.pc.changeConstraint(cid, maxForce=0.05 * PULL_N)
        self.held = _Held(bid, cid if cid is not None else -1, np.asarray(frm, float), np.asarray(to, float), t, dur)

    def _let_go(self) -> None:
        if self.held is not None:
            import pybullet as pb

            if self.held.cid >= 0:
                self.b.pc.removeConstraint(self.held.cid)
                self.b.pc.removeBody(self._hand_body)
            # objects at rest sleep (sim.backend): one let go of in the air must fall
            self.b.pc.changeDynamics(self.held.body, -1, activationState=pb.ACTIVATION_STATE_WAKE_UP)
            self.held = None

    def _move_hand(self, t: float) -> bool:
        """Carry the held object along its line (kinematically); True once at its end."""
        h = self.held
        assert h is not None
        s = min(1.0, max(0.0, (t - h.t0) / h.dur))
        s = s * s * (3 - 2 * s)
        p = h.frm + s * (h.to - h.frm)
        q = self.b.pc.getBasePositionAndOrientation(h.body)[1]
        self.b.pc.resetBasePositionAndOrientation(h.body, p.tolist(), q)
        self.b.pc.resetBaseVelocity(h.body, (0, 0, 0), (0, 0, 0))
        return s >= 1.0

    def _robot_hand(self) -> tuple[np.ndarray, np.ndarray]:
        """(the palm's position, its approach axis) in the world."""
        r = self.b.robot
        T = r.frame_pose(r.description.ee_link)
        return T[:3, 3], T[:3, 2]

    def _tips(self) -> np.ndarray:
        r = self.b.robot
        return sum(r.frame_pose(n)[:3, 3] for n in r.description.gripper.tip_links) / 2

    def _still(self, p: np.ndarray, t: float) -> bool:
        if self._last is None or float(np.linalg.norm(p - self._last)) > 0.004:
            self._still_since = t
        self._last = p.copy()
        return self._still_since is not None and t - self._still_since >= STILL_S

    def step(self, t: float) -> None:
        if self.mode == "take":
            self._step_take(t)
        elif self.mode == "give":
            self._step_give(t)

    def hook(self, info: Any) -> None:
        """A runner hook: one step per tick, at the simulator's time (a runner's clock starts
        at zero with each run; the person's does not)."""
        self.step(float(self.b.time))

    def _in_robot_hand(self) -> str | None:
        tips = self._tips()
        best, dist = None, 0.08
        for name, bid in self.b.world.objects.items():
            p = np.array(self.b.pc.getBasePositionAndOrientation(bid)[0])
            d = float(np.linalg.norm(p - tips))
            if d < dist:
                best, dist = name, d
        return best

    def _step_take(self, t: float) -> None:
        if self.phase == "waiting":
            name = self._in_robot_hand()
            if name is None:
                self._still_since = None
                return
            bid = self.b.world.objects[name]
            p = np.array(self.b.pc.getBasePositionAndOrientation(bid)[0])
            if not (self._reachable(p, low=HELD_OUT_Z) and self._still(p, t)):
                return
            x, y, _ = self.stance()
            toward = np.array([x - p[0], y - p[1], 0.0])
            toward /= max(float(np.linalg.norm(toward)), 1e-9)
            self.obj = name
            self._grip(bid, p, p + PULL_M * toward, t, 0.0, pull=True)
            self.phase = "pulling"
            self.events.append((t, f"grips {name} and pulls"))
        elif self.phase == "pulling":
            assert self.held is not None and self.obj is not None
            if self.held.cid >= 0:  # a person's pull builds up over a second
                self.b.pc.changeConstraint(self.held.cid, maxForce=PULL_N * min(1.0, max(0.05, (t - self.held.t0) / PULL_RISE_S)))
            p = np.array(self.b.pc.getBasePositionAndOrientation(self.held.body)[0])
            if float(np.linalg.norm(p - self._tips())) > 0.06 and not self.b.oracle.in_hand(self.obj):
                # the robot's hand let go: carry it to the person's hand point
                self._grip(self.held.body, p, self.hand_point(), t, 1.0)
                self.phase = "carrying"
                self.events.append((t, f"takes {self.obj}"))
            elif t - self.held.t0 > GIVE_UP_S:
                self._let_go()
                self.phase = "waiting"
                self._still_since = None
                self.events.append((t, "lets go: the robot's hand did not open"))
        elif self.phase in ("carrying", "holding"):
            if self._move_hand(t):
                self.phase = "holding"

    def _step_give(self, t: float) -> None:
        if self.held is None:
            return
        if self.phase == "holding":
            self._move_hand(t)
            palm, z = self._robot_hand()
            g = self.b.robot.gripper
            open_up = g.get_distance() > 0.05 and float(z[2]) > 0.7  # open, palm facing up
            if not (open_up and self._reachable(palm) and self._still(palm, t)):
                return
            # over the palm first, then down into it between the fingers (from the side it
            # would knock a finger)
            self._target = palm + 0.03 * z + np.array([0.0, 0.0, 0.01])
            p = np.array(self.b.pc.getBasePositionAndOrientation(self.held.body)[0])
            self.held = _Held(self.held.body, -1, p, self._target + np.array([0.0, 0.0, 0.15]), t, PLACE_S)
            self.phase = "placing"
            self.events.append((t, f"puts {self.obj} in the robot's hand"))
        elif self.phase == "placing":
            if self._move_hand(t):
                self.held = _Held(self.held.body, -1, self.held.to, self._target, t, PLACE_S)
                self.phase = "lowering"
        elif self.phase == "lowering":
            if self._move_hand(t):
                self._let_go()
                self.phase = "given"
                self.events.append((t, f"let go of {self.obj}"))


def stage_in_hand(backend: Any, name: str, effort: float | None = None) -> bool:
    """Staging (not a skill): put ``name`` into the robot's hand as a pick would leave it, the arm
    at neutral, the object between the finger pads and the hand closed on it with the robot's
    grasp effort. True when the gripper holds it (by the oracle's truth)."""
    r = backend.robot
    h = r.arm.move_to_neutral()
    for _ in range(200):
        if h.done:
            break
        backend.step(0.05)
    g = r.gripper
    hi = r.description.gripper.command_range[1]
    h = g.command(hi, 0.3)
    for _ in range(20):
        backend.step(0.05)
    bid = backend.world.objects[name]
    tips = sum(r.frame_pose(n)[:3, 3] for n in r.description.gripper.tip_links) / 2
    T = r.frame_pose(r.description.ee_link)
    at = tips - 0.01 * T[:3, 2]  # a centimetre into the hand from the tip midpoint
    # the robots' grasp efforts (HSR 10 N, its most; MSR-1 30 N)
    h = g.apply_force(min(float(r.description.gripper.max_effort), 30.0) if effort is None else effort)
    for _ in range(40):
        if not backend.oracle.in_hand(name):
            backend.pc.resetBasePositionAndOrientation(bid, at.tolist(), (0.0, 0.0, 0.0, 1.0))
            backend.pc.resetBaseVelocity(bid, (0, 0, 0), (0, 0, 0))
        backend.step(0.05)
    for _ in range(10):
        backend.step(0.05)
    tips = sum(r.frame_pose(n)[:3, 3] for n in r.description.gripper.tip_links) / 2
    p = np.array(backend.pc.getBasePositionAndOrientation(bid)[0])
    return bool(backend.oracle.in_hand(name) and float(np.linalg.norm(p - tips)) < 0.08)
