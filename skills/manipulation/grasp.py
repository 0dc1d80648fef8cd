"""Running one arm motion of 4.3, and confirming the grasp from what the hand measures.

A grasp is confirmed twice, by the hand's own sensors and never by contact points or the object's
true centre: after closing, the **finger gap** must stay open by more than ``min_gap`` (the fingers
stalled on something), and on lifting, the **wrist force-torque** reading (zeroed with the empty
hand at the pre-grasp, in the same orientation) must change by the object's weight, more than
``min_load``. A hand that closed on nothing, or on something that slid out or stayed on the table,
fails one of the two, and :func:`execute` says which.

The vertical motions press the fingertips down onto the support surface until the wrist feels it
(the paper's impedance push-down, here a force-guarded line) and rise a few millimetres before
closing, so a perception error in height does not matter; suction presses the nozzle the same way
and trusts the pump's pressure sensor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from skills.manipulation.body import Body, pose, to_base, to_map
from skills.manipulation.motions import Grip

CONTACT_N = 3.0
"""Wrist force change that means the hand touched something (N)."""
STAGE_BACK = 0.12
"""How much further back the base stands while a straight-arm grasp unfolds the arm (m)."""
COLLISION_N = 12.0
"""Wrist force change that stops a horizontal approach: the hand hit something."""


@dataclass
class Result:
    ok: bool
    reason: str = ""
    gap: float = 0.0
    load: float = 0.0
    tip_z: float | None = None
    """Where the finger tips closed (map z, encoders and FK): a hand from above stops where the
    wrist feels the object's top or the support, not at the height it aimed for."""


def _R_base(body: Body, grip: Grip) -> np.ndarray:
    b = body.base_pose()
    c, s = math.cos(b.yaw), math.sin(b.yaw)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ grip.R


def _palm(body: Body, grip: Grip, tip_map: np.ndarray) -> np.ndarray:
    return body.palm_for_tip(_R_base(body, grip), to_base(body.base_pose(), tip_map))


async def stage(body: Body, grip: Grip) -> str:
    """Bring the hand to the pre-grasp safely: first to the grasp height (or above it) near the
    body, then along a line (4.3.1: "vertically lift the gripper to the target height and then
    linearly move the gripper forward"); the flipped low grasp comes down from above (4.3.4)."""
    pre = grip.tip + grip.pre
    R = _R_base(body, grip)
    near = to_base(body.base_pose(), pre)
    candidates = []
    if grip.flip or grip.vertical:
        candidates.append(near + np.array([0.0, 0.0, 0.25 if grip.flip else 0.05]))
    candidates += [np.array([max(near[0] - d, 0.15), near[1], near[2]]) for d in (0.12, 0.06)]
    candidates.append(near)  # none nearer the body reachable: the lift still goes first
    for tip in candidates:
        T = body.palm_for_tip(R, tip)
        q = body.solve(T)
        if q is not None:
            # the torso lift first, the arm folded (4.3.1: "vertically lift the gripper to the
            # target height"), then the arm unfolds at that height, close to the body
            lift = {n: float(v) for n, v, pr in zip(body.names, q[1:], body.kin.prismatic[1:]) if pr}
            if lift:
                # the folded hand rises to 5 cm over the staged palm's height before it unfolds:
                # raised only to the staging lift, the HSR's hand (beside the body, 0.7 m up)
                # swept into the front edge of a 0.79 m table from below (place seed 223)
                rise = float(T[2, 3] - body.ee()[2, 3]) + 0.05
                upper = body.kin.limits[1]
                now = dict(zip(body.names, body.q()[1:]))
                lift = {n: float(min(max(v, now[n] + rise), upper[1 + body.names.index(n)])) for n, v in lift.items()}
                r = await body.joints(lift)
                if r != "done":
                    return r
            r = await body.to_pose(T)
            if r == "stalled" and float(np.linalg.norm(body.ee()[:3, 3] - T[:3, 3])) < 0.03:
                r = "done"
            if r != "done":
                return r
            break
    T_pre = body.palm_for_tip(R, near)
    r = await body.line(T_pre, speed=0.15)
    if r == "unreachable":
        r = await body.to_pose(T_pre)
    if r == "stalled" and float(np.linalg.norm(body.ee()[:3, 3] - T_pre[:3, 3])) < 0.03:
        r = "done"  # the joints lag their goal under load; the hand is where it should be
    return r


