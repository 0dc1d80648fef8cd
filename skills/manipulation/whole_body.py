"""The whole-body skills of section 4.4 beyond the lever door, and taking from a person:
``open_drawer``, ``close_drawer``, ``open_fridge``, ``close_fridge``, ``close_door``,
``take_from_person``.

Each is cooperative (RUNNING across ticks; every wait gives the tick back) and, halted, stops the
base and holds the arm (``ManipulationSkill.terminate``). What they know before they look is the
world file's annotation (a location's approach pose, a doorway); the handle, the drawer front and
the door leaf are measured in depth, and every contact is found by the wrist force-torque sensor
(:func:`skills.manipulation.drawers.creep`), never from the simulator's truth.

Outcomes a machine branches on: ``drawer_stuck`` (the drawer held against the pull or the push
before it moved), ``door_stuck`` (the leaf did not follow), ``grasp_failed`` (the hand closed on
nothing or let go of the handle), ``not_found`` (no handle / open drawer / leaf seen),
``not_reachable``, ``nothing_given``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydantic import Field

from engine.skill import FAILED, SUCCEEDED
from robots.hal import Pose2D, normalize_angle
from skills.manipulation.approach import plan_approach
from skills.manipulation.body import R_HORIZONTAL, Body, rz, to_base, to_map
from skills.manipulation.body import _inverse as _inverse_pose
from skills.manipulation.drawers import (
    BACK_OFF,
    HANDLE_GAP,
    STOP_N,
    TOUCH_N,
    StopFeel,
    angle_for_gap,
    centre_on,
    creep,
    find_handle_near,
    find_handles,
    find_open_drawer,
    front_point,
)
from skills.manipulation.grasp import stage, stow
from skills.manipulation.motions import Grip
from skills.manipulation.sensing import aim
from skills.manipulation.skills import _P, ManipulationSkill, to_base_dir
from skills.perception.models import Person, Surface

MIN_OPEN = 0.25
"""How far out (m) a drawer the hand let go of must be, seen again, to count as open (a cabinet
drawer runs out 30-40 cm; a person reaches in from 20)."""


def force_n(body: Body) -> float:
    return float(np.linalg.norm(body.force()))


def holding_something(body: Body) -> bool:
    """The fingers stopped short of fully closed: something (a bar, a handle) is between them.
    For a shallow handle the tips may wrap behind the bar, so the measure is the distance from
    the fully closed reading, not a positive gap."""
    g = body.desc.gripper
    return body.gap() - g.opening(g.command_range[0]) > HOLD_MIN.get(g.kind, 0.01)


HOLD_MIN = {"hsr_hand": 0.012, "parallel": 0.003}
"""Finger reading above fully closed (m) that means a bar is in the hand: the HSR's fingers wrap a
bar with their tips, a parallel gripper's pads stop at the bar with the reading a few mm open."""


async def go_to_location(sk, body: Body, location: str, back: float = 0.0) -> str | None:  # type: ignore[no-untyped-def]
    """Drive to ``location``'s approach pose from the world file (``back`` metres behind it);
    None when there, else the failure message."""
    if sk.ctx.world_path is None:
        return None
    from engine.world_file import places

    try:
        ax, ay, ayaw = places(sk.ctx.world_path).approach(location)
    except Exception as exc:  # noqa: BLE001 - an unknown name is the user's to fix
        return str(exc)
    await stow(sk, body)
    goal = Pose2D(ax - back * math.cos(ayaw), ay - back * math.sin(ayaw), ayaw)
    if await body.base_to(goal) != "done":
        return f"the base did not reach {location}"
    return None


async def arm_back(body: Body, d: float = 0.08) -> None:
    """The hand straight back along the base's x (leaves a handle or a front it touched)."""
    T = body.ee()
    T[0, 3] -= d
    await body.line(T, speed=0.1)


async def leave(sk, body: Body, d: float = 0.15) -> None:  # type: ignore[no-untyped-def]
    """Let go and get out of the way: the base straight back ``d`` (the arm folding in front of
    an open drawer would sweep it shut), then the arm stowed."""
    await creep(body, (-1.0, 0.0), 0.1, d, timeout=6.0)
    await stow(sk, body)


def reach_band(body: Body, R_base: np.ndarray, y: float, z: float, lo: float = 0.15, hi: float = 1.0) -> list[float]:
    """The finger-tip distances ahead of the base (``base_footprint`` x, 1 cm apart) at which the
    hand reaches with orientation ``R_base`` at lateral ``y`` and height ``z``: the widest run."""
    xs = [float(x) for x in np.arange(lo, hi, 0.01) if body.solve(body.palm_for_tip(R_base, [x, y, z])) is not None]
    runs: list[list[float]] = []
    for x in xs:
        if runs and x - runs[-1][-1] < 0.015:
            runs[-1].append(x)
        else:
            runs.append([x])
    return max(runs, key=len) if runs else []


STAGE_AHEAD = 0.28
"""How far in front of a handle bar (m) the staged finger tips wait before the base creeps them
in: on its way down from the stowed pose the hand sweeps forward of where it ends (the HSR's arm
passes level, 15 cm further out, before it slopes down to a bottom handle)."""


def stand_for_bar(body: Body, h: np.ndarray, yaw: float) -> tuple[Pose2D, float] | None:
    """(the base pose facing ``yaw`` from which the level hand, fingers above and below the
    bar, is staged ``STAGE_AHEAD`` before the handle at ``h``; the staged tip's x in the base
    frame), or None when the hand cannot be held level at that height. The staged tip sits 5 cm
    inside the near end of the reach band at that height, so the hand can still back off from
    the front before it closes (the HSR at 0.2 m: a 12 cm band, the lift near 0)."""
    Rb = R_HORIZONTAL @ rz(math.pi / 2)
    off = float(getattr(body.kin, "arm_plane_offset", 0.0))
    band = reach_band(body, Rb, off, float(h[2]))
    if not band:
        return None
    x = band[0] + 0.05 if band[-1] - band[0] >= 0.08 else (band[0] + band[-1]) / 2
    fwd = np.array([math.cos(yaw), math.sin(yaw)])
    left = np.array([-fwd[1], fwd[0]])
    xy = h[:2] - (x + STAGE_AHEAD) * fwd - off * left
    return Pose2D(float(xy[0]), float(xy[1]), yaw), float(x)


class DrawerParams(_P):
    location: str = Field("drawer cabinet", description="the cabinet's location in the world (the robot stands at its approach pose)")
    drawer: int = Field(1, ge=1, le=6, description="which drawer, counted from the bottom")
    attempts: int = Field(3, ge=1, le=4, description="grasps of the handle, each after looking again (a drawer part open is pulled on)")


