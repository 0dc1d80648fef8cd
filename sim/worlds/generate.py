"""Homes nobody has seen: a seeded generator of world files in the existing format.

``generate_world(seed, rooms=K, style=...)`` returns the YAML text of a new home that the same
schema and checks validate (``sim.worlds.loader.load_world``): a hallway with 3-7 rooms off it
(4-8 rooms in all), walls, doorways (every room opens onto the hallway; the kitchen and the
living room also onto each other when they are neighbours), hinged doors with lever handles,
furniture placed by rules a person recognises, the arena vocabulary drawn from word pools
(``sim.worlds.gen_pools``), objects from the object library on the locations that hold their
category, people, a robot start and approach poses for the robot's footprint.

The rules:
- pieces with a back (bed, counter, sink, refrigerator, shelves, cabinets, couch, desk) stand
  against a wall, facing into the room, never in a doorway's entry zone (the door's swing
  and 1.2 m in front of the gap are kept free);
- the bed's head is against the wall, a bedside table beside the head; the counter, the sink
  and the refrigerator share a kitchen wall; the coffee table stands in front of the couch;
- a free-standing table keeps 0.6 m behind its chairs so they can be pulled out;
- objects on a table, counter or cabinet top stand 0.04-0.14 m behind its front edge (the
  edge the approach pose faces), spread along it, as a person sets things down;
- every approach pose stands 0.45 m (refrigerator 0.7 m, drawer cabinet 0.6 m: their doors and
  drawers swing out) in front of the piece, facing it, at least 0.40 m from any other piece and
  wall, so the MSR-1's 0.336 m circumscribed circle fits as well as the HSR's 0.215 m;
- the home is kept only if every approach pose is reachable from the start for both robots on a
  grid rasterised from the geometry with all doors open (``sim.worlds.reach``), else the next
  attempt of the same seed is drawn. One seed, one home: ``random.Random(seed)`` only.

``--style house`` makes bigger rooms, a wider hallway, a back door to the garden, an open-plan
kitchen/living doorway and a door on every bedroom; ``apartment`` (default) is tighter.
"""

from __future__ import annotations

import math
import random
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from engine.errors import HomebotError, SourceErrors
from sim.worlds import gen_pools as pools
from sim.worlds.loader import World


def polygons_overlap(a: np.ndarray, b: np.ndarray, margin: float = 0.0) -> bool:
    """Overlap deeper than ``margin`` of two axis-aligned rectangles (every shape here is one)."""
    return bool(a[:, 0].min() < b[:, 0].max() - margin and b[:, 0].min() < a[:, 0].max() - margin
                and a[:, 1].min() < b[:, 1].max() - margin and b[:, 1].min() < a[:, 1].max() - margin)


def point_polygon_distance(p: np.ndarray, poly: np.ndarray) -> float:
    """Distance from a point to an axis-aligned rectangle (0 inside)."""
    dx = max(poly[:, 0].min() - p[0], 0.0, p[0] - poly[:, 0].max())
    dy = max(poly[:, 1].min() - p[1], 0.0, p[1] - poly[:, 1].max())
    return math.hypot(dx, dy)

GENERATOR_VERSION = 2
"""Bumped whenever the same seed would give another home (caches keyed by it are then stale)."""

T = 0.1  # wall thickness
APPROACH_CLEAR = 0.40  # MSR-1 circumscribed radius 0.336 + margin
STYLES = ("apartment", "house")
ATTEMPTS = 40

Poly = np.ndarray


@dataclass
class _Room:
    role: str
    name: str
    x0: float
    y0: float
    x1: float
    y1: float
    keepout: list[Poly] = field(default_factory=list)  # doorway entry zones, chair clearance

    def rect(self) -> Poly:
        return _box(self.x0, self.y0, self.x1, self.y1)


def _box(x0: float, y0: float, x1: float, y1: float) -> Poly:
    return np.array([[x1, y1], [x0, y1], [x0, y0], [x1, y0]], float)


def _rot_box(x: float, y: float, yaw_deg: float, sx: float, sy: float) -> Poly:
    yaw = math.radians(yaw_deg)
    local = np.array([[sx / 2, sy / 2], [-sx / 2, sy / 2], [-sx / 2, -sy / 2], [sx / 2, -sy / 2]])
    rot = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    return local @ rot.T + np.array([x, y])


def _r(v: float) -> float:
    return round(float(v), 3)


def _sideboard_height(rng: random.Random) -> float:
    """A hall cabinet's or a cupboard's top: 0.75-0.85 m, as sideboards and shoe cabinets are (a
    kitchen counter stays at the standard 0.9 m; the HSR's pick stalls on 0.9 m tops today)."""
    return round(rng.uniform(0.75, 0.85), 2)


