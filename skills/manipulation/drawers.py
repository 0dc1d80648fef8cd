"""Opening a cabinet drawer (4.4.2): find the shallow handles in depth, position the open hand on
one by touch, grasp, pull until the wrist feels the stop.

The handles are the points standing 2-5 cm proud of the cabinet's front plane (3.3.3), grouped by
height, lowest first; the cabinet's front plane is the commonest depth in front of the robot.
The paper's point is that a shallow handle is hard to grasp under perception error, so the hand
is positioned by the wrist force-torque sensor: it moves in until the finger tips touch the
drawer front, backs off a little so the bar sits between the fingers, and only then closes.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from skills.manipulation.sensing import cloud

STOP_N = 15.0
"""Pull force that means the drawer is at its stop (or stuck)."""
TOUCH_N = 3.0
"""Wrist force change that means the hand touched a front (N)."""


def find_handles(image, front_hint: np.ndarray, normal: np.ndarray, half_width: float = 0.45) -> list[np.ndarray]:  # type: ignore[no-untyped-def]
    """Handle centres (map xyz) on a cabinet front near ``front_hint`` whose outward normal is
    ``normal`` (toward the robot), lowest first."""
    P = cloud(image, front_hint, 0.6)
    n = np.asarray(normal[:2], float)
    lateral = np.array([-n[1], n[0]])
    lat = (P[:, :2] - front_hint[:2]) @ lateral
    P = P[np.abs(lat) < half_width]
    if len(P) < 100:
        return []
    off = (P[:, :2] - front_hint[:2]) @ n
    mid = P[(P[:, 2] > 0.08)]
    offm = (mid[:, :2] - front_hint[:2]) @ n
    hist, edges = np.histogram(offm, np.arange(-0.3, 0.3, 0.005))
    plane = float(edges[int(np.argmax(hist))] + 0.0025)
    stand = P[(off > plane + 0.02) & (off < plane + 0.055) & (P[:, 2] > 0.05)]
    if len(stand) < 10:
        return []
    zs = np.round(stand[:, 2] / 0.01).astype(int)
    occ = np.zeros(zs.max() + 2, bool)
    occ[zs] = True
    labels, k = ndimage.label(occ)
    out = []
    for i in range(1, k + 1):
        sel = stand[labels[zs] == i]
        if len(sel) >= 8:
            # height: the middle of the bar's extent (the camera above sees its top face too, which
            # pulls a median up, and a hand closing off-centre presses the bar and the arm apart)
            c = np.median(sel, axis=0)
            lo, hi = np.percentile(sel[:, 2], [5, 95])
            c[2] = (lo + hi) / 2
            out.append(c)
    return sorted(out, key=lambda p: p[2])


def front_point(base, distance: float, z: float = 0.4) -> np.ndarray:  # type: ignore[no-untyped-def]
    return np.array([base.x + distance * math.cos(base.yaw), base.y + distance * math.sin(base.yaw), z])


HANDLE_GAP = 0.065
"""Finger opening (m) to meet a shallow handle with: the bar (2 cm) plus the perceived height's
error on each side, and narrow enough that an HSR finger's tip barely advances as it closes (from
fully open it sweeps 4 cm forward and jams on the drawer front)."""


def angle_for_gap(model, gap: float) -> float:  # type: ignore[no-untyped-def]
    """The hand command (HSR-style open angle) whose finger-tip opening is ``gap``, by bisection
    on the gripper model's own command-to-opening map (monotonic over the command range)."""
    lo, hi = model.command_range
    if model.opening(hi) <= gap:
        return float(hi)
    for _ in range(40):
        mid = (lo + hi) / 2
        if model.opening(mid) < gap:
            lo = mid
        else:
            hi = mid
    return float(hi)


BACK_OFF = {"hsr_hand": 0.020, "parallel": 0.016}
"""How far the hand backs off (m) from where its finger tips touched the drawer front before it
closes, so the fingers close round the bar (2.5-4.5 cm proud of the front), not on the front: the
HSR's tips advance ~7 mm as they close from ``HANDLE_GAP``, a parallel gripper's do not. The HSR's
weak pinch (10 N) on the bar's front half slid off under the drawer's 12-20 N after 5-15 cm (bench
drawer seeds 250, 255, 261, 268 at 0.036: grasp_failed; 4/4 at 0.020): its tips now close behind
the bar's middle."""


