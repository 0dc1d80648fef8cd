"""Tour legs for any world: the localisation tour of ``missions/tour.yaml``, drawn from a home's own rooms.

The apartment's acceptance tour is a hand-written list of 20 ``navigate`` legs, each to a location
in a neighbouring room, through every room and back to the operator, after the bedroom door is
opened by a stage direction. A generated home (``sim.worlds.generate``) has other rooms and
other furniture words, so its tour is made here by the same rules:

- every hinged door is opened first (``oracle_set_door``: the simulator's hand, as in the
  apartment tour; the robot learns of the open door only through its lidar);
- each leg goes to a location with an approach pose in a room that shares a doorway with the
  room the robot is in (a walk on the doorway graph), the least-visited room first, so every
  room is visited before any is visited a third time;
- within a room, the least-visited location first (ties broken by the seeded draw);
- the last leg goes to ``operator`` (the world's ``robot_start``).

``tour_legs`` gives the location names, ``tour_mission`` the mission text (the same shape as
``missions/tour.yaml``: ``legNN_<place>`` navigate states, each followed by an ``at_NN_<place>``
0.3 s wait where ``homebot bench tour`` reads the oracle's pose). Deterministic per world file
and ``seed``.
"""

from __future__ import annotations

import random
import re
from collections import defaultdict
from pathlib import Path

from sim.worlds.loader import World, load_world

OPERATOR = "operator"


def _doorway_graph(world: World) -> dict[str, set[str]]:
    """Rooms that share a doorway (the outside left out)."""
    rooms = set(world.geometry.floorplan.rooms)
    graph: dict[str, set[str]] = {r: set() for r in rooms}
    for d in world.geometry.floorplan.doorways:
        a, b = d.between
        if a in rooms and b in rooms:
            graph[a].add(b)
            graph[b].add(a)
    return graph


def _located(world: World) -> dict[str, list[str]]:
    """Room -> names of its locations that have an approach pose, in file order."""
    out: dict[str, list[str]] = defaultdict(list)
    for f in world.geometry.furniture:
        if f.approach is not None and f.name in {loc.name for loc in world.arena.locations}:
            out[f.room].append(f.name)
    return dict(out)


def tour_legs(world: World | str | Path, legs: int = 20, seed: int = 0) -> list[str]:
    """``legs`` location names (the last one ``operator``) for a tour of ``world``; see the module doc."""
    if legs < 1:
        raise ValueError("a tour has at least one leg")
    w = world if isinstance(world, World) else load_world(world)
    rng = random.Random(f"homebot-tour-{seed}")
    graph = _doorway_graph(w)
    located = _located(w)
    sx, sy, _ = w.geometry.robot_start
    here = w.room_of(sx, sy) or next(iter(located))
    room_visits: dict[str, int] = defaultdict(int)
    loc_visits: dict[str, int] = defaultdict(int)
    out: list[str] = []
    last: str | None = None
    for _ in range(legs - 1):
        options = [r for r in sorted(graph.get(here, ())) if located.get(r)]
        if not options:  # a room without a doorway to another room with places: any other room
            options = [r for r in sorted(located) if r != here] or [here]
        low = min(room_visits[r] for r in options)
        room = rng.choice([r for r in options if room_visits[r] == low])
        names = [n for n in located[room] if n != last] or located[room]
        low = min(loc_visits[n] for n in names)
        name = rng.choice([n for n in names if loc_visits[n] == low])
        out.append(name)
        room_visits[room] += 1
        loc_visits[name] += 1
        here, last = room, name
    out.append(OPERATOR)
    return out


def _slug(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")


def tour_mission(world: World | str | Path, legs: int = 20, seed: int = 0) -> str:
    """The YAML text of the tour mission of ``world`` (the shape of ``missions/tour.yaml``)."""
    w = world if isinstance(world, World) else load_world(world)
    names = tour_legs(w, legs, seed)
    doors = [d.name for d in w.geometry.floorplan.doorways if d.door is not None and d.name]
    lines = ["# yaml-language-server: $schema=homebot.schema.json",
             f"# The localisation tour of {w.path.name}, made by sim/worlds/tour.py: every hinged door opened by a",
             "# stage direction, then legs to locations in neighbouring rooms, the last back to the operator.",
             "version: 1", "name: tour",
             f"description: {len(names)} navigation legs through the rooms of {w.path.stem} on one localiser run.",
             "outcomes: [succeeded, failed]"]
    states: list[str] = []
    for k, door in enumerate(doors):
        nxt = f"open_door_{k + 1}" if k + 1 < len(doors) else "legs"
        states += [f"  open_door_{k}:", "    skill: oracle_set_door", f"    params: {{door: {door!r}, open: true}}",
                   f"    transitions: {{succeeded: {nxt}, failed: failed}}"]
    lines.append(f"initial: {'open_door_0' if doors else 'legs'}")
    lines.append("states:")
    lines += states
    lines += ["  legs:", "    sequence:"]
    for k, name in enumerate(names, 1):
        s = _slug(name)
        lines.append(f"      - {{name: leg{k:02d}_{s}, skill: navigate, params: {{to: {name!r}}}}}")
        lines.append(f"      - {{name: at_{k:02d}_{s}, skill: wait, params: {{seconds: 0.3}}}}")
    lines.append("    transitions: {succeeded: succeeded, failed: failed}")
    return "\n".join(lines) + "\n"