class OpenDrawer(ManipulationSkill):
    """4.4.2: find the drawer's shallow handle in depth, put the part-open hand on it by touch
    (the base creeps in until the finger tips meet the drawer front, then the arm backs off so
    the pads close on the bar), grasp, and pull with the base until the wrist feels the stop."""

    name = "open_drawer"
    Params = DrawerParams
    outcomes = (SUCCEEDED, "drawer_stuck", "not_found", "not_reachable", "grasp_failed", FAILED)
    outputs = {"drawer.opening": float}
    requires = ("base", "arm", "gripper", "wrist_ft", "camera")

    async def run(self) -> str:
        body = self.body()
        robot = self.ctx.robot
        err = await go_to_location(self, body, self.params.location)
        if err is not None:
            return self.fail("not_reachable" if "did not reach" in err else FAILED, err)
        reasons: list[str] = []
        stuck = 0
        last_out: float | None = None
        for attempt in range(self.params.attempts):
            b = body.base_pose()
            fwd = np.array([math.cos(b.yaw), math.sin(b.yaw), 0.0])
            await aim(self, front_point(b, 0.8, 0.35), body)
            await self.sleep(0.2)
            image = robot.camera.capture()
            if attempt == 0:
                handles = find_handles(image, front_point(b, 0.8, 0.4), -fwd)
                if len(handles) < self.params.drawer:
                    return self.fail("not_found", f"saw {len(handles)} drawer handles, not drawer {self.params.drawer}")
                h = handles[self.params.drawer - 1]
                z_seen, h0, fwd0 = float(h[2]), h.copy(), fwd.copy()
                self.ctx.log(f"open_drawer: handle {self.params.drawer} at {np.round(h, 3).tolist()} (of {len(handles)})")
            else:  # the drawer may be part open now: its handle at the height seen first
                h = find_handle_near(image, front_point(b, 0.8, 0.4), -fwd, z_seen)
                if h is None:
                    return self.fail("not_found", f"the handle seen at {z_seen:.2f} m is gone")
                self.ctx.log(f"open_drawer: the handle again at {np.round(h, 3).tolist()}")
            R = rz(b.yaw) @ R_HORIZONTAL @ rz(math.pi / 2)  # fingers above and below the bar
            # the whole body: the base stands where the hand, horizontal at the handle's height
            # (the HSR's torso low and its arm sloping down for the bottom drawer: a 12 cm band
            # of reach), unfolds clear in front of the bar, then the base creeps it in
            stand = stand_for_bar(body, h, b.yaw)
            if stand is None:
                return self.fail("not_reachable", f"the hand cannot reach a handle at {h[2]:.2f} m held level")
            back, x_stage = stand
            if await body.base_to(back) != "done":
                return self.fail("not_reachable", "the base did not reach the handle")
            await body.open_hand(angle_for_gap(body.desc.gripper, HANDLE_GAP))
            # the arm moves in a vertical plane: put that plane through the handle by the base
            # (it stops within a centimetre or so of its goal), and stage in it
            off = float(getattr(body.kin, "arm_plane_offset", 0.0))
            side = float(to_base(body.base_pose(), h)[1]) - off
            if abs(side) > 0.004:
                await creep(body, (0.0, math.copysign(1.0, side)), 0.03, abs(side), timeout=5.0)
            staged = Grip("drawer", R, to_map(body.base_pose(), [x_stage, off, float(h[2])]), np.zeros(3), np.zeros(3))
            r = await stage(body, staged)
            if r != "done":
                return self.fail("not_reachable", f"the hand cannot reach the handle's height ({r})")
            await self.sleep(0.3)
            body.zero_ft()
            r, _ = await creep(body, (1.0, 0.0), 0.04, 0.45, guard=lambda: force_n(body) > TOUCH_N)
            if r != "guard":
                reasons.append("the finger tips felt no drawer front")
                await arm_back(body)
                await stow(self, body)
                continue
            # the tips on the front: back off so the pads close on the bar, not on the front
            await body.shift(to_base_dir(body, -BACK_OFF[body.desc.gripper.kind] * fwd), speed=0.02)
            await self.sleep(0.2)
            body.zero_ft()
            await body.close_hand()
            await self.sleep(0.3)
            left = await centre_on(body, (0.0, 0.0, 1.0))
            if holding_something(body):
                self.ctx.log(f"open_drawer: closed on the handle, {left:.0f} N left after centring")
            else:
                reasons.append(f"the fingers closed on nothing (gap {body.gap() * 1000:.0f} mm)")
                await body.open_hand()
                await arm_back(body)
                await stow(self, body)
                await body.base_rel(-0.1, timeout=6.0)
                continue
            await self.sleep(0.3)
            body.zero_ft()
            feel = StopFeel(body)
            r, travel = await creep(body, (-1.0, 0.0), 0.06, 0.5, guard=lambda f=feel: f() or not holding_something(body), settle=2)
            still = holding_something(body)
            self.ctx.log(f"open_drawer: pull ended ({r}) after {travel * 100:.0f} cm, load {feel.baseline or 0:.0f} N, "
                         f"{'holding' if still else 'hand closed'}")
            await body.open_hand()
            await leave(self, body)
            self.write("drawer.opening", float(travel))
            if r == "guard" and still and travel < 0.03 and feel.max_f > feel.stuck:
                return self.fail("drawer_stuck", f"the drawer held against {feel.max_f:.0f} N after {travel * 100:.0f} cm")
            stop_felt = r == "guard" and still
            if stop_felt and travel >= MIN_OPEN:
                self.ctx.log(f"open_drawer: pulled {travel * 100:.0f} cm to the stop")
                return SUCCEEDED
            if stop_felt:  # early: a jolt, a snag or a short drawer; the camera tells
                reasons.append(f"a stop was felt after only {travel * 100:.0f} cm")
            else:
                reasons.append(f"the handle slipped out of the hand after {travel * 100:.0f} cm ({r})")
            self.ctx.log(f"open_drawer: attempt {attempt + 1}: {reasons[-1]}")
            # the hand let go: how far out is the drawer now? (its handle, seen again)
            b2 = body.base_pose()
            await aim(self, front_point(b2, 0.8, 0.35), body)
            await self.sleep(0.2)
            h_now = find_handle_near(robot.camera.capture(), front_point(b2, 0.8, 0.4), -fwd0, z_seen)
            if h_now is not None:
                out = float((h_now - h0)[:2] @ -fwd0[:2])
                self.write("drawer.opening", out)
                self.ctx.log(f"open_drawer: the handle is {out * 100:.0f} cm out now")
                if out >= MIN_OPEN:
                    return SUCCEEDED
                if stop_felt and last_out is not None and abs(out - last_out) < 0.02 and out > 0.1:
                    self.ctx.log(f"open_drawer: the drawer stops at {out * 100:.0f} cm (felt twice)")
                    return SUCCEEDED
                last_out = out
                if out < 0.03 and feel.max_f > STOP_N:
                    stuck += 1
                    if stuck >= 2 or attempt == self.params.attempts - 1:
                        return self.fail("drawer_stuck", f"the drawer did not move: the hand slipped off its handle at "
                                                         f"{feel.max_f:.0f} N ({stuck} pulls)")
        return self.fail("grasp_failed", "; ".join(reasons))


class CloseDrawerParams(_P):
    location: str = Field("drawer cabinet", description="the cabinet's location in the world (the robot stands at its approach pose)")


class CloseDrawer(ManipulationSkill):
    """Find the open drawer in depth (the front standing out of the cabinet's front plane),
    touch its front with the closed hand and push it in with the base until the wrist feels the
    stop; closed when the stop is where the cabinet's front plane is."""

    name = "close_drawer"
    Params = CloseDrawerParams
    outcomes = (SUCCEEDED, "drawer_stuck", "not_found", "not_reachable", FAILED)
    requires = ("base", "arm", "gripper", "wrist_ft", "camera")

    async def run(self) -> str:
        body = self.body()
        robot = self.ctx.robot
        err = await go_to_location(self, body, self.params.location, back=0.4)
        if err is not None:
            return self.fail("not_reachable" if "did not reach" in err else FAILED, err)
        b = body.base_pose()
        fwd = np.array([math.cos(b.yaw), math.sin(b.yaw), 0.0])
        hint = front_point(b, 1.1, 0.4)
        await aim(self, front_point(b, 0.9, 0.3), body)
        await self.sleep(0.2)
        found = find_open_drawer(robot.camera.capture(), hint, -fwd)
        if found is None:
            return self.fail("not_found", "no drawer stands out of the cabinet front")
        point, out, (z_lo, z_hi) = found
        self.ctx.log(f"close_drawer: open drawer's front at {np.round(point, 3).tolist()}, {out * 100:.0f} cm out")
        R = rz(b.yaw) @ R_HORIZONTAL
        goal = None
        for frac in (0.3, 0.85, 0.6):  # low on the front, else high (clear of the bar at ~0.6)
            point = np.array([point[0], point[1], z_lo + frac * (z_hi - z_lo)])
            grip = Grip("push", R, point + 0.02 * fwd, -0.12 * fwd, np.zeros(3))
            goal = plan_approach(body, grip, b.yaw, Surface(height=float(point[2]), centre=point.tolist(), edge_point=point.tolist()))
            if goal is not None:
                break
        if goal is None:
            return self.fail("not_reachable", "no base pose reaches the drawer front")
        back = Pose2D(goal.x - 0.2 * fwd[0], goal.y - 0.2 * fwd[1], goal.yaw)
        if await body.base_to(back) != "done":
            return self.fail("not_reachable", "the base did not reach the drawer")
        await body.close_hand()
        r = await stage(body, Grip("push", R, point - 0.25 * fwd, np.zeros(3), np.zeros(3)))
        if r != "done":
            return self.fail("not_reachable", f"the hand cannot reach the drawer front ({r})")
        await self.sleep(0.3)
        body.zero_ft()
        r, _ = await creep(body, (1.0, 0.0), 0.04, 0.45, guard=lambda: force_n(body) > TOUCH_N)
        if r != "guard":
            await arm_back(body)
            await stow(self, body)
            return self.fail("not_found", "the hand felt no drawer front where it was seen")
        await self.sleep(0.2)
        body.zero_ft()
        r, travel = await creep(body, (1.0, 0.0), 0.06, out + 0.03, guard=lambda: force_n(body) > STOP_N, settle=3)
        await arm_back(body)
        await stow(self, body)
        if travel < out - 0.04:
            return self.fail("drawer_stuck", f"the drawer stopped after {travel * 100:.0f} of {out * 100:.0f} cm ({r})")
        self.ctx.log(f"close_drawer: pushed {travel * 100:.0f} cm to the stop")
        return SUCCEEDED



