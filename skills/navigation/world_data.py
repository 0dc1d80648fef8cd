"""Locations and rooms of a world, read from the world file's data (never by importing ``sim``).

The sim engineer writes an explicit ``approach: [x, y, yaw_deg]`` for every piece of furniture
(where the robot stands in front of it, facing it) and the room rectangles under
``floorplan.rooms``; the arena's ``locations`` name the pieces. That is all navigation needs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import yaml

from engine.errors import HomebotError
from engine.registry import unknown_name_hint


@dataclass(frozen=True)
class WorldPlaces:
    approaches: dict[str, tuple[float, float, float]]  # name -> (x, y, yaw radians)
    rooms: dict[str, tuple[float, float, float, float]]  # name -> (xmin, ymin, xmax, ymax)
    room_of: dict[str, str]
    start: tuple[float, float, float] | None

    def approach(self, name: str) -> tuple[float, float, float]:
        if name not in self.approaches:
            raise HomebotError(f"unknown location {name!r}", hint=unknown_name_hint(name, set(self.approaches), "locations"),
                               reference="nav-unknown-location")
        return self.approaches[name]

    def room(self, name: str) -> tuple[float, float, float, float]:
        if name not in self.rooms:
            raise HomebotError(f"unknown room {name!r}", hint=unknown_name_hint(name, set(self.rooms), "rooms"),
                               reference="nav-unknown-room")
        return self.rooms[name]


@cache
def _load(path: str, mtime: float) -> WorldPlaces:
    data = yaml.safe_load(Path(path).read_text()) or {}
    approaches, room_of = {}, {}
    for piece in data.get("furniture", []) or []:
        a = piece.get("approach")
        if a is not None and len(a) == 3:
            approaches[piece["name"]] = (float(a[0]), float(a[1]), math.radians(float(a[2])))
            if piece.get("room"):
                room_of[piece["name"]] = piece["room"]
    rooms = {}
    for name, box in ((data.get("floorplan") or {}).get("rooms") or {}).items():
        (x0, y0), (x1, y1) = box["min"], box["max"]
        rooms[name] = (float(x0), float(y0), float(x1), float(y1))
    s = data.get("robot_start")
    start = (float(s[0]), float(s[1]), math.radians(float(s[2]))) if s and len(s) == 3 else None
    return WorldPlaces(approaches, rooms, room_of, start)


def places(world_path: str | Path) -> WorldPlaces:
    """The navigation-relevant data of a world file (cached per file version)."""
    p = Path(world_path)
    if not p.is_file():
        raise HomebotError(f"world file {p} not found", hint="run on a backend that loads a world (backend sim)")
    return _load(str(p.resolve()), p.stat().st_mtime)