async def creep(body, direction, speed: float, distance: float, guard=None, timeout: float = 20.0,  # type: ignore[no-untyped-def]
                settle: int = 2) -> tuple[str, float]:
    """Drive the base slowly along ``direction`` (a unit 2-D vector in ``base_footprint`` at the
    start) for at most ``distance`` metres by wheel odometry, stopping the tick ``guard`` has held
    for ``settle`` ticks in a row (a single tick's spike of the wrist sensor, the base starting,
    is not a touch). ``("guard"|"done"|"timeout", metres travelled)``.

    Slow and by velocity, not ``go_rel``: a touch stops within a few millimetres and a few
    newtons instead of at the base's braking distance."""
    base = body.robot.base
    clock = body.sk.ctx.clock
    o0 = base.odometry
    d = np.asarray(direction[:2], float)
    d = d / max(float(np.linalg.norm(d)), 1e-9)
    end = clock.now() + timeout
    held = 0
    result = "timeout"
    while clock.now() < end:
        o = base.odometry
        c0, s0 = math.cos(o0.yaw), math.sin(o0.yaw)
        dxy = np.array([o.x - o0.x, o.y - o0.y])
        travelled = float(np.array([c0 * dxy[0] + s0 * dxy[1], -s0 * dxy[0] + c0 * dxy[1]]) @ d)
        if travelled >= distance:
            result = "done"
            break
        if guard is not None and guard():
            held += 1
            if held >= settle:
                result = "guard"
                break
        else:
            held = 0
        # the direction is fixed in the start frame: re-express it in the base frame now
        dy = o.yaw - o0.yaw
        c, s = math.cos(dy), math.sin(dy)
        vx, vy = c * d[0] + s * d[1], -s * d[0] + c * d[1]
        v = min(speed, max(0.02, 2.0 * (distance - travelled)))
        base.command_velocity(v * vx, v * vy, 0.0)
        await body.sk.next_tick()
    base.stop()
    for _ in range(3):  # let the brake take hold before the caller reads the sensor
        await body.sk.next_tick()
    o = base.odometry
    return result, float(math.hypot(o.x - o0.x, o.y - o0.y))


def find_open_drawer(image, front_hint: np.ndarray, normal: np.ndarray, half_width: float = 0.45) -> tuple[np.ndarray, float, tuple[float, float]] | None:  # type: ignore[no-untyped-def]
    """(a point on the open drawer's front panel to push, map xyz; how far it stands out of the
    cabinet's front plane, m; the front's height range) on a cabinet near ``front_hint`` facing ``normal``, or None.

    The cabinet's front plane is the farthest strong depth of the points above the plinth that
    reaches the cabinet's top (the closed fronts, the carcass edges); an open drawer's front is the
    commonest depth of the points more than 6 cm nearer the robot. The push point is low on that front, clear of its handle."""
    P = cloud(image, front_hint, 0.8)
    n = np.asarray(normal[:2], float)
    lateral = np.array([-n[1], n[0]])
    P = P[(np.abs((P[:, :2] - front_hint[:2]) @ lateral) < half_width) & (P[:, 2] > 0.05)]
    if len(P) < 100:
        return None
    off = (P[:, :2] - front_hint[:2]) @ n
    bins = np.arange(off.min(), off.max() + 0.01, 0.005)
    if len(bins) < 3:
        return None
    hist, edges = np.histogram(off, bins)
    # the cabinet: of the strong levels reaching (within 3 cm) as high as any, the farthest (an
    # open drawer's front is nearer the robot; the back panel inside a drawer pulled 25 cm out is
    # a strong level farther than the front, but it does not reach the cabinet's top)
    strong = np.flatnonzero(hist >= 0.25 * hist.max())
    tops = np.array([np.percentile(P[(off >= edges[k]) & (off < edges[k + 1]), 2], 97) for k in strong])
    plane = float(edges[strong[tops >= tops.max() - 0.03].min()] + 0.0025)
    out = P[(off > plane + 0.06) & (off < plane + 0.6)]
    if len(out) < 60:
        return None
    oo = (out[:, :2] - front_hint[:2]) @ n
    h2, e2 = np.histogram(oo, np.arange(oo.min(), oo.max() + 0.01, 0.005))
    k = int(np.argmax(h2))
    level = float(e2[k] + 0.0025)
    panel = out[np.abs(oo - level) < 0.012]
    if len(panel) < 30:
        return None
    z_lo, z_hi = np.percentile(panel[:, 2], [3, 97])
    lat = (panel[:, :2] - front_hint[:2]) @ lateral
    centre = front_hint[:2] + float(np.median(lat)) * lateral + level * n
    z = float(z_lo + 0.3 * (z_hi - z_lo))
    return np.array([centre[0], centre[1], z]), float(level - plane), (float(z_lo), float(z_hi))


