"""The simulated gripper (HAL ``Gripper``): position control of the finger joints with the effort
limited; a **contact-gated hold** (a fixed constraint palm-object) engages only while both finger
pads touch the same object and the hand is closing or closed on it (a finger = its pad and the
links up to the palm) and the object's centre lies between the pads; it is released as soon as
either finger loses contact or the hand opens. Friction alone slips for heavier objects at
PyBullet's soft contacts; the hold is what a real hand's compliance gives. It engages only when
the squeeze can carry the object's weight (2 x effort x pad-object friction >= m g): an object
heavier than the hand can hold slips.

``grasp_detected`` (the HAL's) is what the hand measures: the fingers, told to close, stopped short
of where they were sent (the finger gap held open by something). Whether an object really is in
the hand (contacts, its centre between the pads) is truth: :meth:`held_body`, read by the oracle
(``backend.oracle.held_object()``) for judges, staging and simulated people."""

from __future__ import annotations

import numpy as np
import pybullet as pb

from robots.hal import ActionHandle
from sim.parts.body import Body
from sim.parts.joints import _min_jerk


LOCK_SQUEEZE = 0.02
"""How far past the angle where the hold engaged the HSR's fingers are still driven (rad)."""


LOSS_GRACE = 0.1
"""How long (s) the HSR's fingers stay put after a held object's touch is lost, before they close on."""


HOLD_GRACE = 0.04
"""How long (s) the hold outlasts a held object's lost touch (one 20 Hz control step): since the
HSR's hold lock a held can's contact flickered off for the one step after the squeeze succeeded,
and the hold let go and re-engaged the next step."""


HELD_GAP = 0.005
"""How far short (m) of the commanded closed gap the fingers must stop, and how far apart at least,
for the hand to report a grasp (``grasp_detected``)."""