async def execute(sk, body: Body, grip: Grip) -> Result:  # type: ignore[no-untyped-def]
    """One attempt of ``grip`` from where the base stands. The hand ends holding the object above
    its grasp pose (``ok``), or open and back at the pre-grasp (not ``ok``, with the reason)."""
    p = body.p
    robot = sk.ctx.robot
    suction = grip.motion == "suction"
    if suction:
        r = await body.open_hand(0.0)
    elif grip.vertical and grip.width > 0.0:  # from above: open to the object's width and a margin
        r = await body.open_hand(body.desc.gripper.open_angle_for(grip.width + OPEN_MARGIN))
    else:
        r = await body.open_hand()
    await body.align(_palm(body, grip, grip.tip))
    backed = 0.0
    if grip.base_advance:
        # the arm unfolds in a joint-space sweep down in front of the body; for a tall thing on a
        # low table the finger tips swept its top (a water bottle knocked over): unfold further
        # back, the arm in the same pose relative to the base, and let the base bring it in
        b = body.base_pose()
        backed = STAGE_BACK
        await body.base_rel(-backed, timeout=8.0)
        grip = replace(grip, pre=grip.pre - backed * np.array([math.cos(b.yaw), math.sin(b.yaw), 0.0]),
                       base_advance=grip.base_advance + backed)
    r = await stage(body, grip)
    if r != "done":
        pre = to_base(body.base_pose(), grip.tip + grip.pre)
        return Result(False, f"the hand cannot reach the pre-grasp pose ({r}; tip {np.round(pre, 3).tolist()} in the base frame)")
    await sk.sleep(0.3)
    body.zero_ft()
    if grip.vertical:
        # press down past the surface until the wrist feels it, then ease off
        goal = grip.tip - np.array([0.0, 0.0, 0.02])  # as reachable_from checks it
        if suction:
            await body.wait(robot.suction.command(True), 2.0)
        touch = lambda: float(np.linalg.norm(body.force())) > CONTACT_N
        # quickly to 2 cm above where the finger ends should meet the support, then slowly: the
        # guard stops the hand within a tick, and at 5 cm/s the arm was already pressing 80 N
        near = grip.tip + np.array([0.0, 0.0, p.finger_end + 0.02])
        r = "done"
        if not suction and near[2] < to_map(body.base_pose(), body.tip())[2] - 0.01:
            r = await body.line(_palm(body, grip, near), speed=0.05, guard=touch)
        if r == "done":
            r = await body.line(_palm(body, grip, goal), speed=0.015 if not suction else 0.05, guard=touch)
        sk.ctx.log(f"grasp: descent {r} at tip height {to_map(body.base_pose(), body.tip())[2]:.3f} ({np.linalg.norm(body.force()):.1f} N)")
        if r not in ("done", "guard"):
            return await _abort(sk, body, grip, f"the descent stopped ({r})")
        if suction:
            await sk.sleep(0.4)
            if not robot.suction.pressure_sensor:
                await body.wait(robot.suction.command(False), 2.0)
                return await _abort(sk, body, grip, "no vacuum built up on the nozzle")
        elif _arc_hand(body):
            await unload(body)
        else:
            await body.shift([0.0, 0.0, p.ease_off + _swing(body, grip)], speed=0.02)
    elif grip.base_advance:
        # 4.3.3: the arm stays stretched, the base brings it in; the wrist guards the advance
        await sk.sleep(0.2)
        body.zero_ft()
        r = await body.base_rel(grip.base_advance, guard=lambda: float(np.linalg.norm(body.force())) > COLLISION_N, timeout=10.0)
        if r == "guard":
            f = body.force()
            await body.base_rel(-0.03, timeout=5.0)
            return await _abort(sk, body, grip, f"the wrist felt {np.linalg.norm(f):.1f} N during the base advance")
    else:
        r = await body.line(_palm(body, grip, grip.tip), speed=0.08, guard=lambda: float(np.linalg.norm(body.force())) > COLLISION_N)
        if r == "guard":
            return await _abort(sk, body, grip, "the hand hit something on its way in")
        if r == "stalled" and _tip_error(body, grip.tip) < 0.025:
            r = "done"  # the joints lag their goal under load, the finger tips are where they should be
        if r != "done":
            at = to_map(body.base_pose(), body.tip())
            return await _abort(sk, body, grip, f"the line to the grasp failed ({r}; tip at {np.round(at, 3).tolist()}, "
                                                f"aimed at {np.round(grip.tip, 3).tolist()})")
    gap = 0.0
    tip_at = to_map(body.base_pose(), body.tip())
    sk.ctx.log(f"grasp: tip at {[round(float(v), 3) for v in tip_at]}, aimed at {[round(float(v), 3) for v in grip.tip]}")
    if not suction:
        if grip.vertical and _arc_hand(body):
            closed = await close_riding(sk, body, grip.width)
            sk.ctx.log(f"grasp: riding close {closed}")
        await body.close_hand()
        await sk.sleep(0.3)
        gap = body.gap()
        sk.ctx.log(f"grasp: closed, finger gap {gap * 1000:.0f} mm")
        if gap < p.min_gap:
            return await _abort(sk, body, grip, f"the fingers closed on nothing (finger gap {gap * 1000:.0f} mm)")
    tip_before = body.tip()
    lift = grip.lift
    r = await body.shift(to_base_vec(body, lift), speed=0.06)
    b = body.base_pose()
    toward = -0.04 * np.array([math.cos(b.yaw), math.sin(b.yaw), 0.0])  # (map) toward the base
    for alt in (grip.lift * 0.5, grip.lift * 0.25, grip.lift * 0.5 + toward):
        if r != "unreachable":  # at the top of the arm's reach: a shorter lift, or up and back, still tells
            break
        lift = alt
        r = await body.shift(to_base_vec(body, lift), speed=0.06)
    await sk.sleep(0.4)
    if suction:
        if not robot.suction.pressure_sensor:
            return await _abort(sk, body, grip, "the suction lost the object while lifting")
        return Result(True, "", gap, 0.0, float(tip_at[2]))
    rose = float(body.tip()[2] - tip_before[2])
    f = body.force_base()
    sk.ctx.log(f"grasp: lift {r} ({rose * 1000:.0f} mm), wrist force {np.round(f, 2).tolist()} N (base frame), gap {body.gap() * 1000:.0f} mm")
    held, why = confirm_hold(rose, float(lift[2]), f, body.gap(), p.min_gap, p.min_load)
    if not held:
        return await _abort(sk, body, grip, why)
    return Result(True, "", gap, float(np.linalg.norm(f)), float(tip_at[2]))


