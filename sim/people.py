"""People: simple articulated bodies with a posture, a gesture, clothing, and an optional walk.

A person is a tree of boxes and cylinders (pelvis, torso, head, upper arms, forearms, thighs,
shins) joined by revolute shoulders, elbows, hips and knees, so a camera sees a raised arm and
the lidar sees two legs (or the front of a seat). The pose of the joints is kinematic: set by
posture and gesture, animated for waving and walking, never by physics. The person is a static
obstacle the robot bumps into, as real people are for a robot's safety logic.

Frames: the pelvis is the base; +x is where the person faces; the left arm is on +y.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim.worlds.layout import LinkSpec, Part
from sim.worlds.schema import Person

# Joint indices of the unmerged URDF: joint j moves link j + 1 (joint 0 fixes the torso to the pelvis).
L_SHOULDER, L_ELBOW, R_SHOULDER, R_ELBOW, L_HIP, L_KNEE, R_HIP, R_KNEE = range(1, 9)


@dataclass(frozen=True)
class Body:
    """Segment lengths of a person of height ``h`` (anthropometric ratios, Drillis & Contini)."""

    h: float

    @property
    def leg(self) -> float:
        return 0.47 * self.h

    @property
    def thigh(self) -> float:
        return 0.245 * self.h

    @property
    def shin(self) -> float:
        return self.leg - self.thigh

    @property
    def torso(self) -> float:
        """What is left between the hips and the neck, so the head's top is at ``h``."""
        return self.h - self.leg - 0.04 - 0.14 - 2 * self.head_r - 0.02

    @property
    def upper_arm(self) -> float:
        return 0.186 * self.h

    @property
    def forearm(self) -> float:
        return 0.146 * self.h + 0.05

    @property
    def head_r(self) -> float:
        return 0.065 * self.h


def person_links(p: Person) -> list[LinkSpec]:
    b = Body(p.height)
    shirt, trousers = p.clothing.colour, p.clothing.trousers
    long_sleeves = p.clothing.type in ("shirt", "sweater", "jacket", "coat")
    skirt = p.clothing.type == "dress"
    outer = p.clothing.type in ("coat", "jacket")
    coat = p.clothing.type == "coat"  # a coat reaches the knees; a jacket ends at the waist
    sw = 0.19  # shoulder half width
    hair = "light grey" if p.age_group == "elderly" else "dark wood"
    head_z = b.torso + 0.14 + b.head_r
    torso_parts = [Part("box", (0, 0, b.torso / 2 + 0.06), (0.11 if outer else 0.1, 0.17, b.torso / 2), shirt),
                   Part("cylinder", (0, 0, b.torso + 0.1), (0.045, 0.08), "skin"),
                   Part("sphere", (0.01, 0, head_z), (b.head_r,), "skin"),
                   Part("sphere", (-0.02, 0, b.torso + 0.165 + b.head_r), (b.head_r * 1.0,), hair)]
    # what a camera can tell apart (perception reads these): long hair down to the shoulders,
    # glasses as a dark band across the eyes, a shirt's white collar, a jacket's open front
    if p.gender == "female":
        low = b.torso + 0.05
        torso_parts.append(Part("box", (-0.035, 0, (low + head_z) / 2), (0.045, b.head_r * 1.12, (head_z - low) / 2), hair))
    if p.glasses:
        torso_parts.append(Part("box", (0.01 + b.head_r * 0.9, 0, head_z + 0.15 * b.head_r), (0.012, b.head_r * 0.8, 0.011), "black"))
    if p.clothing.type == "shirt":
        torso_parts.append(Part("cylinder", (0, 0, b.torso + 0.075), (0.062, 0.03), "white"))
        # the collar's front and the top of the button placket, proud of the chest: a round collar
        # behind the torso's top edge is hidden from a camera below the shoulders (a robot's head)
        torso_parts.append(Part("box", (0.104, 0, b.torso + 0.03), (0.004, 0.05, 0.03), "white"))
    if p.clothing.type == "jacket":
        torso_parts.append(Part("box", (0.112, 0, b.torso / 2 + 0.08), (0.004, 0.035, b.torso / 2 - 0.03), "white"))
    links = [
        LinkSpec("pelvis", [Part("box", (0, 0, 0.04), (0.1, 0.16, 0.08), shirt if skirt else trousers)]),
        LinkSpec("torso", torso_parts, parent=0, joint="fixed", origin=(0, 0, 0.04)),
    ]
    # arms (joint at the shoulder, hanging along -z), then legs (hip joint, hanging along -z)
    for side, name in ((1.0, "l"), (-1.0, "r")):
        links.append(LinkSpec(f"{name}_upper_arm", [Part("cylinder", (0, 0, -b.upper_arm / 2), (0.045, b.upper_arm), shirt)],
                              parent=1, joint="revolute", origin=(0, side * sw, b.torso + 0.02), axis=(side, 0, 0),
                              limits=(-0.2, 3.1)))
        links.append(LinkSpec(f"{name}_forearm", [Part("cylinder", (0, 0, -b.forearm / 2), (0.04, b.forearm), shirt if long_sleeves else "skin")],
                              parent=len(links) - 1, joint="revolute", origin=(0, 0, -b.upper_arm), axis=(side, 0, 0),
                              limits=(-2.5, 2.5)))
    for side, name in ((1.0, "l"), (-1.0, "r")):
        thigh_c = shirt if (skirt or coat) else trousers
        links.append(LinkSpec(f"{name}_thigh", [Part("cylinder", (0, 0, -b.thigh / 2), (0.065, b.thigh), thigh_c)],
                              parent=0, joint="revolute", origin=(0, side * 0.09, 0), axis=(0, 1, 0),
                              limits=(-2.0, 1.0)))
        links.append(LinkSpec(f"{name}_shin", [Part("cylinder", (0, 0, -b.shin / 2), (0.05, b.shin - 0.02), trousers),
                                               Part("box", (0.05, 0, -b.shin + 0.036), (0.12, 0.05, 0.03), "black")],
                              parent=len(links) - 1, joint="revolute", origin=(0, 0, -b.thigh), axis=(0, 1, 0),
                              limits=(-0.1, 2.5)))
    return links


