"""Bodies of the object library (cans, bottles, boxes, fruit, cups, bowls, dishes, cutlery, cards).

Each model becomes one rigid link of primitives, origin at the bottom centre so a placement's z
is the surface height. Hollow things (cups, mugs, bowls) are a floor plus a ring of wall boxes, so
a camera sees the opening and a gripper closes on the rim. Mass, colour and friction come from the
library file (sim/worlds/objects/library.yaml).
"""

from __future__ import annotations

import math

from sim.worlds.layout import LinkSpec, Part
from sim.worlds.schema import ObjectModel


def _ring(r: float, h: float, wall: float, z0: float, colour, n: int = 12) -> list[Part]:
    seg = 2 * r * math.tan(math.pi / n)
    return [Part("box", ((r - wall / 2) * math.cos(a), (r - wall / 2) * math.sin(a), z0 + h / 2), (wall / 2, seg / 2 + 0.001, h / 2), colour, yaw=a)
            for a in (2 * math.pi * k / n for k in range(n))]


def object_parts(m: ObjectModel) -> list[Part]:
    """The primitives of one object model, in its frame (bottom centre at the origin)."""
    sx, sy, sz = m.size
    c = m.colour
    if m.shape in ("box", "card"):
        return [Part("box", (0, 0, sz / 2), (sx / 2, sy / 2, sz / 2), c)]
    if m.shape in ("cylinder", "plate"):
        return [Part("cylinder", (0, 0, sz / 2), (sx / 2, sz), c)]
    if m.shape == "sphere":
        return [Part("sphere", (0, 0, sx / 2), (sx / 2,), c)]
    if m.shape == "capsule":
        if sx >= sz:  # lying along x (a banana)
            r = min(sy, sz) / 2
            return [Part("capsule", (0, 0, r), (r, max(sx - 2 * r, 0.001)), c, rpy=(0.0, math.pi / 2, 0.0))]
        r = min(sx, sy) / 2
        return [Part("capsule", (0, 0, sz / 2), (r, max(sz - 2 * r, 0.001)), c)]
    if m.shape in ("cup", "mug", "bowl"):
        r = min(sx, sy) / 2 if m.shape != "mug" else sy / 2
        base_t = 0.006
        parts = [Part("cylinder", (0, 0, base_t / 2), (r, base_t), c)]
        parts += _ring(r, sz - base_t, 0.005 if m.shape != "bowl" else 0.006, base_t, c)
        if m.shape == "mug":
            parts.append(Part("box", (r + (sx - 2 * r) / 2, 0, sz * 0.55), ((sx - 2 * r) / 2, 0.006, sz * 0.3), c))
        return parts
    if m.shape == "utensil":
        head = sx * 0.3
        return [Part("box", (-head / 2, 0, sz / 4), ((sx - head) / 2, sy * 0.3, sz / 4), c),
                Part("box", ((sx - head) / 2, 0, sz / 4), (head / 2, sy / 2, sz / 4), c)]
    raise ValueError(m.shape)


def object_links(m: ObjectModel) -> list[LinkSpec]:
    return [LinkSpec("body", object_parts(m), mass=m.mass)]