WEIGHT_SHARE = 0.6
WEIGHT_CHECK_N = 5.0
"""A wrist force change over this after lifting must point down by at least ``WEIGHT_SHARE`` (a
weight hanging from the hand); a hand pressed on or caught on something feels it sideways or
upwards. Under it the direction decides nothing: after a lift from above the simulated sensor
reads 1-3 N sideways beside the weight of a spoon or a candle truly held (both robots)."""


def confirm_hold(rose: float, lift: float, force_base: np.ndarray, gap: float, min_gap: float,
                 min_load: float) -> tuple[bool, str]:
    """Whether the hand holds the object after lifting, from what it measures: the finger tips rose
    (encoders and FK: a lift that did not happen, under 1 cm, proves nothing), the wrist force changed by at
    least ``min_load`` and, when that change is a large one, mostly downwards (``base_footprint``,
    the sensor reads a hanging weight as +z; see ``WEIGHT_SHARE``), and the fingers stayed apart
    (an HSR's finger tips met under a chocolate bar that rode up between its pads: the wrist read
    0.7-1.3 N, yet the bar had stayed on the table). Returns (held, the reason when not)."""
    f = np.asarray(force_base, float)
    n = float(np.linalg.norm(f))
    if rose < min(0.5 * lift, 0.01):
        return False, f"the hand did not rise while lifting ({rose * 1000:.0f} of {lift * 1000:.0f} mm): nothing proves a hold"
    if n < min_load:
        return False, f"no load on the wrist after lifting ({n:.2f} N): the object slipped or stayed"
    if n > WEIGHT_CHECK_N and f[2] < WEIGHT_SHARE * n:
        return False, (f"the wrist force after lifting is no weight ({np.round(f, 2).tolist()} N, base frame): the hand "
                       "touches something, it does not carry it")
    if gap < min_gap:
        return False, "the object slipped out while lifting (the fingers closed)"
    return True, ""


OPEN_MARGIN = 0.03
"""A hand from above opens to the object's width plus this."""


def _swing(body: Body, grip: Grip) -> float:
    """How far the finger ends move down (along the palm's axis) as the hand closes from its
    opening onto the object: the HSR's fingers turn about proximal joints (length L), their ends
    dropping by L (cos q_closed - cos q_open); a parallel gripper's do not move."""
    g = body.desc.gripper
    spec = getattr(g, "spec", None)
    if spec is None or spec.kind != "hsr_hand" or not grip.width:
        return 0.0
    q_open, q_shut = g.open_angle_for(grip.width + OPEN_MARGIN), g.open_angle_for(grip.width)
    return max(0.0, float(spec.proximal_length) * (math.cos(q_shut) - math.cos(q_open)))