async def track_odom(body: Body, poses: list[Pose2D], dt: float, guard=None) -> str:  # type: ignore[no-untyped-def]
    """Track the timed base poses ``poses`` (``map``, one every ``dt`` s) by wheel odometry from
    the frame frozen now (a door swinging through the lidar's view must not move the frame under
    a hand that holds it): feed-forward velocity plus feedback, in the base frame.
    ``"done"``, ``"guard"``."""
    base = body.robot.base
    T = body.map_to_odom() if body.frozen is None else body.frozen
    odo = [T.compose(p) for p in poses]
    clock = body.sk.ctx.clock
    t0 = clock.now()
    held = 0
    while True:
        tau = clock.now() - t0
        k = min(int(tau / dt), len(odo) - 2)
        f = min(1.0, (tau - k * dt) / dt)
        a, b = odo[k], odo[k + 1]
        dyaw = math.remainder(b.yaw - a.yaw, 2 * math.pi)
        ref = Pose2D(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.yaw + f * dyaw)
        ff = np.array([(b.x - a.x) / dt, (b.y - a.y) / dt, dyaw / dt]) if tau < dt * (len(odo) - 1) else np.zeros(3)
        o = base.odometry
        vx = ff[0] + 2.0 * (ref.x - o.x)
        vy = ff[1] + 2.0 * (ref.y - o.y)
        wz = ff[2] + 2.0 * math.remainder(ref.yaw - o.yaw, 2 * math.pi)
        c, s = math.cos(o.yaw), math.sin(o.yaw)
        base.command_velocity(c * vx + s * vy, -s * vx + c * vy, wz)
        held = held + 1 if guard is not None and guard() else 0
        if held >= 3:  # three ticks in a row: a start's jolt is not a door that holds
            base.stop()
            return "guard"
        end = odo[-1]
        if tau > dt * (len(odo) - 1) and (math.hypot(end.x - o.x, end.y - o.y) < 0.01 or tau > dt * len(odo) + 3.0):
            break
        await body.sk.next_tick()
    base.stop()
    for _ in range(3):
        await body.sk.next_tick()
    return "done"


async def grasp_bar(sk, body: Body, h: np.ndarray, yaw: float, R: np.ndarray, centre_axis, what: str,  # type: ignore[no-untyped-def]
                    back_off: dict[str, float] = BACK_OFF) -> str | None:
    """Put the part-open hand on a handle bar at ``h`` by touch and close on it (the drawer's
    routine, for any bar standing proud of a front facing the robot). None when the hand holds
    it, else the failure message."""
    fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    grip = Grip(what, R, h + 0.02 * fwd, -0.12 * fwd, np.zeros(3))
    goal = plan_approach(body, grip, yaw, Surface(height=float(h[2]), centre=h.tolist(), edge_point=h.tolist()))
    if goal is None:
        return "not_reachable: no base pose reaches the handle"
    if await body.base_to(Pose2D(goal.x - 0.2 * fwd[0], goal.y - 0.2 * fwd[1], goal.yaw)) != "done":
        return "not_reachable: the base did not reach the handle"
    await body.open_hand(angle_for_gap(body.desc.gripper, HANDLE_GAP))
    # an arm that moves in a vertical plane reaches sideways only by the base: put that plane
    # through the handle first (the base stops within a centimetre or so of its goal)
    side = float(to_base(body.base_pose(), h)[1] - float(getattr(body.kin, "arm_plane_offset", 0.0)))
    if abs(side) > 0.004:
        await creep(body, (0.0, math.copysign(1.0, side)), 0.03, abs(side), timeout=5.0)
    if (r := await stage(body, Grip(what, R, h - 0.25 * fwd, np.zeros(3), np.zeros(3)))) != "done":
        at = np.round(to_base(body.base_pose(), h - 0.25 * fwd), 2).tolist()
        return f"not_reachable: the hand cannot reach the handle's height ({r}; tip {at} from the base)"
    await sk.sleep(0.3)
    # the arm alone misses sideways by its dropped base yaw: the base steps sideways until the
    # finger tips (forward kinematics) are in line with the bar
    side = float(to_base(body.base_pose(), h)[1] - body.tip()[1])
    if abs(side) > 0.004:
        await creep(body, (0.0, math.copysign(1.0, side)), 0.03, abs(side), timeout=5.0)
    body.zero_ft()
    r, _ = await creep(body, (1.0, 0.0), 0.04, 0.45, guard=lambda: force_n(body) > TOUCH_N)
    if r != "guard":
        await arm_back(body)
        return f"grasp_failed: the finger tips felt no {what} front"
    await body.shift(to_base_dir(body, -back_off[body.desc.gripper.kind] * fwd), speed=0.02)
    await sk.sleep(0.2)
    body.zero_ft()
    await body.close_hand()
    await sk.sleep(0.3)
    # comply first: a hand closed off the bar's centre presses it sideways, and a finger that
    # cannot reach it reads as closed until the hand comes over
    await centre_on(body, (1.0, 0.0, 0.0))  # along the approach: the closing fingers push or pull the palm
    left = await centre_on(body, centre_axis)
    if not holding_something(body):
        gap = body.gap()
        await body.open_hand()
        await arm_back(body)
        return f"grasp_failed: the fingers closed on nothing (gap {gap * 1000:.0f} mm)"
    sk.ctx.log(f"{sk.name}: closed on the {what} handle, {left:.0f} N left after centring")
    return None


FRIDGE_BACK_OFF = {"hsr_hand": 0.028, "parallel": 0.016}
"""As ``BACK_OFF``, for a refrigerator's thicker upright bar: the HSR's tips close in its back half."""


def in_estimate(body: Body, p: np.ndarray) -> np.ndarray:
    """A point of the motion's (frozen, odometry-carried) frame in the localiser's ``map``, which
    the head aims in: after a refrigerator's sweep the localiser had jumped 2.3 m (the leaf swung
    through the lidar's view), the head looked at the wrong place and the leaf went unseen."""
    if body.frozen is None:
        return p
    m = body.robot.base.pose.compose(_inverse_pose(body.base_pose())).matrix()
    q = m @ np.array([float(p[0]), float(p[1]), 0.0, 1.0])
    return np.array([q[0], q[1], float(p[2])])