class _Home:
    """One attempt at a home: rooms, doorways, pieces; ``place`` enforces the placement rules."""

    def __init__(self, rng: random.Random, n_rooms: int, style: str) -> None:
        self.rng, self.n_rooms, self.style = rng, n_rooms, style
        self.rooms: list[_Room] = []
        self.doorways: list[dict[str, Any]] = []
        self.pieces: list[dict[str, Any]] = []
        self.polys: list[Poly] = []
        self.approaches: list[tuple[float, float]] = []
        self.used_words: set[str] = set()
        self.locations: list[dict[str, Any]] = []

    # ------------------------------------------------------------------ floor plan
    def floorplan(self) -> None:
        rng, house = self.rng, self.style == "house"
        others = (["bedroom"] + rng.sample(pools.EXTRA_ROLES, len(pools.EXTRA_ROLES)))[: self.n_rooms - 3]
        rng.shuffle(others)
        n_bottom = (len(others) + 3) // 2
        # The kitchen and the living room are neighbours in one row (open plan in a house).
        pair = ["kitchen", "living"] if rng.random() < 0.5 else ["living", "kitchen"]
        row = rng.randrange(2) if len(others) + 2 - n_bottom >= 2 else 0
        size = n_bottom if row == 0 else len(others) + 2 - n_bottom
        at = rng.randrange(size - 1)
        if row == 0:
            bottom = others[: n_bottom - 2]
            rows = [bottom[:at] + pair + bottom[at:], others[n_bottom - 2:]]
        else:
            top = others[n_bottom:]
            rows = [others[:n_bottom], top[:at] + pair + top[at:]]
        wmin, wmax = (3.6, 5.0) if house else (3.2, 4.4)
        dmin, dmax = (4.0, 5.0) if house else (3.6, 4.5)
        hall_w = round(rng.uniform(2.0, 2.4) if house else rng.uniform(1.8, 2.1), 2)
        widths = [[round(rng.uniform(wmin, wmax), 2) for _ in row] for row in rows]
        length = max(sum(w) for w in widths)
        for w in widths:
            if w:
                w[-1] = round(w[-1] + length - sum(w), 2)
        depth_b, depth_t = round(rng.uniform(dmin, dmax), 2), round(rng.uniform(dmin, dmax), 2)
        hy0, hy1 = depth_b, depth_b + hall_w
        names: set[str] = set()

        def name_for(role: str) -> str:
            pool = [n for n in pools.ROOM_NAMES[role] if n not in names]
            n = rng.choice(pool)
            names.add(n)
            return n

        hall = _Room("hallway", name_for("hallway"), 0.0, hy0, length, hy1)
        self.rooms.append(hall)
        for r, (row, ws) in enumerate(zip(rows, widths)):
            x = 0.0
            for role, w in zip(row, ws):
                y0, y1 = (0.0, depth_b) if r == 0 else (hy1, hy1 + depth_t)
                self.rooms.append(_Room(role, name_for(role), x, y0, x + w, y1))
                x += w
        # doorways: every room onto the hallway; the front door at the hallway's west end
        self._doorway(hall, None, "W", hall.y0 + hall_w / 2, 1.0, "front door", door=False)
        if house:
            self._doorway(hall, None, "E", hall.y0 + hall_w / 2, 1.0, "back door", door=False)
        door_done = False
        for room in self.rooms[1:]:
            side = "N" if room.y1 <= hy0 + 1e-6 else "S"
            width = round(self.rng.choice([1.0, 1.1, 1.2]), 1)
            lo, hi = room.x0 + 0.35 + width / 2, room.x1 - 0.35 - width / 2
            c = round(rng.uniform(lo, hi), 2)
            hinged = room.role in ("bedroom", "guest", "office") and (house or not door_done or rng.random() < 0.4)
            self._doorway(room, hall, side, c, 1.0 if hinged else width, f"{room.name} door" if hinged else f"{room.name} doorway", door=hinged)
            door_done = door_done or hinged
        kitchen = next(r for r in self.rooms if r.role == "kitchen")
        living = next(r for r in self.rooms if r.role == "living")
        if kitchen.y0 == living.y0 and (abs(kitchen.x1 - living.x0) < 1e-6 or abs(living.x1 - kitchen.x0) < 1e-6):
            west, east = (kitchen, living) if kitchen.x1 <= living.x0 + 1e-6 else (living, kitchen)
            y0, y1 = max(west.y0, east.y0), min(west.y1, east.y1)
            width = 1.6 if house else 1.2
            c = round(rng.uniform(y0 + 0.4 + width / 2, y1 - 0.4 - width / 2), 2)
            self._doorway(west, east, "E", c, width, f"{kitchen.name} doorway", door=False)

    def _doorway(self, room: _Room, other: _Room | None, side: str, along: float, width: float, name: str, door: bool) -> None:
        """A gap on ``side`` of ``room`` (to ``other`` or outside), with entry zones kept free on both sides."""
        if side in ("N", "S"):
            y = room.y1 if side == "N" else room.y0
            centre = (along, y)
        else:
            x = room.x1 if side == "E" else room.x0
            centre = (x, along)
        entry: dict[str, Any] = {"name": name, "between": [room.name, other.name if other else "outside"],
                                 "center": [_r(centre[0]), _r(centre[1])], "width": width}
        if door:
            hinge = self.rng.choice(["west", "east"] if side in ("N", "S") else ["south", "north"])
            entry["door"] = {"hinge": hinge, "opens_into": room.name, "lever": True, "latch_angle_deg": 30}
        self.doorways.append(entry)
        depth = max(1.3, width + 0.2)
        for r in (room, other):
            if r is None:
                continue
            half = width / 2 + 0.2
            if side in ("N", "S"):
                inward = -1.0 if (r.y0 + r.y1) / 2 < centre[1] else 1.0
                ys = sorted((centre[1], centre[1] + inward * depth))
                r.keepout.append(_box(along - half, ys[0], along + half, ys[1]))
            else:
                inward = -1.0 if (r.x0 + r.x1) / 2 < centre[0] else 1.0
                xs = sorted((centre[0], centre[0] + inward * depth))
                r.keepout.append(_box(xs[0], along - half, xs[1], along + half))

    # ------------------------------------------------------------------ placement
    def word(self, role: str) -> str:
        pool = [w for w in pools.FURNITURE_WORDS[role] if w not in self.used_words]
        if not pool:
            pool = [f"{w} {k}" for w in pools.FURNITURE_WORDS[role] for k in range(2, 5) if f"{w} {k}" not in self.used_words]
        w = self.rng.choice(pool)
        self.used_words.add(w)
        return w

    def _fits(self, room: _Room, poly: Poly, approach: tuple[float, float] | None, extra_keepout: bool = True) -> bool:
        lo, hi = poly.min(axis=0), poly.max(axis=0)
        if lo[0] < room.x0 + T / 2 + 0.01 or lo[1] < room.y0 + T / 2 + 0.01 or hi[0] > room.x1 - T / 2 - 0.01 or hi[1] > room.y1 - T / 2 - 0.01:
            return False
        if any(polygons_overlap(poly, q, margin=0.005) for q in self.polys):
            return False
        if extra_keepout and any(polygons_overlap(poly, q, margin=0.005) for q in room.keepout):
            return False
        # keep earlier approach poses free
        if any(point_polygon_distance(np.array(a), poly) < APPROACH_CLEAR for a in self.approaches):
            return False
        if approach is not None:
            ax, ay = approach
            m = APPROACH_CLEAR + T / 2
            if not (room.x0 + m <= ax <= room.x1 - m and room.y0 + m <= ay <= room.y1 - m):
                return False
            if any(point_polygon_distance(np.array(approach), q) < APPROACH_CLEAR for q in self.polys):
                return False
        return True

    def _commit(self, room: _Room, piece: dict[str, Any], poly: Poly, approach: tuple[float, float, float] | None,
                role: str | None, placement: bool) -> dict[str, Any]:
        if approach is not None:
            piece["approach"] = [_r(approach[0]), _r(approach[1]), _r(approach[2])]
            self.approaches.append((approach[0], approach[1]))
        self.pieces.append(piece)
        self.polys.append(poly)
        if role is not None:
            loc: dict[str, Any] = {"name": piece["name"], "room": room.name, "placement": placement}
            if placement and role in pools.CATEGORY_CHOICES:
                loc["category"] = self.rng.choice(pools.CATEGORY_CHOICES[role])
            self.locations.append(loc)
        return piece

    def _pop_piece(self) -> None:
        """Undo the last committed piece (and its approach, location and word)."""
        piece = self.pieces.pop()
        self.polys.pop()
        if "approach" in piece:
            self.approaches.pop()
        if self.locations and self.locations[-1]["name"] == piece["name"]:
            self.locations.pop()
        self.used_words.discard(piece["name"])

    def against_wall(self, room: _Room, role: str | None, kind: str, size: tuple[float, float, float], *,
                     gap: float = 0.45, placement: bool = True, sides: list[str] | None = None,
                     name: str | None = None, colour: str | None = None, along: float | None = None,
                     extra: dict[str, Any] | None = None, tries: int = 60) -> dict[str, Any] | None:
        """Back to a wall of ``room``, front into the room; the approach ``gap`` m in front, facing it."""
        sides = sides or ["N", "S", "E", "W"]
        sx, sy, sz = size
        for _ in range(tries):
            side = self.rng.choice(sides)
            if side in ("N", "S"):
                a = along if along is not None else self.rng.uniform(room.x0 + sy / 2 + 0.06, room.x1 - sy / 2 - 0.06)
                yaw = -90.0 if side == "N" else 90.0
                wy = room.y1 if side == "N" else room.y0
                inward = -1.0 if side == "N" else 1.0
                cx, cy = a, wy + inward * (T / 2 + 0.02 + sx / 2)
                ax, ay = cx, cy + inward * (sx / 2 + gap)
            else:
                a = along if along is not None else self.rng.uniform(room.y0 + sy / 2 + 0.06, room.y1 - sy / 2 - 0.06)
                yaw = 180.0 if side == "E" else 0.0
                wx = room.x1 if side == "E" else room.x0
                inward = -1.0 if side == "E" else 1.0
                cx, cy = wx + inward * (T / 2 + 0.02 + sx / 2), a
                ax, ay = cx + inward * (sx / 2 + gap), cy
            poly = _rot_box(cx, cy, yaw, sx, sy)
            approach = (ax, ay) if role is not None else None
            if not self._fits(room, poly, approach):
                if along is not None:
                    return None
                continue
            piece = {"name": name or self.word(role or kind), "kind": kind, "room": room.name,
                     "pose": [_r(cx), _r(cy), yaw], "size": [sx, sy, sz],
                     "colour": colour or self.rng.choice(pools.FURNITURE_COLOURS)}
            piece.update(extra or {})
            ap = (ax, ay, yaw + 180.0 if yaw <= 0 else yaw - 180.0) if role is not None else None
            return self._commit(room, piece, poly, ap, role, placement)
        return None

    def free_table(self, room: _Room, role: str, size: tuple[float, float, float], chairs: int) -> dict[str, Any] | None:
        """A free-standing table, ``chairs`` chairs behind its back edge with 0.6 m to pull them out."""
        sx, sy, sz = size
        for _ in range(80):
            yaw = self.rng.choice([0.0, 90.0, 180.0, -90.0])
            cx = self.rng.uniform(room.x0 + 1.0, room.x1 - 1.0)
            cy = self.rng.uniform(room.y0 + 1.0, room.y1 - 1.0)
            c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
            poly = _rot_box(cx, cy, yaw, sx, sy)
            ax, ay = cx + c * (sx / 2 + 0.45), cy + s * (sx / 2 + 0.45)
            chair_d = 0.45
            back = sx / 2 + 0.05 + chair_d / 2
            offsets = [0.0] if chairs == 1 else [-sy / 4, sy / 4]
            chair_polys = [(_rot_box(cx - c * back - s * o, cy - s * back + c * o, yaw, chair_d, chair_d),
                            (cx - c * back - s * o, cy - s * back + c * o)) for o in offsets[:chairs]]
            pull = _rot_box(cx - c * (back + chair_d / 2 + 0.3), cy - s * (back + chair_d / 2 + 0.3), yaw, 0.6, sy)
            if not self._fits(room, poly, (ax, ay)):
                continue
            if not all(self._fits(room, p, None) for p, _ in chair_polys) or not self._fits(room, pull, None):
                continue
            if any(polygons_overlap(p, q, 0.005) for p, _ in chair_polys for q in [poly]):
                continue
            piece = {"name": self.word(role), "kind": "table", "room": room.name, "pose": [_r(cx), _r(cy), yaw],
                     "size": [sx, sy, sz], "colour": self.rng.choice(pools.FURNITURE_COLOURS)}
            self._commit(room, piece, poly, (ax, ay, yaw + 180.0 if yaw <= 0 else yaw - 180.0), role, True)
            col = self.rng.choice(["black", "wood", "white", "dark wood"])
            for k, (p, (px, py)) in enumerate(chair_polys):
                self._commit(room, {"name": f"{piece['name']} chair {k + 1}", "kind": "chair", "room": room.name,
                                    "pose": [_r(px), _r(py), yaw], "size": [chair_d, chair_d, 0.9], "colour": col}, p, None, None, False)
            room.keepout.append(pull)
            return piece
        return None

    # ------------------------------------------------------------------ rooms
    def furnish(self) -> bool:
        for room in sorted(self.rooms, key=lambda r: ["hallway", "kitchen", "bedroom", "living"].index(r.role)
                           if r.role in ("hallway", "kitchen", "bedroom", "living") else 9):
            ok = getattr(self, f"_{room.role}")(room)
            if not ok:
                self.failed = room.role
                return False
        return True

    def _hallway(self, r: _Room) -> bool:
        front = self.doorways[0]
        cy = front["center"][1]
        self._commit(r, {"name": self.word("entrance"), "kind": "doormat", "room": r.name, "pose": [_r(r.x0 + 0.4), _r(cy), 0.0],
                         "size": [0.6, 0.9, 0.01], "colour": "brown"}, _rot_box(r.x0 + 0.4, cy, 0, 0.6, 0.9),
                     (r.x0 + 1.2, cy, 180.0), "entrance", False)
        self.start = (_r(r.x0 + 1.2), _r(cy), 0.0)
        self.against_wall(r, "coat_rack", "coat_rack", (0.4, 0.4, 1.75), placement=False, colour="dark wood", gap=0.5)
        return self.against_wall(r, "hall_cabinet", "cabinet", (0.4, round(self.rng.uniform(0.8, 1.2), 2), _sideboard_height(self.rng))) is not None

    def _kitchen(self, r: _Room) -> bool:
        rng = self.rng
        sides = [s for s in ("N", "S", "E", "W")]
        rng.shuffle(sides)
        for side in [x for x in sides for _ in range(6)]:
            span = (r.x0, r.x1) if side in ("N", "S") else (r.y0, r.y1)
            lo = span[0] + 0.08
            cw = round(rng.uniform(1.0, 1.6), 2)
            order = ["refrigerator", "counter", "sink"]
            if rng.random() < 0.5:
                order.reverse()
            widths = {"refrigerator": 0.75, "counter": cw, "sink": 0.8}
            total = sum(widths.values()) + 0.04
            if span[1] - span[0] < total + 0.2:
                continue
            start = rng.uniform(lo, span[1] - 0.08 - total)
            saved = (len(self.pieces), len(self.polys), len(self.approaches), len(self.locations), set(self.used_words))
            a, ok = start, True
            for role in order:
                w = widths[role]
                if role == "refrigerator":
                    got = self.against_wall(r, role, "refrigerator", (0.7, 0.75, 1.8), gap=0.7, colour="white", along=a + w / 2,
                                            sides=[side], extra={"shelves": 3, "door_hinge": rng.choice(["left", "right"])})
                elif role == "counter":
                    got = self.against_wall(r, role, "counter", (0.6, w, 0.9), along=a + w / 2, sides=[side])
                else:
                    got = self.against_wall(r, role, "sink", (0.6, 0.8, 0.9), along=a + w / 2, sides=[side])
                if got is None:
                    ok = False
                    break
                a += w + 0.02
            if ok:
                break
            n, m, k, L, words = saved
            del self.pieces[n:], self.polys[m:], self.approaches[k:], self.locations[L:]
            self.used_words = words
        else:
            return False
        if self.free_table(r, "kitchen_table", (0.8, round(rng.uniform(1.0, 1.3), 2), 0.75), chairs=2) is None:
            return False
        self.against_wall(r, "trash_bin", "trash_bin", (0.35, 0.35, 0.5), placement=False, colour="grey", gap=0.5)
        return True

    def _living(self, r: _Room) -> bool:
        rng = self.rng
        for _ in range(30):
            # the robot stands between the couch and the coffee table (1.2 m apart) to use the couch
            couch = self.against_wall(r, "couch", "couch", (0.9, round(rng.uniform(1.8, 2.2), 2), 0.85), placement=False,
                                      colour=rng.choice(pools.SOFT_COLOURS), gap=0.55, tries=1)
            if couch is None:
                continue
            cx, cy, yaw = couch["pose"]
            c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
            d = 0.45 + 1.2 + 0.25
            tx, ty = cx + c * d, cy + s * d
            poly = _rot_box(tx, ty, yaw, 0.5, 1.0)
            ax, ay = tx + c * (0.25 + 0.45), ty + s * (0.25 + 0.45)
            if self._fits(r, poly, (ax, ay)):
                self._commit(r, {"name": self.word("coffee_table"), "kind": "table", "room": r.name, "pose": [_r(tx), _r(ty), yaw],
                                 "size": [0.5, 1.0, 0.45], "colour": rng.choice(pools.FURNITURE_COLOURS)}, poly,
                             (ax, ay, couch["approach"][2]), "coffee_table", True)
                break
            self._pop_piece()
        else:
            return False
        self.against_wall(r, "side_table", "table", (0.45, 0.45, 0.55))
        return self.against_wall(r, "bookshelf", "bookshelf", (0.35, 0.9, 1.8), extra={"shelves": 4}) is not None

    def _bedroom(self, r: _Room, role: str = "bed", width: float | None = None) -> bool:
        rng = self.rng
        width = width or round(rng.choice([1.4, 1.6]), 1)
        for _ in range(40):
            bed = self.against_wall(r, role, "bed", (2.0, width, 0.55), colour=rng.choice(pools.FURNITURE_COLOURS), tries=1)
            if bed is None:
                continue
            cx, cy, yaw = bed["pose"]
            c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
            # bedside table at the head, beside the bed with room for the robot between
            side = rng.choice([-1.0, 1.0])
            off = width / 2 + 0.45 + 0.2
            hx, hy = cx - c * (1.0 - 0.22) - s * side * off, cy - s * (1.0 - 0.22) + c * side * off
            along = hx if abs(s) > 0.5 else hy
            wall = {90.0: "S", -90.0: "N", 0.0: "W", 180.0: "E"}[yaw]
            got = self.against_wall(r, "bedside_table" if role == "bed" else "armchair_table", "table", (0.4, 0.4, 0.55),
                                    along=along, sides=[wall])
            if got is not None:
                break
            # undo the bed
            self._pop_piece()
        else:
            return False
        if role == "bed":
            return self.against_wall(r, "drawer_cabinet", "drawer_cabinet", (0.45, 0.8, 0.8), gap=0.6, colour="white",
                                     extra={"drawers": 3}) is not None
        return True

    def _office(self, r: _Room) -> bool:
        desk = self.against_wall(r, "desk", "table", (0.7, round(self.rng.uniform(1.2, 1.6), 2), 0.75))
        if desk is None:
            return False
        self.against_wall(r, "office_chair", "chair", (0.5, 0.5, 0.9), placement=False, colour="black")
        self.against_wall(r, "bookshelf", "bookshelf", (0.35, 0.9, 1.8), extra={"shelves": 4})
        return True

    def _guest(self, r: _Room) -> bool:
        if not self._bedroom(r, role="guest_bed", width=0.9):
            return False
        self.against_wall(r, "cupboard", "cabinet", (0.45, 1.0, _sideboard_height(self.rng)))
        return True

    def _dining(self, r: _Room) -> bool:
        if self.free_table(r, "dining_table", (0.9, round(self.rng.uniform(1.4, 1.8), 2), 0.75), chairs=2) is None:
            return False
        self.against_wall(r, "cupboard", "cabinet", (0.45, 1.2, _sideboard_height(self.rng)))
        return True

    def _den(self, r: _Room) -> bool:
        got = self.against_wall(r, "tv_stand", "cabinet", (0.45, 1.4, 0.55))
        self.against_wall(r, "bookshelf", "bookshelf", (0.35, 0.9, 1.8), extra={"shelves": 4})
        return got is not None