def posed_links(p: Person) -> list[LinkSpec]:
    """The person with its posture and gesture baked into fixed joints (cheap to simulate: PyBullet
    merges fixed links into one compound body). Only a waving forearm keeps its revolute joint."""
    links = person_links(p)
    angles = {**gesture_angles(p, 0.0), **leg_angles(p, 0.0, False)}
    for j, q in angles.items():
        link = links[j + 1]
        if p.gesture == "waving" and j == R_ELBOW:
            continue
        ax = link.axis
        link.origin_rpy = (ax[0] * q, ax[1] * q, ax[2] * q)
        link.joint = "fixed"
    if p.gesture == "waving":  # a zero-mass moving link makes PyBullet's multibody NaN
        links[R_ELBOW + 1].mass = 1.0
    return links


def gesture_angles(p: Person, t: float) -> dict[int, float]:
    """Arm joint angles of the gesture at time ``t`` (waving oscillates at 1.5 Hz)."""
    q = {L_SHOULDER: 0.08, L_ELBOW: 0.0, R_SHOULDER: 0.08, R_ELBOW: 0.0}
    g = p.gesture
    if g == "raising_left_arm":
        q[L_SHOULDER] = 2.9
    elif g == "raising_right_arm":
        q[R_SHOULDER] = 2.9
    elif g == "pointing_left":
        q[L_SHOULDER] = math.pi / 2
    elif g == "pointing_right":
        q[R_SHOULDER] = math.pi / 2
    elif g == "waving":
        q[R_SHOULDER] = 2.2
        q[R_ELBOW] = 0.6 + 0.5 * math.sin(2 * math.pi * 1.5 * t)
    return q


def leg_angles(p: Person, t: float, walking: bool) -> dict[int, float]:
    """Hip and knee angles: straight, seated (90/90) or a walking swing."""
    if p.posture == "sitting":
        return {L_HIP: -math.pi / 2, L_KNEE: math.pi / 2, R_HIP: -math.pi / 2, R_KNEE: math.pi / 2}
    if walking:
        s = math.sin(2 * math.pi * 0.9 * t)
        return {L_HIP: -0.35 * s, L_KNEE: 0.3 * max(0.0, s), R_HIP: 0.35 * s, R_KNEE: 0.3 * max(0.0, -s)}
    return {L_HIP: 0.0, L_KNEE: 0.0, R_HIP: 0.0, R_KNEE: 0.0}


def base_height(p: Person, seat: float) -> float:
    """Height of the pelvis origin for the posture (``seat`` = seat or mattress height)."""
    b = Body(p.height)
    if p.posture == "standing":
        return b.leg
    if p.posture == "sitting":
        return seat + 0.065
    return seat + 0.11  # lying: the pelvis' half thickness above the mattress


class Walker:
    """Moves a person back and forth along its path at its speed (ping-pong), kinematically."""

    def __init__(self, p: Person) -> None:
        start = (float(p.pose[0]), float(p.pose[1]))
        path = [(float(q[0]), float(q[1])) for q in p.path]
        if path and math.dist(path[0], start) < 1e-6:
            path = path[1:]
        self.points = [start] + path if path else []
        self.speed = p.speed
        self.lengths = [math.dist(a, b) for a, b in zip(self.points, self.points[1:], strict=False)]
        self.total = sum(self.lengths)
        self.held = 0.0
        """How long (s) the walk has waited for the robot to clear the way (its clock runs that much behind)."""
        self.last_t: float | None = None

    @property
    def active(self) -> bool:
        return len(self.points) >= 2 and self.total > 1e-6

    def at(self, t: float) -> tuple[float, float, float]:
        """``(x, y, yaw)`` at time ``t``."""
        s = (self.speed * t) % (2 * self.total)
        forward = s <= self.total
        s = s if forward else 2 * self.total - s
        for (a, b), length in zip(zip(self.points, self.points[1:], strict=False), self.lengths, strict=True):
            if s <= length and length > 0:
                f = s / length
                yaw = math.atan2(b[1] - a[1], b[0] - a[0]) + (0.0 if forward else math.pi)
                return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), yaw)
            s -= length
        a, b = self.points[-2], self.points[-1]
        return (b[0], b[1], math.atan2(b[1] - a[1], b[0] - a[0]))