async def look_at_leaf(sk, body: Body, frame, hinge: np.ndarray, expected: float | None,  # type: ignore[no-untyped-def]
                       strict: bool = False) -> float | None:
    """The door's opening angle seen in depth (``fridge.leaf_angle``; ``strict``: its ring test,
    which tells the leaf from a wall beside the hinge and a shut door from an open one), looking
    where the leaf is expected (``expected`` rad of signed turn about the hinge; None: straight
    ahead of the robot, which faces the leaf after opening), then at the hinge."""
    from skills.manipulation.fridge import leaf_angle

    b = body.base_pose()
    if expected is not None:
        a0 = math.atan2(frame.along[1], frame.along[0]) + expected
        first = np.array([hinge[0] + 0.45 * math.cos(a0), hinge[1] + 0.45 * math.sin(a0), 0.9])
    else:
        first = np.array([b.x + 0.8 * math.cos(b.yaw), b.y + 0.8 * math.sin(b.yaw), 0.9])
    for target in (first, np.array([hinge[0], hinge[1], 0.9])):
        await aim(sk, in_estimate(body, target), body)
        await sk.sleep(0.2)
        ang = leaf_angle(body.local_image(sk.ctx.robot.camera.capture()), frame, strict=strict)
        if ang is not None:
            return ang
    return None


class FridgeParams(_P):
    location: str = Field("refrigerator", description="the refrigerator's location in the world (its annotation gives the hinge side)")
    arc_deg: float = Field(72.0, ge=20.0, le=110.0, description="how far the whole body turns about the hinge holding the handle")
    attempts: int = Field(2, ge=1, le=4, description="grasps of the handle when it slips out as the door starts to move")


class OpenFridge(ManipulationSkill):
    """4.4.3: grasp the refrigerator's handle by touch, then turn the whole robot about the
    hinge axis with the arm held still (the gripper keeps a constant distance and angle from the
    hinge) through the magnetic seal's pull and on to ``arc_deg``; let go and step back, then
    measure the leaf's angle in depth. ``door_stuck`` when the door does not follow."""

    name = "open_fridge"
    Params = FridgeParams
    outcomes = (SUCCEEDED, "door_stuck", "not_found", "not_reachable", "grasp_failed", FAILED)
    outputs = {"fridge.angle": float}
    requires = ("base", "arm", "gripper", "wrist_ft", "camera")

    async def run(self) -> str:
        outcome = await self._open()
        if hasattr(self, "_body"):  # not when halted: a halted skill awaits nothing more
            await hand_back_pose(self, self._body)
        return outcome

    async def _open(self) -> str:
        from skills.manipulation.fridge import (
            about_hinge,
            find_fridge_handle,
            fridge_frame,
        )

        frame = self.located(fridge_frame, self.params.location, "the refrigerator")
        if frame is None:
            return FAILED
        robot = self.ctx.robot
        for attempt in range(self.params.attempts):
            self._body = Body(self)  # a fresh frame each attempt: the last one froze its own
            body = self.body()
            err = await go_to_location(self, body, self.params.location)
            if err is not None:
                return self.fail("not_reachable", err)
            await aim(self, np.array([*frame.front, 0.95]), body)
            await self.sleep(0.2)
            got = find_fridge_handle(robot.camera.capture(), frame)
            if got is None:
                return self.fail("not_found", f"no handle seen on the {frame.name}'s door")
            h, plane = got
            # the hinge one door thickness behind the *measured* front
            hinge = frame.hinge + plane * frame.normal
            self.ctx.log(f"open_fridge: handle at {np.round(h, 3).tolist()}, front {plane * 100:+.0f} cm off the map's")
            yaw = math.atan2(-frame.normal[1], -frame.normal[0])
            R = rz(yaw) @ R_HORIZONTAL  # fingers either side of the upright bar
            err = await grasp_bar(self, body, h, yaw, R, (0.0, 1.0, 0.0), "door", FRIDGE_BACK_OFF)
            if err is not None:
                outcome, _, msg = err.partition(": ")
                await stow(self, body)
                return self.fail(outcome, msg)
            body.freeze()
            b0 = body.base_pose()
            sign = frame.opening_sign()
            arc = math.radians(self.params.arc_deg)
            # base pose choice: the whole robot turns about the hinge only as far as its
            # footprint stays clear of what the lidar sees (the apartment's kitchen: the wall
            # 0.2 m beyond the hinge stops the base at ~45 deg); the rest is swept (below)
            obstacles = local_obstacles(body)
            free = free_arc(body, hinge, b0, sign, arc, obstacles)
            sweep = free < arc - math.radians(4.0)
            if sweep:
                arc = max(free - math.radians(3.0), math.radians(SWEEP_FROM_DEG))
                self.ctx.log(f"open_fridge: the base can turn {math.degrees(free):.0f} deg about the hinge; "
                             f"holding the handle to {math.degrees(arc):.0f}, then sweeping the door open")
            deg = math.degrees(arc)
            n = max(2, int(deg / 2))
            poses = [about_hinge(hinge, b0, sign * arc * k / n) for k in range(n + 1)]
            # the seal's pull is felt at the start; a door that does not follow pulls the arm apart
            body.zero_ft()
            r = await track_odom(body, poses, 0.3, guard=lambda bd=body: force_n(bd) > 70.0 or not holding_something(bd))
            still = holding_something(body)
            turned = abs(normalize_angle(body.base_pose().yaw - b0.yaw))
            self.ctx.log(f"open_fridge: arc about the hinge ended ({r}) after {math.degrees(turned):.0f} deg, "
                         f"{'holding' if still else 'the hand let go'}")
            await body.open_hand()
            await leave(self, body, 0.2)
            if not still and turned < math.radians(10.0) and attempt + 1 < self.params.attempts:
                # the handle slipped out as the turn began: whatever the camera says of a leaf
                # now (a shut door's surroundings read once as '107 deg open'), grasp again
                self.ctx.log(f"open_fridge: attempt {attempt + 1}: the handle slipped out at the start; again")
                continue
            ang = await look_at_leaf(self, body, frame, hinge, None)
            self.ctx.log(f"open_fridge: the door is {math.degrees(ang) if ang is not None else float('nan'):.0f} deg open by the camera")
            need = min(math.radians(OPEN_DEG), arc - math.radians(10.0))
            if not sweep and ang is not None and math.radians(20) < ang < need:
                # held to the arc, the leaf sprang back short of open (a lab door at 52-56 deg
                # was called open): push on with the sweep rather than call it open
                self.ctx.log(f"open_fridge: {math.degrees(ang):.0f} deg is short of {math.degrees(need):.0f}; sweeping it on")
                sweep = True
            if sweep and ang is not None and ang > math.radians(20):
                # 4.4.3: "additional arm sweep motions to fully open the refrigerator door"
                r2 = await sweep_open(self, body, frame, hinge, ang, math.radians(self.params.arc_deg))
                if r2 is not None:
                    return r2
                ang = await look_at_leaf(self, body, frame, hinge, sign * math.radians(self.params.arc_deg))
                if ang is None:  # close beside the swept leaf the camera may see too little of it
                    await creep(body, (-1.0, 0.0), 0.1, 0.3, timeout=6.0)
                    ang = await look_at_leaf(self, body, frame, hinge, sign * math.radians(self.params.arc_deg))
                self.ctx.log(f"open_fridge: after the sweep the door is "
                             f"{math.degrees(ang) if ang is not None else float('nan'):.0f} deg open by the camera")
                arc = math.radians(self.params.arc_deg)
                deg = self.params.arc_deg
            self.write("fridge.angle", float(ang) if ang is not None else 0.0)
            if (ang is None or ang < math.radians(20)) and not still and attempt + 1 < self.params.attempts:
                self.ctx.log(f"open_fridge: attempt {attempt + 1}: the handle slipped out at the start; again")
                continue
            if ang is None or ang < math.radians(20):
                return self.fail("door_stuck", f"the {frame.name}'s door did not follow the hand ({r})")
            if ang < arc - math.radians(20):
                return self.fail("grasp_failed", f"the handle left the hand at {math.degrees(ang):.0f} of {deg:.0f} deg "
                                                 f"({'let go' if not still else r})")
            if ang < min(math.radians(OPEN_DEG), math.radians(self.params.arc_deg) - math.radians(10.0)):
                return self.fail("door_stuck", f"the {frame.name}'s door is only {math.degrees(ang):.0f} deg open "
                                               f"(open is {OPEN_DEG:.0f})")
            return SUCCEEDED
        return self.fail(FAILED, "no attempt left")