# ------------------------------------------------------------------------------ objects & people


def _library() -> dict[str, Any]:
    from sim.worlds import WORLDS_DIR

    return yaml.safe_load((WORLDS_DIR / "objects" / "library.yaml").read_text())


def _surfaces(kind: str, height: float) -> list[str]:
    """The surfaces of a piece of ``kind`` an object of ``height`` m is put on, in order of preference."""
    if kind == "refrigerator":
        return ["shelf_1", "shelf_2"]
    if kind == "bookshelf":
        return ["shelf_2", "shelf_3", "shelf_1"]
    if kind == "sink":
        return ["basin", "top"]
    if kind == "drawer_cabinet":
        return ["drawer_3", "top"] if height <= 0.08 else ["top"]
    return ["top"]


FRONT_KINDS = ("table", "counter", "cabinet", "drawer_cabinet")
"""Pieces whose top holds objects near the edge the robot stands at (local +x: every approach pose
is in front of its piece's +x face)."""
FRONT_DEPTH = (0.04, 0.14)
"""How far behind the front edge an object's near side stands, metres: where a person sets a
thing down on a counter or a table they stand at, and where the arm reaches from the approach
pose over the edge (the one-room manipulation scenes put objects 0.1-0.2 m in)."""


def _front_spot(rng: random.Random, piece: dict[str, Any], size: list[float],
                taken: list[tuple[float, float, float]]) -> tuple[float, float] | None:
    """An ``at`` offset on ``piece``'s top (its frame) near the front edge, clear of the objects
    already put there (each taken as its circumscribed square: the loader draws the yaw)."""
    sx, sy = piece["size"][0], piece["size"][1]
    r = math.hypot(size[0], size[1]) / 2
    lat = sy / 2 - r - 0.03
    if lat < 0 or sx / 2 - r - 0.03 < 0:
        return None
    for _ in range(30):
        dx = max(sx / 2 - rng.uniform(*FRONT_DEPTH) - r, -(sx / 2 - r - 0.03))
        dy = rng.uniform(-lat, lat)
        if all(abs(dx - ox) > r + orr + 0.02 or abs(dy - oy) > r + orr + 0.02 for ox, oy, orr in taken):
            taken.append((dx, dy, r))
            return dx, dy
    return None


