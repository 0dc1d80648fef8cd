"""A labelled top-down picture of a world (OpenCV), for a person to check a layout at a glance.

It draws the same parts the simulator builds (sim.worlds.layout), so legs, shelves and drawers
appear where the lidar will see them; approach poses are arrows, people are discs with names.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from sim.worlds.layout import Part, colour, footprint
from sim.worlds.loader import World

PX = 80  # pixels per metre
MARGIN = 40


def _bgr(name: str | tuple[float, float, float], scale: float = 1.0) -> tuple[int, int, int]:
    r, g, b = colour(name)
    return (int(255 * b * scale), int(255 * g * scale), int(255 * r * scale))


class _Canvas:
    def __init__(self, x0: float, y0: float, x1: float, y1: float) -> None:
        self.x0, self.y1 = x0, y1
        w, h = int((x1 - x0) * PX) + 2 * MARGIN, int((y1 - y0) * PX) + 2 * MARGIN
        self.img = np.full((h, w, 3), 255, np.uint8)

    def px(self, x: float, y: float) -> tuple[int, int]:
        return (int(round(MARGIN + (x - self.x0) * PX)), int(round(MARGIN + (self.y1 - y) * PX)))

    def poly(self, pts: np.ndarray, fill: tuple[int, int, int] | None, edge: tuple[int, int, int] | None, thick: int = 1) -> None:
        p = np.array([self.px(x, y) for x, y in pts], np.int32)
        if fill is not None:
            cv2.fillPoly(self.img, [p], fill, cv2.LINE_AA)
        if edge is not None:
            cv2.polylines(self.img, [p], True, edge, thick, cv2.LINE_AA)

    def text(self, s: str, x: float, y: float, scale: float = 0.42, col: tuple[int, int, int] = (30, 30, 30)) -> None:
        (tw, th), _ = cv2.getTextSize(s, cv2.FONT_HERSHEY_SIMPLEX, scale, 1)
        u, v = self.px(x, y)
        o = (u - tw // 2, v + th // 2)
        # A white halo for legibility over furniture: the same thin glyphs shifted by one pixel
        # (a thicker stroke would not do: OpenCV widens each glyph's advance with the thickness,
        # so a thick halo drifts right of the text it should outline).
        for du, dv in ((-1, 0), (1, 0), (0, -1), (0, 1)):
            cv2.putText(self.img, s, (o[0] + du, o[1] + dv), cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), 1, cv2.LINE_AA)
        cv2.putText(self.img, s, o, cv2.FONT_HERSHEY_SIMPLEX, scale, col, 1, cv2.LINE_AA)


def _part_outline(part: Part, x: float, y: float, yaw: float) -> np.ndarray:
    """World-frame outline of a part seen from above (a rectangle or a circle polygon)."""
    if part.shape == "cylinder" and part.rpy is None:
        r = part.size[0]
        local = np.array([[r * math.cos(a), r * math.sin(a)] for a in np.linspace(0, 2 * math.pi, 20, endpoint=False)])
    else:
        hx, hy = part.size[0], part.size[1]
        if part.shape == "cylinder":
            hx = hy = part.size[0]
        c, s = math.cos(part.yaw), math.sin(part.yaw)
        local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]]) @ np.array([[c, -s], [s, c]]).T
    local = local + np.array(part.pos[:2])
    rot = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    return local @ rot.T + np.array([x, y])


def render(world: World, show_approach: bool = True) -> np.ndarray:
    """The picture as a BGR image."""
    plan = world.geometry.floorplan
    xs = [v for r in plan.rooms.values() for v in (r.min[0], r.max[0])]
    ys = [v for r in plan.rooms.values() for v in (r.min[1], r.max[1])]
    cv = _Canvas(min(xs) - 0.3, min(ys) - 0.3, max(xs) + 0.3, max(ys) + 0.3)
    for name, r in plan.rooms.items():
        cv.poly(np.array([[r.min[0], r.min[1]], [r.max[0], r.min[1]], [r.max[0], r.max[1]], [r.min[0], r.max[1]]]), _bgr(plan.floor_colour, 1.25 if False else 1.0), None)
    for w in world.walls:
        x0, y0, x1, y1 = w.rect
        fill = (70, 70, 70) if w.z0 == 0 else (170, 170, 170)
        cv.poly(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]), fill, None)
    for door in world.doors:
        leaf = door.links[1].parts[0]
        cv.poly(_part_outline(leaf, door.x, door.y, door.yaw), _bgr("brown"), (0, 0, 0))
        w = leaf.size[0] * 2
        centre = cv.px(door.x, door.y)
        start = -math.degrees(door.yaw)
        sweep = -100 * door.links[1].axis[2]
        cv2.ellipse(cv.img, centre, (int(w * PX), int(w * PX)), 0, start, start + sweep, (120, 80, 40), 1, cv2.LINE_AA)
        cv.text(door.name, door.x + 0.5 * w * math.cos(door.yaw), door.y + 0.5 * w * math.sin(door.yaw) - 0.15, 0.35)
    for f in world.geometry.furniture:
        spec = world.pieces[f.name]
        cv.poly(footprint(f), None, (90, 90, 90))
        parts = sorted(((p, link) for link in spec.links for p in link.parts), key=lambda t: t[0].pos[2] + (t[0].size[2] if t[0].shape == "box" else 0))
        for p, link in parts:
            outline = _part_outline(p, 0, 0, 0)
            if link.parent >= 0:  # moving parts: translate by the joint origin (closed pose)
                outline = outline + np.array(link.origin[:2])
            rot = np.array([[math.cos(spec.yaw), -math.sin(spec.yaw)], [math.sin(spec.yaw), math.cos(spec.yaw)]])
            cv.poly(outline @ rot.T + np.array([spec.x, spec.y]), _bgr(p.colour), (60, 60, 60))
    for o in world.objects:
        u, v = cv.px(o.x, o.y)
        r = max(2, int(0.5 * max(o.model.size[0], o.model.size[1]) * PX))
        cv2.circle(cv.img, (u, v), r, _bgr(o.model.colour), -1, cv2.LINE_AA)
        cv2.circle(cv.img, (u, v), r, (0, 0, 0), 1, cv2.LINE_AA)
    for p in world.geometry.people:
        u, v = cv.px(p.pose[0], p.pose[1])
        cv2.circle(cv.img, (u, v), int(0.2 * PX), _bgr(p.clothing.colour), -1, cv2.LINE_AA)
        cv2.circle(cv.img, (u, v), int(0.2 * PX), (0, 0, 0), 1, cv2.LINE_AA)
        yaw = math.radians(p.pose[2])
        cv2.line(cv.img, (u, v), cv.px(p.pose[0] + 0.3 * math.cos(yaw), p.pose[1] + 0.3 * math.sin(yaw)), (0, 0, 0), 2, cv2.LINE_AA)
        for a, b in zip(p.path, p.path[1:], strict=False):
            cv2.line(cv.img, cv.px(*a), cv.px(*b), _bgr(p.clothing.colour), 1, cv2.LINE_AA)
        label = p.name + ("" if p.posture == "standing" else f" ({p.posture})") + ("" if p.gesture == "none" else f" {p.gesture.replace('_', ' ')}")
        cv.text(label, p.pose[0], p.pose[1] - 0.33, 0.38, (120, 0, 0))
    for f in world.geometry.furniture:
        spec = world.pieces[f.name]
        cv.text(f.name, spec.x, spec.y, 0.4)
        if show_approach and f.approach is not None:
            x, y, yd = f.approach
            yaw = math.radians(yd)
            cv2.circle(cv.img, cv.px(x, y), int(0.25 * PX), (200, 120, 0), 1, cv2.LINE_AA)
            cv2.arrowedLine(cv.img, cv.px(x, y), cv.px(x + 0.25 * math.cos(yaw), y + 0.25 * math.sin(yaw)), (200, 120, 0), 2, cv2.LINE_AA, tipLength=0.35)
    sx, sy, syaw = world.geometry.robot_start
    cv2.circle(cv.img, cv.px(sx, sy), int(0.22 * PX), (0, 160, 0), 2, cv2.LINE_AA)
    cv2.arrowedLine(cv.img, cv.px(sx, sy), cv.px(sx + 0.3 * math.cos(math.radians(syaw)), sy + 0.3 * math.sin(math.radians(syaw))), (0, 160, 0), 2, cv2.LINE_AA)
    cv.text("robot start", sx, sy - 0.35, 0.38, (0, 120, 0))
    for name, r in plan.rooms.items():
        cv.text(name.upper(), (r.min[0] + r.max[0]) / 2, r.min[1] + 0.3, 0.55, (90, 40, 40))
    return cv.img