OPEN_DEG = 62.0
"""A refrigerator door is open from this angle by the camera (deg): the acceptance wants more than
60 by the world's truth, and the leaf's angle from depth is good to a degree or two."""
SWEEP_FROM_DEG = 30.0
"""The least the handle is held open to (deg) before the sweep: the hand must get in behind the
leaf's free edge."""


def local_obstacles(body: Body) -> np.ndarray | None:
    """The lidar's hits now (xy) in the frame the motion is driven in (the frozen one, if any)."""
    from skills.manipulation.approach import scan_obstacles

    P = scan_obstacles(body.robot)
    if P is None or body.frozen is None:
        return P
    m = body.base_pose().compose(_inverse_pose(body.robot.base.pose)).matrix()
    return (np.column_stack([P, np.zeros(len(P)), np.ones(len(P))]) @ m.T)[:, :2]


async def hand_back_pose(sk, body: Body, settle: float = 1.0) -> None:  # type: ignore[no-untyped-def]
    """End a frozen (odometry-carried) motion: tell the localiser where the motion's own frame
    says the robot is (amcl's ``initialpose``, 5 cm / 3 deg of doubt) and drive by its estimate
    again. The leaf swinging through the lidar's view throws the localiser off: after the
    kitchen's sweep the HSR's estimate stood at (6.1, 3.3) with the robot at (0.8, 7.3), and
    close_fridge then looked for the leaf in the wrong room, while the frozen frame was 4 cm out."""
    if body.frozen is None:
        return
    pose = body.base_pose()
    body.robot.base.set_initial_pose(pose, 0.05, math.radians(3.0))
    body._frozen = None
    await sk.sleep(settle)
    est = body.base_pose()
    sk.ctx.log(f"{sk.name}: the localiser is told the pose the motion kept ({pose.x:.2f}, {pose.y:.2f}); "
               f"it reads ({est.x:.2f}, {est.y:.2f}) after {settle:.0f} s")


def free_arc(body: Body, hinge: np.ndarray, b0: Pose2D, sign: float, arc: float, obstacles: np.ndarray | None,
             step: float = math.radians(2.0)) -> float:
    """How far (rad, at most ``arc``) the base can turn rigidly about ``hinge`` from ``b0`` with
    its footprint clear of ``obstacles`` (the lidar's hits; the door's own leaf, which moves with
    the hand, ignored within 0.1 m of the start's front)."""
    from skills.manipulation.approach import FOOTPRINT_MARGIN, footprint_clear
    from skills.manipulation.fridge import about_hinge

    if obstacles is None or len(obstacles) == 0:
        return arc
    radius = float(body.desc.footprint_radius) + FOOTPRINT_MARGIN + 0.02
    # a base already standing closer than that to something (the MSR-1 at the kitchen's handle,
    # the counter beside it) may turn as long as it gets no closer
    d0 = float(np.min(np.hypot(*(obstacles - np.array([b0.x, b0.y])).T)))
    radius = min(radius, d0 - 0.01)
    a = 0.0
    while a + step <= arc + 1e-9:
        p = about_hinge(hinge, b0, sign * (a + step))
        if not footprint_clear(np.array([p.x, p.y]), obstacles, radius):
            return a
        a += step
    return arc


async def turn_about_hinge(sk, body: Body, hinge: np.ndarray, sign: float, arc: float) -> str:  # type: ignore[no-untyped-def]
    """Turn the whole robot ``arc`` (rad) in the direction ``sign`` about ``hinge`` from where it stands, in 2-degree
    steps, so the hand on the leaf keeps its distance and angle from the hinge (4.4.3); a wrist load
    over 40 N stops it (the leaf is against something)."""
    from skills.manipulation.fridge import about_hinge

    b_touch = body.base_pose()
    n = max(2, int(math.degrees(arc) / 2))
    poses = [about_hinge(hinge, b_touch, sign * arc * k / n) for k in range(n + 1)]
    body.zero_ft()
    r = await track_odom(body, poses, 0.25, guard=lambda: force_n(body) > 40.0)
    sk.ctx.log(f"{sk.name}: the sweep about the hinge ended ({r})")
    return r


async def sweep_open(sk, body: Body, frame, hinge: np.ndarray, ang: float, target: float) -> str | None:  # type: ignore[no-untyped-def]
    """The paper's sweep (4.4.3): with the door let go of at ``ang``, get round its free edge to
    its inner side, put the closed hand on the inner face near the free edge (felt by the wrist),
    and turn the whole robot about the hinge to ``target`` with the hand pushing the leaf. The
    robot's heading at the start is the one nearest square to the leaf whose footprint, and
    whose turn about the hinge, the lidar sees free. None when it pushed, else the outcome."""
    from skills.manipulation.approach import FOOTPRINT_MARGIN, footprint_clear
    from skills.manipulation.fridge import about_hinge

    sign = frame.opening_sign()

    def rot(v: np.ndarray, a: float) -> np.ndarray:
        c, s_ = math.cos(a), math.sin(a)
        return np.array([c * v[0] - s_ * v[1], s_ * v[0] + c * v[1]])

    u = rot(frame.along, sign * ang)  # the leaf's direction from the hinge
    n_in = rot(-frame.normal, sign * ang)  # its inner face's normal (the cabinet side when shut)
    off = float(getattr(body.kin, "arm_plane_offset", 0.0))
    x_t, z_t = 0.35, 1.0
    r_p = max(0.3, float(frame.width) - 0.08)
    p = hinge + r_p * u + 0.03 * n_in  # where the tip meets the inner face
    obstacles = local_obstacles(body)
    radius = float(body.desc.footprint_radius) + FOOTPRINT_MARGIN + 0.02
    best = None
    psi0 = math.atan2(-n_in[1], -n_in[0])
    for k in (0, 1, 2, 3, 4, 5, 6):
        for sgn in ((1.0,) if k == 0 else (-sign, sign)):  # first turned toward the room side
            psi = psi0 + sgn * math.radians(12.0 * k)
            f = np.array([math.cos(psi), math.sin(psi)])
            left = np.array([-f[1], f[0]])
            touch = p - x_t * f - off * left
            start = touch - 0.15 * f
            tp = Pose2D(float(touch[0]), float(touch[1]), psi)
            route = [start, touch] + [np.array([q.x, q.y]) for q in
                                      (about_hinge(hinge, tp, sign * (target - ang) * j / 6) for j in range(1, 7))]
            if all(footprint_clear(c, obstacles, radius) for c in route):
                best = (Pose2D(float(start[0]), float(start[1]), psi), psi)
                break
        if best is not None:
            break
    if best is None:
        # no room inside the arc (the kitchen: the leaf 40 deg open, the cabinet front behind
        # it): reach round the free edge from beyond it instead and push the inner face
        return await hook_sweep(sk, body, frame, hinge, ang, target, obstacles)
    start, psi = best
    # round the free edge: out beyond it on the leaf's outer side, across, then to the start
    edge = hinge + (float(frame.width) + float(body.desc.footprint_radius) + 0.25) * u
    b = body.base_pose()
    via = [Pose2D(float(w[0]), float(w[1]), yaw) for w, yaw in
           ((edge - 0.35 * n_in, b.yaw), (edge + 0.35 * n_in, psi))]
    for w in via + [start]:
        if await body.base_to(w, timeout=30.0) != "done":
            return sk.fail("not_reachable", "the base could not get round the open door to sweep it")
    await body.close_hand()
    if await body.to_pose(body.palm_for_tip(R_HORIZONTAL, [x_t, off, z_t])) not in ("done", "stalled"):
        await stow(sk, body)
        return sk.fail("not_reachable", "the hand cannot reach out at 1 m")
    await sk.sleep(0.3)
    body.zero_ft()
    r, _ = await creep(body, (1.0, 0.0), 0.03, 0.3, guard=lambda: force_n(body) > 1.5)
    sk.ctx.log(f"{sk.name}: {'the hand is on the inner face' if r == 'guard' else 'no inner face felt; sweeping from here'}")
    await turn_about_hinge(sk, body, hinge, sign, target - ang)
    await arm_back(body, 0.06)
    await leave(sk, body, 0.25)
    return None