class StopFeel:
    """The wrist's sense of a slide reaching its stop while the base pulls or pushes it: the force
    rises ``rise`` N above what moving the slide took (its median over the first centimetres),
    or above ``stuck`` N before it has moved ``settle_m`` at all. A guard for :func:`creep`."""

    def __init__(self, body, rise: float = STOP_N, stuck: float = 60.0, settle_m: float = 0.03) -> None:  # type: ignore[no-untyped-def]
        self.body, self.rise, self.stuck, self.settle_m = body, rise, stuck, settle_m
        self.o0 = body.robot.base.odometry
        self.samples: list[float] = []
        self.baseline: float | None = None
        self.peak, self.peak_at = 0.0, 0.0
        """The largest rise over the baseline and the travel where it was."""

    def travelled(self) -> float:
        o = self.body.robot.base.odometry
        return math.hypot(o.x - self.o0.x, o.y - self.o0.y)

    def __call__(self) -> bool:
        f = float(np.linalg.norm(self.body.force()))
        d = self.travelled()
        self.max_f = max(getattr(self, "max_f", 0.0), f)
        if d < self.settle_m:
            if d > 0.01:
                self.samples.append(f)
            return f > self.stuck
        if self.baseline is None:
            self.baseline = float(np.median(self.samples)) if self.samples else f
        if f - self.baseline > self.peak:
            self.peak, self.peak_at = f - self.baseline, d
        return f > self.baseline + self.rise


async def centre_on(body, axis, step: float = 0.004, rounds: int = 5) -> float:  # type: ignore[no-untyped-def]
    """Comply with a fixed thing the hand has closed on (a handle bar): a hand that closed off the
    bar's centre presses it and the arm apart, and the wrist feels that as a steady force. Step
    the hand along ``axis`` (base frame) whichever way lowers the force, halving the step when
    neither does; the force magnitude at the end (N). The zero is the open, free hand's."""
    axis = np.asarray(axis, float) / float(np.linalg.norm(axis))
    f = float(np.linalg.norm(body.force()))
    for _ in range(rounds):
        if f < 4.0:
            break
        best = None
        for sign in (1.0, -1.0):
            await body.shift(sign * step * axis, speed=0.02)
            for _ in range(4):
                await body.sk.next_tick()
            g = float(np.linalg.norm(body.force()))
            if g < f:
                best = g
                break
            await body.shift(-sign * step * axis, speed=0.02)
        if best is None:
            step /= 2
        else:
            f = best
    return f


def find_handle_near(image, front_hint: np.ndarray, normal: np.ndarray, z: float, half_width: float = 0.3) -> np.ndarray | None:  # type: ignore[no-untyped-def]
    """The handle of a drawer seen before at height ``z``, wherever it is now (a drawer left part
    open stands out of the cabinet): among the points within 3 cm of that height, the ones
    nearest the robot (a bar stands in front of its drawer's front), their centre; None if too few."""
    P = cloud(image, front_hint, 0.8)
    n = np.asarray(normal[:2], float)
    lateral = np.array([-n[1], n[0]])
    P = P[(np.abs((P[:, :2] - front_hint[:2]) @ lateral) < half_width) & (np.abs(P[:, 2] - z) < 0.03)]
    if len(P) < 20:
        return None
    off = (P[:, :2] - front_hint[:2]) @ n
    near = P[off > np.percentile(off, 99) - 0.02]
    if len(near) < 8:
        return None
    c = np.median(near, axis=0)
    c[2] = z
    return c