RIDE = 0.0015
"""How far above the support the finger ends stay while a hand from above closes (m)."""
UNLOAD_N = 1.0
"""Wrist force under which the finger ends no longer press on the support (N)."""
CLOSE_STEP = 0.004
"""Finger-gap step of the riding close (m): the finger ends drop at most ``tan q`` x half of it
between the palm's rise and the fingers' step (1.3 mm from a 8 cm opening)."""
FINE_STEP = 0.0015
FINE_FROM = 0.008
"""Finer steps from this much over the perceived width (m)."""
STALL_GAP = 0.0006
"""The fingers stopped on the object when the gap stays this much over the step's aim (m); in
free air they lag it by 0.2-0.4 mm."""


def _arc_hand(body: Body) -> bool:
    """A hand whose finger ends move along the palm's axis as it closes (the HSR's, whose proximal
    links turn about the palm): a grasp from above has to ride it (:func:`close_riding`)."""
    spec = getattr(body.desc.gripper, "spec", None)
    return spec is not None and spec.kind == "hsr_hand" and bool(spec.proximal_length)


def finger_reach(body: Body, open_angle: float) -> float:
    """How far the finger ends reach out along the palm axis at ``open_angle``, by the FK of the
    finger joints (to a constant): the proximal link (length L) turns by q about the palm and the
    distal pad keeps its orientation (it turns by -q, the mimic rule), so the ends sit at L cos q."""
    return float(body.desc.gripper.spec.proximal_length) * math.cos(open_angle)


async def unload(body: Body) -> str:
    """After the descent guard the finger ends press on the support: the hand rises until the wrist
    no longer feels it (the paper's push-down is an impedance; this is its contact point), then
    ``RIDE`` more. Returns how the rise ended."""
    r = await body.shift([0.0, 0.0, 0.015], speed=0.01, guard=lambda: float(np.linalg.norm(body.force())) < UNLOAD_N)
    await body.shift([0.0, 0.0, RIDE], speed=0.01)
    return r


async def close_riding(sk, body: Body, width: float = 0.0) -> str:  # type: ignore[no-untyped-def]
    """Close a hand from above with its finger ends riding just over the support: each step the
    palm first rises by what the fingers' arc will bring their ends down (:func:`finger_reach`
    of the step's angle less the measured one), then the fingers close one ``CLOSE_STEP``; ends
    when they stop on the object (``"stalled"``, the gap held open) or meet (``"closed"``). Within
    ``FINE_FROM`` of the object's perceived ``width`` (and all the way for a hand opened fully) the
    steps are ``FINE_STEP``: a position step goes through whatever is in its way, so the step that
    meets the object may press into it by no more than that.
    Before, the hand closed in one go after rising by the arc's estimate to the perceived width:
    the ends swung 26-30 N into the table and the fingers stalled on it, short of the object."""
    g = body.desc.gripper
    lo = g.command_range[0]
    q = g.open_angle_for(body.gap())
    # the palm's height is kept by the FK from where the close began, not step by step: sub-
    # millimetre shifts fell short under load and the ends sank 1.8 mm in 20 steps onto the table
    z0, reach0, z_aim = float(body.ee()[2, 3]), finger_reach(body, q), float(body.ee()[2, 3])
    for _ in range(60):
        now = body.gap()
        aim = now - (CLOSE_STEP if width > 0.0 and now > width + FINE_FROM else FINE_STEP)
        q_next = max(g.open_angle_for(aim), lo)
        if q_next >= q - 1e-4 and aim > g.opening(lo):
            q_next = q - 0.02
        z_aim = max(z_aim, z0 + finger_reach(body, q_next) - reach0)
        rise = z_aim - float(body.ee()[2, 3])
        if rise > 2e-4:
            await body.shift([0.0, 0.0, rise], speed=0.03)
        await body.wait(body.robot.gripper.command(q_next, 0.12), 1.5)
        gap = body.gap()
        if gap > aim + STALL_GAP:
            return "stalled"
        q = g.open_angle_for(gap)
        if q_next <= 0.0:  # past parallel the ends rise again: nothing between them
            return "closed"
    return "steps"


def _tip_error(body: Body, tip_map: np.ndarray) -> float:
    return float(np.linalg.norm(to_map(body.base_pose(), body.tip()) - tip_map))


async def _abort(sk, body: Body, grip: Grip, reason: str) -> Result:  # type: ignore[no-untyped-def]
    """Open the hand and go back to the pre-grasp (up, or backwards with the base)."""
    robot = sk.ctx.robot
    if grip.motion == "suction" and robot.has("suction"):
        await body.wait(robot.suction.command(False), 2.0)
    else:
        await body.open_hand()
    if grip.base_advance:
        await body.base_rel(-grip.base_advance, timeout=10.0)
    else:
        T = body.ee()
        await body.line(pose(T[:3, :3], T[:3, 3] + to_base_vec(body, grip.pre)), speed=0.1)
    return Result(False, reason)