def _rot(v: np.ndarray, a: float) -> np.ndarray:
    c, s_ = math.cos(a), math.sin(a)
    return np.array([c * v[0] - s_ * v[1], s_ * v[0] + c * v[1]])


def hook_pose(frame, hinge: np.ndarray, ang: float, target: float, off: float, radius: float,  # type: ignore[no-untyped-def]
              obstacles: np.ndarray | None, reachable) -> tuple[float, Pose2D] | None:
    """Where :func:`hook_sweep` starts, for a leaf open by ``ang``: (how far out ahead of the
    base the hand is held, the base's stand-off pose 0.22 m further out along the leaf facing
    the hinge), the least reach whose stand-off, touch pose and turn about the hinge to
    ``target`` keep the footprint (``radius``) clear of ``obstacles`` and that ``reachable``
    says the arm reaches level at 1 m; None if none."""
    from skills.manipulation.approach import footprint_clear
    from skills.manipulation.fridge import about_hinge

    sign = frame.opening_sign()
    u = _rot(frame.along, sign * ang)
    n_in = _rot(-frame.normal, sign * ang)
    f = -u  # facing the hinge along the leaf
    left = np.array([-f[1], f[0]])
    psi = math.atan2(f[1], f[0])
    p = hinge + max(0.3, float(frame.width) - 0.1) * u + 0.06 * n_in  # the tip, inside the inner face
    for x_t in (0.45, 0.5, 0.55, 0.6, 0.65):
        base = p - x_t * f - off * left
        stand = base - 0.22 * f
        tp = Pose2D(float(base[0]), float(base[1]), psi)
        route = [stand, base] + [np.array([q.x, q.y]) for q in
                                 (about_hinge(hinge, tp, sign * (target - ang) * j / 8) for j in range(1, 9))]
        if all(footprint_clear(c, obstacles, radius) for c in route) and reachable(x_t):
            return x_t, Pose2D(float(stand[0]), float(stand[1]), psi)
    return None


async def hook_sweep(sk, body: Body, frame, hinge: np.ndarray, ang: float, target: float,  # type: ignore[no-untyped-def]
                     obstacles: np.ndarray | None) -> str | None:
    """The sweep when no base pose inside the door's arc is free (a wall beside the hinge keeps
    the held turn to ~40 deg, and the cabinet's front then leaves no room behind the leaf): the
    base stands beyond the free edge facing the hinge along the leaf, the arm held out level so
    the closed hand slides in 6 cm inside the inner face near the edge; the base steps sideways
    until the wrist feels the face, then the whole robot turns about the hinge to ``target``
    (the hand keeps its distance and angle from the hinge, pushing the leaf open). None when it
    pushed, else the outcome."""
    from skills.manipulation.approach import FOOTPRINT_MARGIN, footprint_clear

    sign = frame.opening_sign()
    off = float(getattr(body.kin, "arm_plane_offset", 0.0))
    radius = float(body.desc.footprint_radius) + FOOTPRINT_MARGIN + 0.02
    z_t = 1.0
    chosen = hook_pose(frame, hinge, ang, target, off, radius, obstacles,
                       lambda x: body.solve(body.palm_for_tip(R_HORIZONTAL, [x, off, z_t])) is not None)
    if chosen is None:
        return sk.fail("not_reachable", f"no free pose to sweep the door from (open {math.degrees(ang):.0f} deg)")
    x_t, stand = chosen
    u = _rot(frame.along, sign * ang)
    n_in = _rot(-frame.normal, sign * ang)
    f = -u
    left = np.array([-f[1], f[0]])
    sk.ctx.log(f"{sk.name}: no room inside the door's arc; reaching round its free edge ({x_t:.2f} m out)")
    edge = hinge + (float(frame.width) + 0.15) * u
    b = body.base_pose()
    out = edge - (radius + 0.12) * n_in  # clear of the leaf's outer side, then beyond its edge
    for w in (Pose2D(float(out[0]), float(out[1]), b.yaw), stand):
        if not footprint_clear(np.array([w.x, w.y]), obstacles, radius):
            continue
        if await body.base_to(w, timeout=30.0) != "done":
            return sk.fail("not_reachable", "the base could not get beyond the open door's free edge")
    await body.close_hand()
    if await body.to_pose(body.palm_for_tip(R_HORIZONTAL, [x_t, off, z_t])) not in ("done", "stalled"):
        await stow(sk, body)
        return sk.fail("not_reachable", f"the hand cannot reach out {x_t:.2f} m at 1 m")
    await sk.sleep(0.3)
    await creep(body, (1.0, 0.0), 0.05, 0.22, timeout=10.0)  # the hand slides in along the inner face
    body.zero_ft()
    side = -n_in  # toward the face, in the base's frame
    r, _ = await creep(body, (float(side @ f), float(side @ left)), 0.03, 0.12, guard=lambda: force_n(body) > 1.5)
    sk.ctx.log(f"{sk.name}: {'the hand is on the inner face' if r == 'guard' else 'no inner face felt; sweeping from here'}")
    await turn_about_hinge(sk, body, hinge, sign, target - ang)
    # out the way it came: back along the leaf, clear of its edge, then fold
    await creep(body, (-1.0, 0.0), 0.1, 0.25, timeout=6.0)
    await stow(sk, body)
    return None


