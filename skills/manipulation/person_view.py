"""The person of a hand-over as the robot's own camera sees them (``hand_over``, ``take_from_person``).

A hand-over is held out *facing the person at their chest height* (4.3; Give Me a Hand), so both
where they stand and how tall they are come from the people detector
(:class:`skills.perception.people.PeopleDetector` on the main camera: the HSR's head, the MSR-1's
wrist camera with the arm at ``neutral``), placed in ``map`` by the pose the robot believes
(:func:`skills.perception.people_skills.look`). A ``person`` a task found earlier (``find_person``)
is only where to look first: the skill looks again itself, and without any hint it searches by
turning the base through a few headings. Never the world file, never the oracle.

The approach has two looks: the first from wherever the robot is, then (when that was more than
``NEAR_M`` away) a second from ``NEAR_M`` facing them, which refines the bearing the last step and
the arm rely on (a sighting 2 m off was 15 cm out on the MSR-1's wrist camera). A height measured
from nearer than ``WHOLE_M`` is not used (the HSR's head camera 0.9 m from a person 1.69 m tall
saw no head looking level and, tilted up, measured them 1.04 m tall).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from robots.hal import Pose2D
from skills.manipulation.body import Body, heading_to
from skills.perception.models import Person
from skills.perception.people import PeopleDetector
from skills.perception.people_skills import look

NEAR_M = 1.3
"""Distance (m) of the second, closer look."""
SAME_M = 0.7
"""A sighting within this of the previous estimate (m) is the same person."""
WHOLE_M = 1.1
"""From nearer than this (m) the camera does not see a whole person: no height is measured so."""
SEARCH_DEG = (0.0, 30.0, -30.0, 60.0, -60.0, 90.0, -90.0, 120.0, -120.0, 150.0, -150.0, 180.0)
"""Headings (degrees from the start) the base turns through when no sighting is at hand: 30 deg
apart, so a person is within 15 deg of some view's middle (the MSR-1's wrist camera, turned on
its side, spans ~45 deg across; a person at a view's edge with a held object before the rest of
them went unseen: seed 260)."""


TILT_UP = (math.radians(24.0), math.radians(36.0))
"""How far (rad) the MSR-1 pitches its palm up from ``neutral`` for further looks for a person."""


def chest_height(person: Person, fallback: float) -> float:
    """Where a person's chest is (m above the floor) from what the camera measured: 0.72 of a
    standing person's height (the sternum's share of stature), a seated one's seat (0.42 m) plus
    0.3 of it; ``fallback`` (the robot's parameter) when the height or pose is unknown or lying."""
    h = person.height
    if h is None or person.pose == "lying":
        return fallback
    chest = 0.72 * h if person.pose == "standing" else 0.42 + 0.3 * h
    return float(np.clip(chest, 0.8, 1.35))


async def _look(sk: Any, body: Body, detector: PeopleDetector, at: np.ndarray | None) -> list[Person]:
    """Settle the camera and detect people: the head at ``at``, or ahead level (2 m out at 1 m)
    and, seeing nobody so, tilted up (1 m out at 1.3 m: a person within arm's length shows no
    head to a level look); the wrist camera at ``neutral`` (it sees a head from 0.9 m on) and,
    seeing nobody so, with the palm pitched up by each of ``TILT_UP`` in turn."""
    robot = sk.ctx.robot
    if not robot.has("head"):
        await body.wait(robot.arm.move_to_neutral(), 15.0)
        await sk.sleep(0.4)
        people = look(robot, detector)
        if people:
            return people
        # the object held in a hand-over sits in the upper part of the wrist camera's view and
        # can hide a head (a candle on seed 254, a bar of soap on 260 did): the palm pitched up
        # a little shows it
        # (the wrist joint alone: an IK move to the pitched palm bent the elbow and shoulder
        # instead and saw nobody where the wrist's own turn did, seed 260)
        q = dict(zip(body.names, map(float, body.q()[1:])))
        pitch = next((n for n in body.names if "wrist_pitch" in n), None)
        for tilt in TILT_UP if pitch is not None else ():
            if await body.joints({pitch: q[pitch] - tilt}) != "done":
                continue
            await sk.sleep(0.4)
            people = look(robot, detector)
            if people:
                return people
        return []
    b = body.base_pose()
    fwd = np.array([math.cos(b.yaw), math.sin(b.yaw), 0.0])
    targets = [at] if at is not None else [np.array([b.x, b.y, 1.0]) + 2.0 * fwd, np.array([b.x, b.y, 1.3]) + 1.0 * fwd]
    people: list[Person] = []
    for t in targets:
        await body.wait(robot.head.look_at([float(v) for v in t], "map"), 5.0)
        await sk.sleep(0.4)
        people = look(robot, detector)
        if people:
            break
    return people


def _nearest(people: list[Person], to: np.ndarray, within: float | None = None) -> Person | None:
    best = min(people, key=lambda p: math.dist(p.position[:2], to[:2]), default=None)
    if best is None or (within is not None and math.dist(best.position[:2], to[:2]) > within):
        return None
    return best


async def face(sk: Any, body: Body, target: np.ndarray) -> str:
    b = body.base_pose()
    return await body.base_to(Pose2D(b.x, b.y, heading_to(b, target)), timeout=10.0)


async def find_person(sk: Any, body: Body, hint: Person | None) -> Person | None:
    """The person to hand over with. Given ``hint`` (a sighting perception made before, e.g.
    ``find_person``'s), the base turns to it and the camera looks again: the person seen nearest
    it (within 1 m), else the hint itself (it was measured, if from further away). Without a hint,
    the nearest person seen through :data:`SEARCH_DEG` headings from where the base faces now."""
    detector = PeopleDetector()
    if hint is not None:
        at = np.array([hint.position[0], hint.position[1], 1.1])
        await face(sk, body, at)
        seen = _nearest(await _look(sk, body, detector, at), at, 1.0)
        if seen is None:
            sk.ctx.log(f"{sk.name}: nobody seen again where the person was; going by that sighting")
        return seen if seen is not None else hint
    yaw0 = body.base_pose().yaw
    for deg in SEARCH_DEG:
        if deg:
            b = body.base_pose()
            await body.base_to(Pose2D(b.x, b.y, yaw0 + math.radians(deg)), timeout=10.0)
        b = body.base_pose()
        people = await _look(sk, body, detector, None)
        if people:
            return _nearest(people, np.array([b.x, b.y]))
    return None


async def approach_person(sk: Any, body: Body, hint: Person | None,
                          standoff: float = 0.9) -> tuple[Person | None, str, str]:
    """Find the person, stand ``standoff`` from them facing them (a closer look on the way
    refines where they are): ``(person as last seen, "", "")``, or ``(None, outcome, reason)``
    with ``not_found`` (nobody seen) or ``not_reachable`` (the base did not get there). A height
    measured from nearer than ``WHOLE_M`` is not trusted (the hint's is kept, else none)."""
    person = await find_person(sk, body, hint)
    if person is None:
        return None, "not_found", f"the camera saw nobody (looked from {len(SEARCH_DEG)} headings)"
    p = np.array(person.position[:2], float)
    b = body.base_pose()
    dist = math.hypot(p[0] - b.x, p[1] - b.y)
    person = _trusted_height(person, dist, hint)
    sk.ctx.log(f"{sk.name}: a person seen at {np.round(p, 2).tolist()}, {dist:.2f} m away, "
               f"{person.height or 0.0:.2f} m tall, {person.pose}")
    if dist > NEAR_M + 0.2:
        yaw = heading_to(b, p)
        step = dist - NEAR_M
        if await body.base_to(Pose2D(b.x + step * math.cos(yaw), b.y + step * math.sin(yaw), yaw)) == "done":
            at = np.array([p[0], p[1], 1.1])
            again = _nearest(await _look(sk, body, PeopleDetector(), at), at, SAME_M)
            if again is not None:
                b = body.base_pose()
                person = _trusted_height(again, math.hypot(again.position[0] - b.x, again.position[1] - b.y), person)
                p = np.array(person.position[:2], float)
                sk.ctx.log(f"{sk.name}: from {NEAR_M} m, the person is at {np.round(p, 2).tolist()}, "
                           f"{person.height or 0.0:.2f} m tall")
    b = body.base_pose()
    yaw = heading_to(b, p)
    dist = math.hypot(p[0] - b.x, p[1] - b.y)
    step = max(dist - standoff, 0.0)
    if await body.base_to(Pose2D(b.x + step * math.cos(yaw), b.y + step * math.sin(yaw), yaw)) != "done":
        return None, "not_reachable", "the base did not reach the person"
    return person, "", ""


def _trusted_height(seen: Person, dist: float, before: Person | None) -> Person:
    """``seen`` with its height kept only when measured from ``WHOLE_M`` or further; nearer,
    ``before``'s height (or none: the robot's own chest height is used)."""
    if dist >= WHOLE_M or seen is before:
        return seen
    return seen.model_copy(update={"height": before.height if before is not None else None})


def hold_out_pose(body: Body, R: np.ndarray, person: Person, reaches: tuple[float, ...]) -> np.ndarray | None:
    """The palm pose (base_footprint) that holds the hand out straight ahead at the ``person``'s
    chest height (:func:`chest_height`), ``reaches`` metres ahead (furthest first); where the arm
    cannot reach that high, 5 cm lower at a time down to the robot's own ``chest_height``."""
    off = float(getattr(body.kin, "arm_plane_offset", 0.0))
    top = chest_height(person, body.p.chest_height)
    heights = np.arange(top, min(top, body.p.chest_height) - 1e-6, -0.05).tolist() + [min(top, body.p.chest_height)]
    for z in heights:
        for x in reaches:
            T = body.palm_for_tip(R, [x, off, z])
            if body.solve(T) is not None:
                return T
    return None