def _objects(home: _Home, rng: random.Random) -> tuple[list[dict], list[dict], list[dict]]:
    lib = _library()
    locs_by_cat: dict[str, list[dict]] = {}
    for loc in home.locations:
        if loc.get("category"):
            locs_by_cat.setdefault(loc["category"], []).append(loc)
    kinds = {p["name"]: p for p in home.pieces}
    objects, placements = [], []
    load: dict[tuple[str, str], float] = {}
    front_taken: dict[str, list[tuple[float, float, float]]] = {}
    for name, model in lib.items():
        cat = model["category"]
        if cat not in locs_by_cat or rng.random() < 0.2:
            continue
        for _ in range(6):
            loc = rng.choice(locs_by_cat[cat])
            piece = kinds[loc["name"]]
            w, d = piece["size"][1], piece["size"][0]
            area = model["size"][0] * model["size"][1]
            for surf in _surfaces(piece["kind"], model["size"][2]):
                cap = (0.2 if surf == "basin" else 0.12) * w * d
                if load.get((loc["name"], surf), 0.0) + area <= cap:
                    at = None
                    if surf == "top" and piece["kind"] in FRONT_KINDS:
                        at = _front_spot(rng, piece, model["size"], front_taken.setdefault(loc["name"], []))
                        if at is None:
                            continue
                    load[(loc["name"], surf)] = load.get((loc["name"], surf), 0.0) + area
                    entry = {"object": name, "location": loc["name"]}
                    if surf != "top":
                        entry["surface"] = surf
                    if at is not None:
                        entry.update(at=[_r(at[0]), _r(at[1])], jitter=0.0)
                    placements.append(entry)
                    objects.append({"name": name, "category": cat})
                    break
            else:
                continue
            break
    cats = sorted({o["category"] for o in objects}, key=list(pools.CATEGORY_SINGULAR).index)
    categories = [{"singular": pools.CATEGORY_SINGULAR[c], "plural": c} for c in cats]
    for loc in home.locations:  # a category with no object left: the location keeps no default
        if loc.get("category") and loc["category"] not in cats:
            del loc["category"]
    return objects, placements, categories