async def push_leaf_shut(sk, body: Body, frame, axis: np.ndarray, ang: float, via: list[Pose2D] | None = None) -> str:  # type: ignore[no-untyped-def]
    """Shut a hinged leaf open by ``ang`` toward the robot's side: stand a little ahead of it on
    that side (through ``via``), the closed hand out at 1 m, feel for the leaf gently, then turn
    the whole robot about the hinge ``axis`` back past closed with the hand on the leaf (the
    refrigerator's seal or a door's latch takes it from there); shut when the camera sees no
    leaf off the front. ``frame`` is a :class:`skills.manipulation.fridge.FridgeFrame`."""
    from skills.manipulation.fridge import DOOR_T, about_hinge

    sign = frame.opening_sign()
    yaw = math.atan2(-frame.normal[1], -frame.normal[0])
    R = rz(yaw) @ R_HORIZONTAL
    tip0 = np.array([*(frame.hinge + (DOOR_T + 0.005) * frame.normal + 0.40 * frame.along), 1.0])
    fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    grip = Grip("push", R, tip0, -0.1 * fwd, np.zeros(3))
    p0 = plan_approach(body, grip, yaw, Surface(height=1.0, centre=tip0.tolist(), edge_point=tip0.tolist()))
    if p0 is None:
        return sk.fail("not_reachable", "no base pose reaches the leaf's face")
    ahead = ang + math.radians(4.0)  # a little ahead of the leaf: the hand starts off its face
    start = about_hinge(axis, p0, sign * ahead)
    # from the leaf's measurement on, one odometry-carried frame: the open leaf in the lidar's
    # view can throw the localiser off mid-drive (bedroom door, eval seed 3: the estimate jumped
    # 6 m while the base went round the leaf, so it never reached it)
    if body.frozen is None:
        body.freeze()
    for w in via or []:
        if await body.base_to(w, timeout=30.0) != "done":
            return sk.fail("not_reachable", "the base could not get round the open leaf")
    if await body.base_to(start) != "done":
        bp = body.base_pose()
        facing = normalize_angle(bp.yaw - (yaw + sign * ang))
        if abs(facing) > math.radians(35.0):
            return sk.fail("not_reachable", "the base did not reach the open leaf's side")
        sk.ctx.log(f"{sk.name}: pushing from here (the start pose ahead of the leaf is not free)")
    await body.close_hand()
    off = float(getattr(body.kin, "arm_plane_offset", 0.0))
    if await body.to_pose(body.palm_for_tip(R_HORIZONTAL, [0.35, off, 1.0])) not in ("done", "stalled"):
        await stow(sk, body)
        return sk.fail("not_reachable", "the hand cannot reach out at 1 m")
    await sk.sleep(0.3)
    body.zero_ft()
    # a free-swinging leaf gives at a light touch: feel for it gently
    r, _ = await creep(body, (1.0, 0.0), 0.03, 0.35, guard=lambda: force_n(body) > 1.2)
    if r != "guard":
        sk.ctx.log(f"{sk.name}: the hand felt no leaf in reach; turning back about the hinge from here")
    b_touch = body.base_pose()
    n = max(2, int(math.degrees(ang) / 2))
    total = ang + math.radians(2.0)
    poses = [about_hinge(axis, b_touch, -sign * total * k / n) for k in range(n + 1)]
    body.zero_ft()
    r = await track_odom(body, poses, 0.25, guard=lambda: force_n(body) > 40.0)
    sk.ctx.log(f"{sk.name}: the sweep back about the hinge ended ({r})")
    await arm_back(body, 0.06)
    await leave(sk, body, 0.25)
    left = await look_at_leaf(sk, body, frame, frame.hinge, 0.0)
    if left is not None and left > math.radians(6.0):
        return sk.fail("door_stuck", f"the leaf is still {math.degrees(left):.0f} deg open")
    return SUCCEEDED


class CloseFridgeParams(_P):
    location: str = Field("refrigerator", description="the refrigerator's location in the world (its annotation gives the hinge side)")


class CloseFridge(ManipulationSkill):
    """Measure how far the refrigerator's door stands open (the leaf's points about the hinge, in
    depth), stand on its outer side a little ahead of it with the closed hand at the height of the
    handle, and turn the whole robot about the hinge back to shut: the hand meets the leaf and
    pushes it into the magnetic seal. Shut only when the closed door is measured
    (``fridge_seen_shut``): the lidar sees the front face across the door's width, or, when the
    scan decides nothing, depth sees the front plane and the handle where the closed door
    carries them; "no leaf seen" is never taken for shut. One more push if the leaf is still seen open, else ``door_stuck``
    with what was measured."""

    name = "close_fridge"
    Params = CloseFridgeParams
    outcomes = (SUCCEEDED, "door_stuck", "not_found", "not_reachable", FAILED)
    requires = ("base", "arm", "gripper", "wrist_ft", "camera")

    async def run(self) -> str:
        from skills.manipulation.fridge import fridge_frame

        frame = self.located(fridge_frame, self.params.location, "the refrigerator")
        if frame is None:
            return FAILED
        body = self.body()
        await stow(self, body)
        ang = await look_at_leaf(self, body, frame, frame.hinge, None, strict=True)
        for guess in (80.0, 45.0):  # not ahead (beside the leaf after the kitchen's sweep): where it would be
            if ang is not None:
                break
            ang = await look_at_leaf(self, body, frame, frame.hinge, frame.opening_sign() * math.radians(guess), strict=True)
        if ang is None:
            return self.fail("not_found", f"no open door of the {frame.name} in view")
        self.ctx.log(f"close_fridge: the door is {math.degrees(ang):.0f} deg open")
        for attempt in range(2):  # the push, and one more if the door is seen still open
            r = await push_leaf_shut(self, body, frame, frame.hinge, ang)
            await hand_back_pose(self, body)  # the check below reads the lidar in the localiser's map
            if r != SUCCEEDED:
                return r
            # push_leaf_shut's look only says no leaf was seen off the front (it may be out of
            # view, or the push met nothing): shut only when the closed door is measured
            shut, why = await fridge_seen_shut(self, body, frame)
            self.ctx.log(f"close_fridge: {'shut' if shut else 'not confirmed shut'}: {why}")
            if shut:
                return SUCCEEDED
            again = await look_at_leaf(self, body, frame, frame.hinge, ang, strict=True)
            if again is None or attempt == 1:
                break
            self.ctx.log(f"close_fridge: the door is still {math.degrees(again):.0f} deg open; pushing once more")
            ang = again
        return self.fail("door_stuck", f"after the push the {frame.name}'s closed door is not measured: {why}")


@dataclass(frozen=True)
class _FrontLine:
    """The closed refrigerator door's front face as a doorway line for :func:`doorway_seen`."""

    name: str
    centre: np.ndarray
    width: float
    hinge: np.ndarray
    along: np.ndarray
    room: str = ""


async def fridge_seen_shut(sk, body: Body, frame) -> tuple[bool, str]:  # type: ignore[no-untyped-def]
    """Whether the refrigerator's door is measured closed, by a positive measurement (never by
    nothing seen). First the lidar (its plane, ~0.18 m up on the HSR, cuts the door, which
    reaches the floor): the navigation door layer's line test on the closed front face, tight
    (3 cm, no 10 cm stretch unaccounted for) since a fridge door is narrow and thin: ``closed``
    is shut, ``open`` is not. When the scan says neither (no lidar, line not in view), depth:
    looking at the closed door's front, the front plane within 3 cm of the map's and the handle
    bar off it where the closed door carries it (within 6 cm of ``width - 6 cm`` from the hinge
    along the front). The reason says what was measured."""
    from skills.manipulation.fridge import find_fridge_handle

    start = frame.front - (frame.width / 2) * frame.along
    line = _FrontLine(frame.name, np.asarray(frame.front, float), float(frame.width), start, frame.along)
    state, why = await doorway_seen(sk, body, line, min_gap=0.10, tolerance=0.03)
    if state == "closed":
        return True, f"the lidar sees the front face across the door ({why})"
    if state == "open":
        return False, f"the lidar sees the door open ({why})"
    for _ in range(2):
        await aim(sk, np.array([*frame.front, 0.95]), body)
        await sk.sleep(0.3)
        got = find_fridge_handle(body.local_image(sk.ctx.robot.camera.capture()), frame)
        if got is not None:
            break
    if got is None:
        return False, f"the lidar: {state} ({why}); no front plane with a handle seen where the closed door stands"
    h, plane = got
    along = float((h[:2] - frame.hinge) @ frame.along)
    want = frame.width - 0.06
    ok = abs(plane) < 0.03 and abs(along - want) < 0.06
    return ok, (f"the lidar: {state} ({why}); front plane {plane * 100:+.1f} cm off the closed door's, handle {along:.2f} m along from the hinge "
                f"(closed: {want:.2f} m)")


R_PALM_UP = np.column_stack([[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]])
"""Palm facing up, fingers pointing up and closing across the robot's y axis: a hand held out
to be given something."""


class TakeParams(_P):
    timeout: float = Field(20.0, gt=0.0, description="seconds to wait for the person to put something in the hand")
    load: float = Field(0.5, gt=0.0, description="wrist force change (N) that means something arrived in the hand")
    what: str = Field("", description="the object's name, written to `held` once it is in the hand")