def to_base_vec(body: Body, v_map: np.ndarray) -> np.ndarray:
    b = body.base_pose()
    c, s = math.cos(b.yaw), math.sin(b.yaw)
    return np.array([c * v_map[0] + s * v_map[1], -s * v_map[0] + c * v_map[1], v_map[2]])


async def retreat(sk, body: Body, grip: Grip) -> str:  # type: ignore[no-untyped-def]
    """After a grasp: leave the way the hand came (back along the approach, or the base backs off),
    then fold the arm to its carrying pose above the base."""
    if grip.base_advance:
        r = await body.base_rel(-(grip.base_advance + 0.1), timeout=10.0)
    else:
        T = body.ee()
        back = to_base_vec(body, grip.pre)
        if grip.vertical:
            back = np.array([0.0, 0.0, 0.08])
        r = await body.line(pose(T[:3, :3], T[:3, 3] + back), speed=0.1)
        if r == "unreachable":
            r = "done"
        # from above the hand reached further in over the support; folded to the carrying pose
        # (HSR: 0.67 m) 15 cm back it came down on the table and pressed the held chocolate
        # bar into it until the fingers gave (bench high_vertical seed 4)
        await body.base_rel(-(VERTICAL_BACK if grip.vertical else 0.15), timeout=8.0)
    return await carry(sk, body)


VERTICAL_BACK = 0.30
"""How far the base backs off after a grasp from above before the arm folds to carry (m)."""


async def carry(sk, body: Body) -> str:  # type: ignore[no-untyped-def]
    """The carrying pose: ``neutral``, the hand in front of the body (HSR: at 0.67 m with the lift
    down, under the head camera's line of sight to a table ahead, so the robot can still look
    for a place to put it)."""
    goals = {n: v for n, v in body.desc.named_poses["neutral"].items() if n in body.names}
    return await body.joints(goals)


async def stow(sk, body: Body) -> str:  # type: ignore[no-untyped-def]
    """The empty arm out of the way for driving and looking: HSR ``go`` (tucked beside the body);
    a robot whose camera rides on its wrist keeps ``neutral`` (the camera looks from there)."""
    robot = sk.ctx.robot
    if robot.has("head"):
        return await body.wait(robot.arm.move_to_go(), 15.0)
    return await body.wait(robot.arm.move_to_neutral(), 15.0)


PLACE_CONTACT_N = 2.0
"""Wrist force change that means the held object touched the support (N)."""


async def release(sk, body: Body, grip: Grip) -> Result:  # type: ignore[no-untyped-def]
    """The place motion: stage as for a grasp, come in above the spot, lower until the wrist feels
    the support, open (or turn the suction off), leave the way the hand came."""
    robot = sk.ctx.robot
    await body.align(_palm(body, grip, grip.tip))
    r = await stage(body, grip)
    if r != "done":
        return Result(False, f"the hand cannot reach above the spot ({r})")
    if grip.base_advance:  # a straight-arm place: the base brings the stretched arm over the spot
        r = await body.base_rel(grip.base_advance, guard=lambda: float(np.linalg.norm(body.force())) > COLLISION_N, timeout=10.0)
        if r == "guard":
            return Result(False, "the wrist felt something while the base brought the arm in")
    r = await body.line(_palm(body, grip, grip.tip), speed=0.08)
    if r == "stalled" and _tip_error(body, grip.tip) < 0.04:
        r = "done"  # held from above, the thing's bottom met the support early: the lowering feels it
    if r != "done":
        return Result(False, f"the line to the spot failed ({r})")
    await sk.sleep(0.3)
    body.zero_ft()
    down = grip.tip - np.array([0.0, 0.0, 0.05])
    await body.line(_palm(body, grip, down), speed=0.03, guard=lambda: float(np.linalg.norm(body.force())) > PLACE_CONTACT_N)
    if grip.motion == "suction" and robot.has("suction"):
        await body.wait(robot.suction.command(False), 2.0)
        await sk.sleep(0.3)
    else:
        await body.open_hand()
    T = body.ee()
    back = np.array([0.0, 0.0, 0.10]) if grip.vertical else to_base_vec(body, grip.pre)
    await body.line(pose(T[:3, :3], T[:3, 3] + back), speed=0.1)
    await body.base_rel(-0.15, timeout=8.0)
    await stow(sk, body)
    return Result(True)