def _people(home: _Home, rng: random.Random, names: list[str]) -> list[dict]:
    people: list[dict] = []
    free_names = list(names)
    rng.shuffle(free_names)

    def person(room: _Room, pose: tuple[float, float, float], posture: str, seat: str | None = None) -> dict:
        age = rng.choices(["adult", "child", "elderly"], [6, 1, 2])[0]
        p: dict[str, Any] = {"name": free_names.pop(), "room": room.name, "pose": [_r(pose[0]), _r(pose[1]), _r(pose[2])],
                             "posture": posture}
        if seat:
            p["seat"] = seat
        p["gesture"] = rng.choice(pools.GESTURES)
        p["clothing"] = {"colour": rng.choice(pools.SHIRT_COLOURS), "type": rng.choice(pools.CLOTHING_TYPES),
                         "trousers": rng.choice(pools.TROUSER_COLOURS)}
        p["gender"] = rng.choice(["male", "female"])
        p["age_group"] = age
        p["glasses"] = rng.random() < 0.3
        p["height"] = round(rng.uniform(1.15, 1.4), 2) if age == "child" else round(rng.uniform(1.55, 1.9), 2)
        return p

    by_name = {r.name: r for r in home.rooms}
    for piece in home.pieces:
        if piece["kind"] == "couch" and rng.random() < 0.8:
            x, y, yaw = piece["pose"]
            c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
            lat = rng.uniform(-0.5, 0.5)
            people.append(person(by_name[piece["room"]], (x + 0.15 * c - lat * s, y + 0.15 * s + lat * c, yaw), "sitting", piece["name"]))
        elif piece["kind"] == "bed" and rng.random() < 0.3:
            x, y, yaw = piece["pose"]
            c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
            people.append(person(by_name[piece["room"]], (x + 0.05 * c, y + 0.05 * s, yaw), "lying", piece["name"]))
    standing = rng.randint(1, 3)
    rooms = [r for r in home.rooms if r.role != "hallway"]
    for _ in range(200):
        if standing == 0 or not free_names:
            break
        room = rng.choice(rooms)
        x, y = rng.uniform(room.x0 + 0.7, room.x1 - 0.7), rng.uniform(room.y0 + 0.7, room.y1 - 0.7)
        p = np.array([x, y])
        if any(point_polygon_distance(p, q) < 0.6 for q in home.polys + room.keepout):
            continue
        if any(math.hypot(x - a[0], y - a[1]) < 0.9 for a in home.approaches):
            continue
        if any(math.hypot(x - q["pose"][0], y - q["pose"][1]) < 1.0 for q in people):
            continue
        people.append(person(room, (x, y, rng.choice([0, 90, 180, -90]) + rng.uniform(-20, 20)), "standing"))
        standing -= 1
    return people