class TakeFromPerson(ManipulationSkill):
    """Give Me a Hand: face the person the camera sees at arm's length, hold the open hand out
    palm up at their chest height, and close it when the wrist feels something arrive (its
    weight); confirm by the finger gap. Where they stand and how tall they are come from the people
    detector (:mod:`skills.manipulation.person_view`); a ``person`` input is only where to look
    first. ``nothing_given`` leaves the hand open and withdraws it; ``not_found``: nobody seen."""

    name = "take_from_person"
    Params = TakeParams
    outcomes = (SUCCEEDED, "nothing_given", "grasp_failed", "not_found", "not_reachable", FAILED)
    inputs = {"person": Person}
    outputs = {"held": str}
    requires = ("base", "arm", "gripper", "wrist_ft")

    async def run(self) -> str:
        from skills.manipulation.person_view import approach_person, hold_out_pose

        body = self.body()
        person, outcome, why = await approach_person(self, body, self.read("person"))  # 0.9 m away, facing them
        if person is None:
            return self.fail(outcome, why)
        await body.open_hand()
        T = hold_out_pose(body, R_PALM_UP, person, (0.45, 0.4, 0.35, 0.3))
        if T is None or await body.to_pose(T) not in ("done", "stalled"):
            return self.fail("not_reachable", "the hand cannot reach out palm up at chest height")
        await self.sleep(0.5)
        body.zero_ft()
        self.ctx.log("take_from_person: holding the hand open, waiting for the object")
        arrived = await self.until(lambda: force_n(body) > self.params.load, timeout=self.params.timeout)
        if not arrived:
            await stow(self, body)
            return self.fail("nothing_given", f"nothing arrived in the hand within {self.params.timeout:.0f} s")
        await self.sleep(0.3)  # let the person's hand leave it
        await body.close_hand()
        await self.sleep(0.3)
        if body.gap() < body.p.min_gap:
            await body.open_hand()
            await stow(self, body)
            return self.fail("grasp_failed", f"the fingers closed on nothing (gap {body.gap() * 1000:.0f} mm)")
        # bring it in toward the body, still palm up
        await body.shift((-0.1, 0.0, 0.0), speed=0.1)
        self.write("held", self.params.what)
        self.ctx.log(f"take_from_person: holding it (gap {body.gap() * 1000:.0f} mm)")
        return SUCCEEDED


class CloseDoorParams(_P):
    door: str = Field(description="the doorway's name in the world file, e.g. 'bedroom door'")


class CloseDoor(ManipulationSkill):
    """Shut a hinged door from the room it opens into (where ``open_door`` leaves the robot):
    measure the leaf's angle in depth, get round its free edge to its room side, and push it
    shut by turning the whole robot about the hinge with the closed hand on the leaf; the latch
    catches when it is closed. Shut only when the camera sees no leaf off the doorway's plane and
    the lidar sees the leaf across the doorway's line (``doorway_seen``); else ``door_stuck``."""

    name = "close_door"
    Params = CloseDoorParams
    outcomes = (SUCCEEDED, "door_stuck", "not_found", "not_reachable", FAILED)
    requires = ("base", "arm", "gripper", "wrist_ft", "camera")

    async def run(self) -> str:
        from skills.manipulation.doors import door_frame
        from skills.manipulation.fridge import DOOR_T, FridgeFrame

        d = self.located(door_frame, self.params.door, "the doorway")
        if d is None:
            return FAILED
        body = self.body()
        await stow(self, body)
        # the leaf's room-side face runs through the hinge axis (the sim and most doors): a frame
        # whose nominal axis sits one thickness behind it, so the leaf geometry reads the same
        frame = FridgeFrame(d.name, d.centre - DOOR_T * d.normal, d.normal, d.hinge - DOOR_T * d.normal, d.width, 2.0)
        sign = frame.opening_sign()
        # turn to face where the leaf should be (it may be behind a robot that drove through)
        from skills.manipulation.body import heading_to

        b = body.base_pose()
        a60 = math.atan2(d.along[1], d.along[0]) + sign * math.radians(60.0)
        m60 = d.hinge + 0.45 * np.array([math.cos(a60), math.sin(a60)])
        await body.base_to(Pose2D(b.x, b.y, heading_to(b, m60)), timeout=10.0)
        b = body.base_pose()
        ang = None
        for guess in (math.radians(80.0), math.radians(45.0)):
            a0 = math.atan2(d.along[1], d.along[0]) + sign * guess
            mid = d.hinge + 0.45 * np.array([math.cos(a0), math.sin(a0)])
            await aim(self, np.array([mid[0], mid[1], 0.9]), body)
            await self.sleep(0.2)
            from skills.manipulation.fridge import leaf_angle

            ang = leaf_angle(self.ctx.robot.camera.capture(), frame)
            if ang is not None:
                break
        if ang is None:
            return self.fail("not_found", f"no open leaf of {d.name} in view")
        self.ctx.log(f"close_door: {d.name} is {math.degrees(ang):.0f} deg open")
        # round the free edge: a point beyond it on the leaf's line, then the start
        a = math.atan2(d.along[1], d.along[0]) + sign * ang
        u = np.array([math.cos(a), math.sin(a)])
        clear = float(body.desc.footprint_radius) + 0.25
        beyond = d.hinge + (d.width + clear) * u
        side = np.array([-u[1], u[0]]) * sign  # the leaf's room-side face normal
        w1 = beyond + 0.1 * side
        via = [Pose2D(float(w1[0]), float(w1[1]), b.yaw)]
        r = await push_leaf_shut(self, body, frame, d.hinge, ang, via=via)
        if r != SUCCEEDED:
            return r
        # the depth look only says no leaf was seen off the doorway (it may be out of view, or the
        # push met nothing): shut only when the laser sees the leaf across the doorway's line
        state, why = await doorway_seen(self, body, d)
        self.ctx.log(f"close_door: the lidar sees {d.name} {state} ({why})")
        if state != "closed":
            return self.fail("door_stuck", f"after the push the lidar does not see {d.name} shut: {state} ({why})")
        return SUCCEEDED


async def doorway_seen(sk, body: Body, d, min_gap: float = 0.55, tolerance: float = 0.12) -> tuple[str, str]:  # type: ignore[no-untyped-def]
    """``open`` / ``closed`` / ``unknown`` for the doorway ``d`` (a :class:`doors.DoorFrame`) from
    lidar scans, by the navigation door layer's test (:class:`skills.navigation.doors.DoorLayer`:
    beams ending on the doorway's line are the leaf, beams beyond it pass through; closed only
    when the leaf accounts for the whole width; ``min_gap`` and ``tolerance`` as the layer's,
    tighter for a refrigerator's front). The base first turns to face the doorway's
    centre so the line is in the laser's field; the reason gives the beam counts."""
    from skills.manipulation.body import heading_to
    from skills.navigation.doors import DoorEntry, DoorLayer

    robot = sk.ctx.robot
    if not robot.has("lidar"):
        return "unknown", "no lidar"
    b = body.base_pose()
    await body.base_to(Pose2D(b.x, b.y, heading_to(b, d.centre)), timeout=10.0)
    await sk.sleep(0.3)
    free = d.hinge + d.width * d.along
    entry = DoorEntry(name=d.name, between=(d.room, d.room), start=(float(d.hinge[0]), float(d.hinge[1])),
                      end=(float(free[0]), float(free[1])))
    layer = DoorLayer(None, [entry], min_gap=min_gap, tolerance=tolerance)
    st = layer.doors[d.name]
    for _ in range(3):  # a few scans: the state settles only on informative ones
        s = robot.lidar.scan()
        r = np.asarray(s.ranges, float)
        a = s.angle_min + np.arange(len(r)) * s.angle_increment
        m = np.asarray(s.pose, float)
        if body.frozen is not None:  # into the frame the motion was driven in
            m = body.base_pose().compose(_inverse_pose(robot.base.pose)).matrix() @ m
        layer.observe(r, a, (float(m[0, 3]), float(m[1, 3]), math.atan2(m[1, 0], m[0, 0])), range_max=float(s.range_max))
        if st.state != "unknown":
            break
        await sk.sleep(0.2)
    return st.state, f"{st.blocked} beams end on the leaf's line, {st.through} pass through"