class SimGripper:
    """Fingers under position control; a contact-gated hold keeps a squeezed object (HAL ``Gripper``)."""

    def __init__(self, robot: Body) -> None:
        self.r = robot
        self.model = robot.description.gripper
        self.palm = robot.real_link(robot.description.ee_link)  # the link the palm frame rides on
        # each finger: its pad link and the links between it and the palm (an HSR finger closes
        # on a can with its proximal link as often as with its distal pad)
        self.pads = [robot.link_index(n) for n in self.model.pad_links]
        self.fingers = [self._chain(p) for p in self.pads]
        self.motor = self.model.motor_joint
        self.handle: ActionHandle | None = None
        self.effort: float | None = None
        self.target_angle = self.model.command_range[1]
        self.start_angle = self.target_angle
        self.t0, self.T = 0.0, 0.05
        self.closing = False
        self.hold: tuple[int, int] | None = None  # (object body, constraint id)
        self.lock: float | None = None
        self.lost_since: float | None = None
        """While a hold lasts, the finger angle the fingers are driven no further than (HSR)."""
        self.touch_lost: float | None = None
        """When the hold's object was last first missed between the fingers (the hold lasts HOLD_GRACE)."""
        self.empty_check = False

    def _angle(self) -> float:
        if self.model.kind == "hsr_hand":
            return self.r.q(self.motor)
        lo, hi = self.model.command_range
        return lo + self.r.q(self.motor) / (self.model.max_opening / 2.0) * (hi - lo)

    def command(self, open_angle: float, motion_time: float = 1.0) -> ActionHandle:
        self._start(self.model.clamp(open_angle), motion_time, None)
        return self.handle  # type: ignore[return-value]

    def apply_force(self, effort: float, delicate: bool = False) -> ActionHandle:
        eff = min(abs(effort), self.model.max_effort)
        self._start(self.model.command_range[0], 1.0, eff)
        self.empty_check = True
        return self.handle  # type: ignore[return-value]

    def _start(self, angle: float, motion_time: float, effort: float | None) -> None:
        if self.handle is not None and not self.handle.done:
            self.handle.fail("preempted")
        self.start_angle, self.target_angle = self._angle(), angle
        self.t0, self.T = self.r.clock(), max(motion_time, 0.05)
        self.effort = effort
        self.closing = angle < self.start_angle - 1e-6
        self.empty_check = False
        if not self.closing:
            self._release()
        elif self.lock is not None:
            self.lock = self._squeeze_angle()  # a new squeeze on a held object (apply_force after a position close)
        self.handle = ActionHandle("gripper")

    def get_distance(self) -> float:
        # The HSR's hand motor is a dummy joint here (PyBullet ignores <mimic>): it reaches its
        # target even when the fingers stall on an object, so the gap is read from the fingers'
        # proximal joints (the followers x1 of the motor), as the real hand's encoder would see it.
        if self.model.kind == "hsr_hand":
            followers = [m.joint for m in self.r.description.mimic
                         if m.leader == self.motor and m.multiplier == 1.0 and not getattr(m, "offset", 0.0)]
            if followers:
                return self.model.opening(sum(self.r.q(j) for j in followers) / len(followers))
        return self.model.opening_from_motor(self.r.q(self.motor))

    @property
    def opening(self) -> float:
        return self.get_distance()

    @property
    def grasp_detected(self) -> bool:
        """What the hand measures: the last command closed the fingers, that motion is over, and
        the finger gap stayed open ``HELD_GAP`` short of where the fingers were sent (they stalled
        on something). Not contacts nor the object's centre: those are :meth:`held_body`'s."""
        if not self.closing or self.is_moving():
            return False
        gap = self.get_distance()
        return gap > max(self.model.opening(self.target_angle), 0.0) + HELD_GAP

    def held_body(self) -> int | None:
        """Truth (for the oracle): the body the hand holds: the hold's object while the hold lasts,
        else one both fingers squeeze with its centre between the pads."""
        if self.hold is not None:
            return self.hold[0]
        return self._squeezed(sides=True)

    def is_moving(self) -> bool:
        return self.handle is not None and not self.handle.done

    def _chain(self, link: int) -> set[int]:
        out = set()
        while link >= 0 and link != self.palm:
            out.add(link)
            link = self.r.pc.getJointInfo(self.r.body, link)[16]
        return out

    def _touching(self, links: set[int]) -> set[int]:
        return {c[2] for c in self.r.pc.getContactPoints(bodyA=self.r.body) if c[3] in links and c[2] != self.r.body}

    def _squeezed(self, sides: bool = True) -> int | None:
        """The object both fingers touch *and* that lies between the finger pads (a card under
        the tips, touched by both, is not in the hand)."""
        common = self._touching(self.fingers[0]) & self._touching(self.fingers[1])
        common &= set(self.r.movable_bodies())
        if not common:
            return None
        pl = np.array(self.r.pc.getLinkState(self.r.body, self.pads[0])[0])
        pr = np.array(self.r.pc.getLinkState(self.r.body, self.pads[1])[0])
        axis = pr - pl
        u = axis / max(float(np.linalg.norm(axis)), 1e-9)
        for bid in sorted(common):
            c = np.array(self.r.pc.getBasePositionAndOrientation(bid)[0])
            t = float((c - pl) @ axis / max(axis @ axis, 1e-9))
            if 0.1 < t < 0.9 and (not sides or self._from_the_sides(bid, u)):
                return bid
        return None

    def _from_the_sides(self, body: int, u: np.ndarray) -> bool:
        """Each finger touches ``body`` on a face across the closing axis ``u`` (contact normal
        within 60 degrees of it): a squeeze. Pads resting on a plate's top face from above touch it
        with vertical normals; the plate's centre lies between them, and the hold had lifted the
        plate stuck under the open fingers (a generated home's pick reported it held)."""
        contacts = self.r.pc.getContactPoints(bodyA=self.r.body, bodyB=body)
        return all(any(c[3] in links and abs(float(np.dot(c[7], u))) > 0.5 for c in contacts) for links in self.fingers)

    def _squeeze_angle(self) -> float:
        """Where the HSR's fingers on a held object are driven to: a little past where they touch it
        under an effort (``apply_force``), right there under a position command (at the joints' 100
        N m, 0.02 rad further squirted a spoon out upwards)."""
        return self.model.open_angle_for(self.get_distance()) - (LOCK_SQUEEZE if self.effort is not None else 0.0)

    def _release(self, keep_lock: bool = False) -> None:
        self.touch_lost = None
        if not keep_lock:
            self.lock = None
            self.lost_since = None
        if self.hold is not None:
            self.r.pc.removeConstraint(self.hold[1])
            self.hold = None

    def _can_carry(self, body: int) -> bool:
        """Whether the squeeze can carry ``body``'s weight: two pads, each pressing with the grasp
        effort, times the pad-object friction (PyBullet multiplies the two coefficients). An
        object heavier than that gets no hold and slips out on friction alone."""
        mass, mu_obj = (self.r.pc.getDynamicsInfo(body, -1)[i] for i in (0, 1))
        mu_pad = self.r.pc.getDynamicsInfo(self.r.body, self.pads[0])[1]
        effort = self.model.max_effort if self.effort is None else self.effort
        return 2.0 * mu_pad * mu_obj * effort >= mass * 9.81

    def control(self, t: float) -> None:
        s = _min_jerk((t - self.t0) / self.T)
        angle = self.start_angle + s * (self.target_angle - self.start_angle)
        if self.lock is not None:
            angle = max(angle, self.lock)
        targets = self.model.joint_targets(angle)
        force = 100.0 if self.effort is None else max(self.effort * 0.1, 0.3)
        if self.model.kind != "hsr_hand":
            force = self.model.max_effort if self.effort is None else max(self.effort, 1.0)
        for name, q in targets.items():
            self.r.pc.setJointMotorControl2(self.r.body, self.r.joint_ids[name], pb.POSITION_CONTROL, targetPosition=q,
                                            force=force, maxVelocity=2.0)
        # the hold engages on a squeeze from the sides and lasts while both fingers touch the object
        # (held, a spoon turns in the fingers and its contact normals tilt: that is no release)
        obj = self._squeezed(sides=self.hold is None) if (self.closing or self.hold is not None) else None
        if self.hold is not None and obj == self.hold[0]:
            self.touch_lost = None
        elif self.hold is not None and (self.touch_lost is None or t - self.touch_lost < HOLD_GRACE):
            # a touch missed for one step is no loss yet: the hold lasts HOLD_GRACE
            if self.touch_lost is None:
                self.touch_lost = t
            obj = self.hold[0]
        elif self.hold is not None:
            # contact lost: the hold ends with it; the fingers stay where they were for
            # LOSS_GRACE and take it again if it is still between them (the HSR's hand turning
            # from pointing down to carrying lost a fork's touch for a step; the fingers shut on
            # the handle to 3 mm and read 'slipped out' with the fork in the hand)
            self._release(keep_lock=True)
            self.lost_since = t
        if self.lost_since is not None and self.hold is None and t - self.lost_since >= LOSS_GRACE:
            self.lock = self.lost_since = None  # the fingers close on: the hand is empty
        if obj is not None and self.hold is None and self.closing and self._can_carry(obj):
            self.hold = (obj, self.r.attach(self.palm, obj))
            self.lost_since = None
            if self.model.kind == "hsr_hand":
                # a real hand's fingers stop where the object stops them and press with the
                # effort; PyBullet's soft multibody contacts let the HSR's light pads sink on
                # into a chocolate bar (3 mm a step, under 5 N) until it squirted out: driven no
                # further than a little past where the squeeze began
                self.lock = self._squeeze_angle()
        if self.handle is not None and not self.handle.done and t >= self.t0 + self.T:
            if self.closing and obj is not None:
                self.handle.succeed()
            elif abs(self._angle() - self.target_angle) < 0.05:
                if self.empty_check:
                    self.handle.fail("empty")
                else:
                    self.handle.succeed()
            elif t > self.t0 + self.T + 1.0:
                self.handle.succeed() if not self.empty_check else self.handle.fail("stalled")