# ------------------------------------------------------------------------------ the file


def _dump(doc: dict[str, Any], seed: int, rooms: int, style: str) -> str:
    def flow(v: Any) -> str:
        return yaml.safe_dump(v, default_flow_style=True, width=10_000, sort_keys=False).strip()

    out = [f"# A generated home: homebot world generate --seed {seed} --rooms {rooms} --style {style}",
           f"# (generator version {GENERATOR_VERSION}; sim/worlds/generate.py). Same format as sim/worlds/apartment.yaml.",
           f"rooms: {flow(doc['rooms'])}", "", "locations:"]
    out += [f"  - {flow(x)}" for x in doc["locations"]]
    out += ["", f"names: {flow(doc['names'])}", "", f"synonyms: {flow(doc['synonyms'])}", "", "categories:"]
    out += [f"  - {flow(x)}" for x in doc["categories"]]
    out += ["", "objects:"] + [f"  - {flow(x)}" for x in doc["objects"]]
    out += ["", f"robot_start: {flow(doc['robot_start'])}", "", "floorplan:", "  wall_height: 2.4", f"  wall_thickness: {T}", "  rooms:"]
    out += [f"    {k}: {flow(v)}" for k, v in doc["floorplan"]["rooms"].items()]
    out += ["  doorways:"] + [f"    - {flow(d)}" for d in doc["floorplan"]["doorways"]]
    out += ["", "furniture:"] + [f"  - {flow(x)}" for x in doc["furniture"]]
    out += ["", "placements:"] + [f"  - {flow(x)}" for x in doc["placements"]]
    out += ["", "people:"] + [f"  - {flow(x)}" for x in doc["people"]]
    return "\n".join(out) + "\n"


