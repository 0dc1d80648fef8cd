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

import numpy as np
from pydantic import Field

from engine.skill import FAILED, SUCCEEDED
from robots.hal import Pose2D
from skills.manipulation.approach import plan_approach
from skills.manipulation.body import R_HORIZONTAL, Body, rz, to_base, to_map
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
from skills.manipulation.skills import ManipulationSkill, _P, to_base_dir
from skills.perception.models import Surface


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
    return body.gap() - g.opening(g.command_range[0]) > 0.012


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


class DrawerParams(_P):
    location: str = Field("drawer cabinet", description="the cabinet's location in the world (the robot stands at its approach pose)")
    drawer: int = Field(1, ge=1, le=6, description="which drawer, counted from the bottom")
    attempts: int = Field(2, ge=1, le=4, description="grasps of the handle, each after looking again")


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
            grip = Grip("drawer", R, h + 0.02 * fwd, -0.12 * fwd, np.zeros(3))
            goal = plan_approach(body, grip, b.yaw, Surface(height=float(h[2]), centre=h.tolist(), edge_point=h.tolist()))
            if goal is None:
                return self.fail("not_reachable", "no base pose reaches the handle")
            # unfold the arm 20 cm further back (it sweeps forward on the way down), then creep in
            back = Pose2D(goal.x - 0.2 * fwd[0], goal.y - 0.2 * fwd[1], goal.yaw)
            if await body.base_to(back) != "done":
                return self.fail("not_reachable", "the base did not reach the handle")
            await body.open_hand(angle_for_gap(body.desc.gripper, HANDLE_GAP))
            staged = Grip("drawer", R, h - 0.25 * fwd, np.zeros(3), grip.lift)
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
            if holding_something(body):
                left = await centre_on(body, (0.0, 0.0, 1.0))
                self.ctx.log(f"open_drawer: closed on the handle, {left:.0f} N left after centring")
            if not holding_something(body):
                reasons.append(f"the fingers closed on nothing (gap {body.gap() * 1000:.0f} mm)")
                await body.open_hand()
                await arm_back(body)
                await stow(self, body)
                await body.base_rel(-0.1, timeout=6.0)
                continue
            await self.sleep(0.3)
            body.zero_ft()
            feel = StopFeel(body)
            r, travel = await creep(body, (-1.0, 0.0), 0.06, 0.5, guard=lambda: feel() or not holding_something(body), settle=2)
            still = holding_something(body)
            self.ctx.log(f"open_drawer: pull ended ({r}) after {travel * 100:.0f} cm, load {feel.baseline or 0:.0f} N, "
                         f"{'holding' if still else 'hand closed'}")
            await body.open_hand()
            await leave(self, body)
            self.write("drawer.opening", float(travel))
            if r == "guard" and still and travel < 0.05:
                return self.fail("drawer_stuck", f"the drawer held against {STOP_N:.0f} N after {travel * 100:.0f} cm")
            if r == "guard" and still:
                self.ctx.log(f"open_drawer: pulled {travel * 100:.0f} cm to the stop")
                return SUCCEEDED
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


del to_base, to_map