def _attempt(rng: random.Random, rooms: int, style: str) -> dict[str, Any] | None:
    home = _Home(rng, rooms, style)
    home.floorplan()
    if not home.furnish():
        return None
    objects, placements, categories = _objects(home, rng)
    names = sorted(rng.sample(pools.PEOPLE_NAMES, 8))
    people = _people(home, rng, names)
    words = {loc["name"] for loc in home.locations} | {o["name"] for o in objects}
    synonyms = {k: v for k, v in pools.SYNONYMS.items() if k in words and not set(v) & words}
    order = ["hallway", "kitchen", "living", "bedroom", "office", "guest", "dining", "den"]
    room_list = sorted(home.rooms, key=lambda r: order.index(r.role))
    return {
        "rooms": [r.name for r in room_list],
        "locations": home.locations, "names": names, "synonyms": synonyms, "categories": categories, "objects": objects,
        "robot_start": list(home.start),
        "floorplan": {"rooms": {r.name: {"min": [_r(r.x0), _r(r.y0)], "max": [_r(r.x1), _r(r.y1)]} for r in room_list},
                      "doorways": home.doorways},
        "furniture": home.pieces, "placements": placements, "people": people,
    }


def generate_world(seed: int, rooms: int | None = None, style: str = "apartment") -> str:
    """The YAML text of generated home ``seed`` (validated and reachable), deterministic per arguments."""
    return generate(seed, rooms, style)[0]


def generate(seed: int, rooms: int | None = None, style: str = "apartment") -> tuple[str, World]:
    """The YAML text of generated home ``seed`` and the validated :class:`World` it loads as."""
    if style not in STYLES:
        raise HomebotError(f"unknown style {style!r}", hint=f"use one of: {', '.join(STYLES)}")
    if seed < 0:
        raise HomebotError(f"--seed {seed} is negative", hint="a whole number >= 0, e.g. --seed 123")
    rng = random.Random(f"homebot-world-{seed}-{style}")
    k = rooms if rooms is not None else rng.randint(5, 7) if style == "house" else rng.randint(4, 6)
    if not 4 <= k <= 8:
        raise HomebotError(f"--rooms {k} is outside 4-8", hint="a home has 4 to 8 rooms, the hallway included, e.g. --rooms 5")
    from sim.worlds.loader import load_world
    from sim.worlds.reach import check_reachable

    last = "no attempt furnished every room"
    for _ in range(ATTEMPTS):
        doc = _attempt(rng, k, style)
        if doc is None:
            continue
        text = _dump(doc, seed, k, style)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / f"generated-{seed}.yaml"
            path.write_text(text)
            try:
                world = load_world(path)
            except SourceErrors as exc:
                last = exc.problems[0].message
                continue
            reach = check_reachable(world)
            if not reach.ok:
                last = f"unreachable approach poses {reach.unreachable}"
                continue
        return text, world
    raise HomebotError(f"could not generate a valid home for seed {seed} with {k} rooms in {ATTEMPTS} attempts ({last})",
                       hint="try another --seed or --rooms")


def cached_generated(seed: int, rooms: int | None = None, style: str = "apartment") -> Path:
    """``~/.cache/homebot/worlds/generated-SEED.yaml`` (written if missing or stale): ``--world generated:SEED``."""
    cache = Path.home() / ".cache" / "homebot" / "worlds"
    suffix = "" if rooms is None and style == "apartment" else f"-{style}-{rooms or 'any'}"
    path = cache / f"generated-{seed}{suffix}.yaml"
    text = generate_world(seed, rooms, style)
    if not path.is_file() or path.read_text() != text:
        cache.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return path


def parse_generated(spec: str) -> Path:
    """``generated:SEED`` (optionally ``generated:SEED:ROOMS`` or ``generated:SEED:ROOMS:STYLE``) -> its cached file."""
    parts = spec.split(":")[1:]
    try:
        seed = int(parts[0])
        rooms = int(parts[1]) if len(parts) > 1 and parts[1] else None
    except (ValueError, IndexError):
        raise HomebotError(f"world {spec!r}: the seed is not a whole number",
                           hint="write generated:SEED, e.g. --world generated:123 (or generated:123:6:house)") from None
    style = parts[2] if len(parts) > 2 else "apartment"
    return cached_generated(seed, rooms, style)
