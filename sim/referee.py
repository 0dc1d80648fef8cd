"""The referee of a GPSR episode: stage the world for a command, then judge it from the truth.

:func:`stage` rewrites a world's start state for a command's tasks as a referee sets up the
arena: the object a ``find_object`` names goes on the reachable part of the placement (or of a
room's open placement) the command says - its front strip, facing the approach pose, as a referee
puts it where a robot could take it; a shut or deep placement named (the refrigerator, the bookshelf)
gets the object inside, on a shelf, as the command says it is (the robot must open the door or reach
in, or fail and say so: the arena offers that placement); one named without a place leaves such a
piece for an open placement of its category. The person a ``find_person`` names or describes stands by the place named, with
the gesture and shirt asked for; everything else stays where the world's seed put it. A name or
place the world cannot stage is reported (:class:`Unstageable`), not run.

:func:`judge` reads the world's ground truth - through the backend's oracle and the simulator's
people, which is where scoring belongs - after each task and at the end, and returns the checks
``{"what", "expected", "observed", "ok"}`` of the command.
"""

from __future__ import annotations

import math
import random
import re
import shutil
from copy import deepcopy
from pathlib import Path
from typing import Any

import yaml

OPEN_KINDS = {"table", "counter", "bed", "cabinet", "drawer_cabinet"}  # surfaces an object can be put on and seen from the approach pose
GESTURES = {"waving": "waving", "raising their left arm": "raising_left_arm", "raising their right arm": "raising_right_arm",
            "pointing to the left": "pointing_left", "pointing to the right": "pointing_right",
            "raising_left_arm": "raising_left_arm", "raising_right_arm": "raising_right_arm"}
GENDER = {"man": "male", "men": "male", "boy": "male", "boys": "male", "male": "male", "woman": "female",
          "women": "female", "girl": "female", "girls": "female", "female": "female"}
CLOTHES = {"t shirt": "t-shirt", "shirt": "shirt", "blouse": "blouse", "sweater": "sweater", "coat": "coat", "jacket": "jacket"}


class Unstageable(Exception):
    """The world cannot be set up for this command (a name or place it does not have)."""


def _ref(v: Any) -> bool:
    return isinstance(v, str) and v.startswith("$")


def _steps(tasks: list[Any]) -> list[tuple[str, dict]]:
    """Every (kind, args), loop bodies included."""
    out = []
    for t in tasks:
        kind, args = (t.kind, dict(t.args)) if hasattr(t, "kind") else (t["kind"], dict(t.get("args", {})))
        out.append((kind, args))
        if kind == "for_each":
            out += _steps(args.get("do", []))
    return out


class Stage:
    """A staged world: the YAML data to load, and what the referee set up (for the judge)."""

    def __init__(self, data: dict, source: Path) -> None:
        self.data = data
        self.source = source
        self.objects: dict[str, str] = {}  # object -> location it was put on
        self.people: dict[str, dict] = {}  # name -> its person entry
        # (top-level task index, name, [x, y, yaw_deg]): a person met before walks to the next place
        # the command names ("meet Robin at the coat rack then locate them in the living room"): the
        # referee moves them when that task starts, as one asks a volunteer to go there
        self.moves: list[tuple[int, str, list[float]]] = []
        # what the operator answers when asked ("where is jamie" -> "Jamie is at the desk."): the
        # 2019 incomplete commands ask them ("Follow Jamie": where is Jamie?)
        self.operator: dict[str, str] = {}

    def write(self, folder: Path) -> Path:
        path = folder / f"{self.source.stem}.yaml"  # same stem: the world's map is found by it
        path.write_text(yaml.safe_dump(self.data, sort_keys=False))
        # the robot's perception reads its object library (shapes, sizes, masses, categories) from
        # objects/library.yaml beside the world file, as a team keeps it beside its arena: without
        # it every object was seen with no category and no model (find 'drinks' saw three drinks
        # and matched none; 'the heaviest' had no masses: eval seeds 472, 475)
        lib = folder / "objects" / "library.yaml"
        src = self.data.get("object_library")
        if src and Path(src).is_file() and not lib.exists():
            lib.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, lib)
        return path


def stage(world_file: Path, tasks: list[Any], seed: int) -> Stage:
    """Set up ``world_file``'s start state for ``tasks`` (raises :class:`Unstageable`)."""
    rng = random.Random(seed)
    data = yaml.safe_load(world_file.read_text())
    st = Stage(deepcopy(data), world_file)
    d = st.data
    lib = d.get("object_library", "objects/library.yaml")
    lib_path = world_file.parent / lib
    if not lib_path.exists():  # as the world loader does: a world outside sim/worlds uses the shipped library
        lib_path = Path(__file__).resolve().parent / "worlds" / lib
    d["object_library"] = str(lib_path.resolve())
    locs = {loc["name"]: loc for loc in d.get("locations", [])}
    furn = {f["name"]: f for f in d.get("furniture", [])}
    rooms = d["floorplan"]["rooms"]
    cats = {c.get("plural"): c for c in d.get("categories", [])} | {c.get("singular"): c for c in d.get("categories", [])}
    objects = {o["name"]: o for o in d.get("objects", [])}
    library = yaml.safe_load(lib_path.read_text()) or {}
    reached: dict[str, list[tuple[float, float, float]]] = {}  # location -> (dx, dy, radius) staged on it

    def is_open(name: str) -> bool:
        return furn.get(name, {}).get("kind") in OPEN_KINDS and bool(locs.get(name, {}).get("placement"))

    def open_spot(where: str | None) -> str | None:
        if where is None:
            return None
        if where in locs:
            # the placement the command names, open or not: "an orange from the refrigerator" is in the
            # refrigerator (moving it to an open table would judge a different, easier command)
            return where
        if where in rooms:
            spots = sorted(n for n, loc in locs.items() if loc.get("room") == where and is_open(n))
            if not spots:
                raise Unstageable(f"room {where!r} has no open placement to put an object on")
            return rng.choice(spots)
        raise Unstageable(f"the world has no place {where!r}")

    def home_spot(name: str) -> str | None:
        """Where an object named without a place is put: where the seed put it when that is open,
        else an open placement of its category (a drink in the shut refrigerator: the side table),
        else one of its room's."""
        now = next((p.get("location") for p in d.get("placements", []) if p.get("object") == name), None)
        if now is not None and is_open(now):
            return now
        cat = objects[name].get("category")
        spots = sorted(n for n, loc in locs.items() if loc.get("category") == cat and is_open(n))
        if spots:
            return rng.choice(spots)
        room = locs.get(now, {}).get("room") if now else None
        spots = sorted(n for n, loc in locs.items() if is_open(n) and (room is None or loc.get("room") == room))
        return rng.choice(spots) if spots else None

    def put(name: str, spot: str) -> None:
        """The object first on its piece (the seed's others then keep clear of it), on the reachable part."""
        d["placements"] = [p for p in d.get("placements", []) if p.get("object") != name]
        if is_open(spot):
            entry = _reachable(name, spot, furn[spot], library.get(name, {}), rng, reached.setdefault(spot, []))
        else:  # a shelf of a shut or deep piece: where the loader puts it, as the seed would
            entry = {"object": name, "location": spot}
        d["placements"].insert(0, entry)
        st.objects[name] = spot

    people = d.get("people", [])
    used: set[str] = set()
    place_of: dict[str, str] = {}
    top = _top_index(tasks)
    last_nav = -1
    for j, (kind, args) in enumerate(_steps(tasks)):
        if kind == "navigate" and isinstance(args.get("to"), str) and not _ref(args["to"]):
            place_of["last"] = args["to"]
            last_nav = top[j]
        if kind == "find_object":
            name = args.get("object")
            if _ref(name):
                continue
            if name is None and args.get("category"):
                c = cats.get(args["category"])
                if c is None:
                    raise Unstageable(f"the world has no category {args['category']!r}")
                members = sorted(n for n, o in objects.items() if o.get("category") == c.get("plural"))
                if not members:
                    raise Unstageable(f"no object of {args['category']!r} in the world")
                name = rng.choice(members)
            if name not in objects:
                raise Unstageable(f"the world has no object {name!r}")
            where = args.get("where") if isinstance(args.get("where"), str) else None
            if where is None and args.get("candidates"):  # the likely places: an open one first (the search looks there)
                cands = [str(c) for c in args["candidates"]]
                where = rng.choice([c for c in cands if is_open(c)] or cands)
            spot = open_spot(where) if where is not None else home_spot(name)
            if spot is not None and name not in st.objects:
                put(name, spot)
        if kind == "describe" and args.get("category") and isinstance(args.get("where"), str) and not _ref(args["where"]):
            # "the three biggest dishes on the hallway cabinet": that many of the category are put there
            c = cats.get(args["category"])
            spot = open_spot(args["where"])
            members = sorted(n for n, o in objects.items() if c is not None and o.get("category") == c.get("plural"))
            already = [pl["object"] for pl in d.get("placements", []) if pl.get("location") == spot and pl["object"] in members]
            want = {"two": 2, "three": 3, "2": 2, "3": 3}.get(str(args.get("count")), 2)
            for name in rng.sample([m for m in members if m not in already], max(0, min(want - len(already), len(members) - len(already)))):
                d["placements"] = [q for q in d.get("placements", []) if q.get("object") != name]
                d["placements"].append({"object": name, "location": spot})
                st.objects[name] = spot
        if kind == "ask" and args.get("person") == "operator" and str(args.get("question", "")).lower().startswith("where is "):
            place_of["asked"] = str(args["question"]).lower().rstrip("?")
        if kind in ("find_person", "guide", "follow") and kind == "find_person":
            name = args.get("name")
            where = args.get("where") if isinstance(args.get("where"), str) else place_of.get("last")
            if _ref(where) and place_of.get("asked") and name:  # the operator says where: a place the referee picks
                where = rng.choice(sorted(n for n in locs if furn.get(n, {}).get("approach")))
                st.operator[place_of.pop("asked")] = f"{name} is at the {where}."
            if where is None or args.get("count") == "all":
                continue
            if where not in locs and where not in rooms:
                raise Unstageable(f"the world has no place {where!r}")
            if name and name in st.people:  # met before: they walk on to this place when the robot heads there
                x, y, yaw = _person_spot(d, where, rng)
                st.moves.append((last_nav if last_nav >= 0 else top[j], name, [x, y, yaw]))
                continue
            free = [p for p in people if p["name"] not in used]
            if not free:
                raise Unstageable("the world has too few people for this command")
            p = next((q for q in free if q["name"] == name), free[0])
            if name and name != p["name"]:
                for q in people:  # the name belongs to this person now
                    if q["name"] == name:
                        q["name"] = p["name"]
                p["name"] = name
            used.add(p["name"])
            x, y, yaw = _person_spot(d, where, rng)
            p.update({"room": locs[where]["room"] if where in locs else where, "pose": [x, y, yaw], "posture": "standing",
                      "path": []})
            p.pop("seat", None)
            g = args.get("gesture")
            p["gesture"] = GESTURES.get(str(g), "waving" if g else p.get("gesture", "none")) if g else "none"
            if args.get("pose") in ("sitting", "lying"):
                _seat(d, p, where, str(args["pose"]), (x, y, yaw), people)
            if args.get("color") or args.get("clothes"):
                cl = dict(p.get("clothing", {}))
                if args.get("color"):
                    cl["colour"] = "grey" if args["color"] == "gray" else args["color"]
                if args.get("clothes"):
                    cl["type"] = CLOTHES.get(args["clothes"], "shirt")
                p["clothing"] = cl
            st.people[p["name"]] = p
    return st


FRONT = (0.10, 0.20)
"""How far in from a placement's front edge the referee puts an object's centre (m): within the
reach of an arm over the edge (an apple 0.5 m back on the 0.6 m deep kitchen counter, z 0.94, was
out of every base pose's reach, eval seed 406)."""
LATERAL = 0.30
"""At most this far (m) either side of the piece's middle, in front of the approach pose."""


def _reachable(name: str, spot: str, f: dict, model: dict, rng: random.Random, taken: list[tuple[float, float, float]]) -> dict:
    """A placement of ``name`` on ``spot``'s front strip: the part of its surface nearest the
    approach pose (``at`` in the surface frame, no jitter), clear of what the referee put there."""
    from sim.worlds.layout import piece
    from sim.worlds.schema import Furniture

    entry: dict[str, Any] = {"object": name, "location": spot}
    if not f.get("approach"):
        return entry
    try:
        spec = piece(Furniture.model_validate(f))
    except Exception:  # noqa: BLE001 - a piece the schema reads differently: anywhere on it, as the seed would
        return entry
    surf = spec.surfaces.get("top") or spec.surfaces.get(spec.default_surface)
    if surf is None:
        return entry
    size = model.get("size", [0.1, 0.1, 0.1])
    r = math.hypot(size[0], size[1]) / 2 + 0.015  # any yaw the loader draws keeps it on the board
    c, sn = math.cos(surf.yaw), math.sin(surf.yaw)
    ax, ay = f["approach"][0] - surf.center[0], f["approach"][1] - surf.center[1]
    local = (c * ax + sn * ay, -sn * ax + c * ay)
    axis = 0 if abs(local[0]) / surf.half[0] >= abs(local[1]) / surf.half[1] else 1
    sign = 1.0 if local[axis] > 0 else -1.0
    room_d, room_l = surf.half[axis] - r, min(surf.half[1 - axis] - r, LATERAL)
    if room_d < 0 or room_l < 0:
        return entry
    for _ in range(30):
        depth = sign * max(-room_d, surf.half[axis] - max(rng.uniform(*FRONT), r))
        lat = rng.uniform(-room_l, room_l)
        at = (depth, lat) if axis == 0 else (lat, depth)
        if all(math.hypot(at[0] - ox, at[1] - oy) > r + orad for ox, oy, orad in taken):
            taken.append((at[0], at[1], r))
            return entry | {"at": [round(at[0], 3), round(at[1], 3)], "jitter": 0.0}
    return entry


SEATS = {"sitting": ("couch", "chair"), "lying": ("bed",)}


def _seat(d: dict, p: dict, where: str, posture: str, spot: tuple[float, float, float], people: list[dict]) -> None:
    """Seat (or lay down) a staged person as the command describes them: on a free couch or chair
    (a bed to lie on) when the command names that piece or a room that has one, else on a chair
    (a mat on the floor to lie on) the referee brings to the spot by the place named - a person
    staged standing never matched "the sitting person" (eval seed 308)."""
    furn = {f["name"]: f for f in d.get("furniture", [])}
    taken = {q.get("seat") for q in people if q is not p}
    room = p["room"]
    piece = furn.get(where) if furn.get(where, {}).get("kind") in SEATS[posture] else None
    if piece is None and where in d["floorplan"]["rooms"]:
        piece = next((f for f in d.get("furniture", []) if f.get("room") == room and f.get("kind") in SEATS[posture]
                      and f["name"] not in taken), None)
    if piece is None:  # the referee brings a chair (a mat to lie on) to the spot
        x, y, yaw = spot
        n = sum(1 for f in d.get("furniture", []) if f["name"].startswith("referee "))
        if posture == "sitting":
            piece = {"name": f"referee chair {n + 1}", "kind": "chair", "room": room, "pose": [x, y, yaw], "size": [0.5, 0.5, 0.9],
                     "colour": "black"}
        else:
            piece = {"name": f"referee mat {n + 1}", "kind": "doormat", "room": room, "pose": [x, y, _lying_yaw(d, room, x, y, yaw)],
                     "size": [1.9, 0.8, 0.01], "colour": "blue"}
        d.setdefault("furniture", []).append(piece)
    px, py, pyaw = piece["pose"]
    c, sn = math.cos(math.radians(pyaw)), math.sin(math.radians(pyaw))
    ahead = {"couch": 0.15, "chair": 0.03}.get(piece["kind"], 0.05)  # as the world generator seats people
    p.update({"posture": posture, "seat": piece["name"], "pose": [round(px + ahead * c, 3), round(py + ahead * sn, 3), pyaw]})


def _lying_yaw(d: dict, room: str, x: float, y: float, facing: float) -> float:
    """A heading along which a 1.9 m x 0.8 m mat centred at (x, y) lies inside the room, clear of furniture."""
    import numpy as np

    from sim.worlds.layout import footprint, point_polygon_distance
    from sim.worlds.schema import Furniture

    r = d["floorplan"]["rooms"][room]
    polys = []
    for f in d.get("furniture", []):
        if f.get("size", [0, 0, 1])[2] >= 0.05:
            try:
                polys.append(footprint(Furniture.model_validate(f)))
            except Exception:  # noqa: BLE001 - a piece the schema reads differently is left out of the check
                continue
    for turn in (0, 90, 45, -45, 30, -30, 60, -60, 15, -15, 75, -75):
        yaw = math.radians(facing + turn)
        c, s = math.cos(yaw), math.sin(yaw)
        corners = [(x + a * 0.95 * c - b * 0.4 * s, y + a * 0.95 * s + b * 0.4 * c) for a in (-1, 1) for b in (-1, 1)]
        if all(r["min"][0] + 0.15 <= cx <= r["max"][0] - 0.15 and r["min"][1] + 0.15 <= cy <= r["max"][1] - 0.15 for cx, cy in corners) \
                and all(point_polygon_distance(np.array(q), poly) > 0.1 for q in corners for poly in polys):
            return round(facing + turn, 1)
    raise Unstageable(f"no room for a person to lie down in the {room}")


def _top_index(tasks: list[Any]) -> list[int]:
    """For each step of :func:`_steps`, the index of the top-level task it belongs to."""
    out: list[int] = []
    for i, t in enumerate(tasks):
        kind, args = (t.kind, dict(t.args)) if hasattr(t, "kind") else (t["kind"], dict(t.get("args", {})))
        out.append(i)
        if kind == "for_each":
            out += [i] * len(_steps(args.get("do", [])))
    return out


def move_person(backend: Any, name: str, pose: list[float]) -> None:
    """Put a person (standing, still) at ``pose`` [x, y, yaw_deg]: the referee's relocation of a volunteer."""
    agents = getattr(backend, "agents", None)
    pbp = backend.world.people.get(name)
    if agents is None or pbp is None:
        return
    agents._move(name, pose[0], pose[1], math.radians(pose[2]))


def _person_spot(d: dict, where: str, rng: random.Random) -> tuple[float, float, float]:
    """A free standing spot by a location (beside its approach pose) or in a room."""
    import numpy as np

    from sim.worlds.layout import point_polygon_distance
    from sim.worlds.schema import Furniture

    furn = {f["name"]: f for f in d.get("furniture", [])}
    rooms = d["floorplan"]["rooms"]
    polys = []
    from sim.worlds.layout import footprint

    for f in d.get("furniture", []):
        if f.get("size", [0, 0, 1])[2] < 0.05:
            continue  # a doormat or a rug: a person may stand on it
        try:
            polys.append(footprint(Furniture.model_validate(f)))
        except Exception:  # noqa: BLE001 - a piece the schema reads differently is left out of the check
            continue
    if where in furn and furn[where].get("approach"):
        ax, ay, ayaw = furn[where]["approach"]
        room = next(loc["room"] for loc in d["locations"] if loc["name"] == where)
        centre = (ax, ay)
        face = math.radians(ayaw)
    else:
        room = where
        r = rooms[where]
        centre = ((r["min"][0] + r["max"][0]) / 2, (r["min"][1] + r["max"][1]) / 2)
        face = rng.uniform(-math.pi, math.pi)
    r = rooms[room]
    # in front of the robot standing at the approach pose first (in view of its camera: a referee
    # puts the person by the place, where the robot arriving there sees them), then around it
    for radius in (1.2, 1.5, 1.0, 1.8, 0.8, 2.1, 0.5, 0.0):  # 1.8 m behind the robot at the entrance was not seen (seed 7)
        for rel in (30, -30, 50, -50, 70, -70, 90, -90, 120, -120, 150, -150, 180, 0):
            a = face + math.radians(rel)
            x, y = centre[0] + radius * math.cos(a), centre[1] + radius * math.sin(a)
            if not (r["min"][0] + 0.45 <= x <= r["max"][0] - 0.45 and r["min"][1] + 0.45 <= y <= r["max"][1] - 0.45):
                continue
            if any(math.hypot(x - f["approach"][0], y - f["approach"][1]) < 0.75 for f in d.get("furniture", []) if f.get("approach")):
                continue  # not on a place's approach pose: the robot could not stand there (guide ended goal_occupied)
            if all(point_polygon_distance(np.array([x, y]), poly) > 0.45 for poly in polys):
                facing = math.degrees(math.atan2(centre[1] - y, centre[0] - x)) if radius > 0 else 0.0
                return round(x, 3), round(y, 3), round(facing, 1)
    raise Unstageable(f"no free spot for a person at {where!r}")


# ------------------------------------------------------------------------------------- judging
def _room_of(d: dict, x: float, y: float) -> str | None:
    for room, r in d["floorplan"]["rooms"].items():
        if r["min"][0] <= x <= r["max"][0] and r["min"][1] <= y <= r["max"][1]:
            return room
    return None


class Truth:
    """What the judge reads of a running backend (the oracle and the simulator's people)."""

    def __init__(self, backend: Any, data: dict) -> None:
        self.b = backend
        self.d = data

    def robot(self) -> tuple[float, float]:
        p = self.b.oracle.robot_pose()
        return p.x, p.y

    def obj(self, name: str) -> tuple[float, float, float] | None:
        try:
            pose = self.b.oracle.object_pose(name)
        except Exception:  # noqa: BLE001 - an object the world does not have
            return None
        m = np.asarray(pose)
        return (float(m[0, 3]), float(m[1, 3]), float(m[2, 3])) if m.shape == (4, 4) else tuple(map(float, m[:3]))

    def person(self, name: str) -> tuple[float, float] | None:
        if name not in self.b.world.people:
            return None
        x, y, _ = self.b.agents.position(name)
        return x, y

    def said(self) -> list[str]:
        return [t for _, t in self.b.robot.speech.log]


import numpy as np


def _place_xy(d: dict, place: str) -> tuple[float, float] | None:
    for f in d.get("furniture", []):
        if f["name"] == place:
            return float(f["pose"][0]), float(f["pose"][1])
    return None


def _approach_xy(d: dict, place: str) -> tuple[float, float] | None:
    for f in d.get("furniture", []):
        if f["name"] == place and f.get("approach"):
            return float(f["approach"][0]), float(f["approach"][1])
    return None


def _on_piece(d: dict, place: str, o: tuple[float, float, float]) -> bool:
    """Whether a point stands on a piece of furniture: within its footprint (``pose`` and ``size``
    [depth, width, height], depth along its yaw; 2 cm margin) and above the floor. The 0.8 m
    radius about the centre alone failed an apple 11 cm in from the foot of the 2 m bed (seed 520)."""
    for f in d.get("furniture", []):
        if f["name"] == place and f.get("size"):
            yaw = math.radians(float(f["pose"][2]))
            dx, dy = o[0] - float(f["pose"][0]), o[1] - float(f["pose"][1])
            along, across = dx * math.cos(yaw) + dy * math.sin(yaw), -dx * math.sin(yaw) + dy * math.cos(yaw)
            return abs(along) <= float(f["size"][0]) / 2 + 0.02 and abs(across) <= float(f["size"][1]) / 2 + 0.02 and o[2] > 0.2
    return False


def judge(truth: Truth, tasks: list[Any], snapshots: dict[int, dict], outcome_by_task: list[str]) -> list[dict]:
    """The checks of a command from the truth after each task (``snapshots[i]``) and at the end."""
    d = truth.d
    checks: list[dict] = []
    start = d.get("robot_start", [0, 0, 0])
    steps = [(t.kind, dict(t.args)) if hasattr(t, "kind") else (t["kind"], dict(t.get("args", {}))) for t in tasks]
    held: str | None = None
    last_answer_name: str | None = None
    plural = {c.get("singular"): c.get("plural") for c in d.get("categories", [])} | {c.get("plural"): c.get("plural") for c in d.get("categories", [])}
    it_category: str | None = None  # "bring me the decorations": `$it` is whichever decoration the robot found
    for i, (kind, args) in enumerate(steps):
        snap = snapshots.get(i, {})
        if kind == "find_object" and not isinstance(args.get("object"), str) and args.get("category"):
            it_category = plural.get(args["category"], args["category"])
            members = [o["name"] for o in d.get("objects", []) if o.get("category") == it_category]
            objs = snap.get("objects", {})
            rx, ry = snap.get("robot", truth.robot())
            near = sorted((math.hypot(o[0] - rx, o[1] - ry), m) for m in members if (o := objs.get(m)) is not None)
            ok = bool(near) and near[0][0] <= 2.5 and i < len(outcome_by_task) and outcome_by_task[i] == "succeeded"
            checks.append({"what": f"robot found one of the {it_category}", "expected": "task succeeded, one within 2.5 m",
                           "observed": f"{outcome_by_task[i] if i < len(outcome_by_task) else 'not run'}, "
                                       + (f"{near[0][1]} {near[0][0]:.2f} m" if near else "none"), "ok": ok})
            continue
        if kind == "pick" and args.get("object") == "$it" and it_category is not None:
            # the member the pick moved (the one in the hand), else the one nearest the robot
            members = [o["name"] for o in d.get("objects", []) if o.get("category") == it_category]
            before, after = snapshots.get(i - 1, {}).get("objects", {}), snap.get("objects", {})
            rx, ry = snap.get("robot", truth.robot())
            moved = [(math.dist(before[m], after[m]), m) for m in members if before.get(m) and after.get(m)]
            near = [(-math.hypot(after[m][0] - rx, after[m][1] - ry), m) for m in members if after.get(m)]
            best = max(moved) if moved and max(moved)[0] > 0.05 else (max(near) if near else None)
            if best is not None:
                args = dict(args, object=best[1])
        if kind == "navigate" and isinstance(args.get("to"), str) and not _ref(args["to"]):
            to = args["to"]
            rx, ry = snap.get("robot", truth.robot())
            if to == "operator":
                dist = math.hypot(rx - start[0], ry - start[1])
                checks.append({"what": "robot back at the operator", "expected": "<= 1.0 m", "observed": f"{dist:.2f} m", "ok": dist <= 1.0})
            elif to in d["floorplan"]["rooms"]:
                room = _room_of(d, rx, ry)
                checks.append({"what": f"robot in the {to}", "expected": to, "observed": room, "ok": room == to})
            else:
                xy = _place_xy(d, to)
                dist = math.hypot(rx - xy[0], ry - xy[1]) if xy else float("inf")
                # or where a robot stands at it: the 2 m bed's approach pose is 1.55 m from its centre (seed 520)
                ap = _approach_xy(d, to)
                at = ap is not None and math.hypot(rx - ap[0], ry - ap[1]) <= 0.5
                checks.append({"what": f"robot at the {to}", "expected": "<= 1.5 m, or its approach pose within 0.5 m",
                               "observed": f"{dist:.2f} m", "ok": dist <= 1.5 or at})
        elif kind in ("find_object", "pick") and isinstance(args.get("object"), str) and not _ref(args["object"]):
            name = args["object"]
            o = snap.get("objects", {}).get(name)
            rx, ry = snap.get("robot", truth.robot())
            if kind == "pick":
                ok = (o is not None and o[2] > 0.25 and math.hypot(o[0] - rx, o[1] - ry) < 0.9
                      and i < len(outcome_by_task) and outcome_by_task[i] == "succeeded")
                checks.append({"what": f"{name} in the robot's hand", "expected": "pick succeeded, object within 0.9 m of the robot",
                               "observed": None if o is None else f"z {o[2]:.2f} m, {math.hypot(o[0] - rx, o[1] - ry):.2f} m away", "ok": ok})
                held = name
            else:
                dist = math.hypot(o[0] - rx, o[1] - ry) if o else float("inf")
                checks.append({"what": f"robot found the {name}", "expected": "task succeeded, object within 2.5 m",
                               "observed": f"{outcome_by_task[i] if i < len(outcome_by_task) else 'not run'}, {dist:.2f} m",
                               "ok": dist <= 2.5 and i < len(outcome_by_task) and outcome_by_task[i] == "succeeded"})
        elif kind == "place":
            name = args.get("object") if isinstance(args.get("object"), str) and not _ref(args.get("object")) else held
            on = args.get("on")
            o = truth.obj(name) if name else None
            xy = _place_xy(d, on) if isinstance(on, str) else None
            ok = bool(o and xy and ((math.hypot(o[0] - xy[0], o[1] - xy[1]) < 0.8 and o[2] > 0.2) or _on_piece(d, on, o)))
            checks.append({"what": f"{name} on the {on}", "expected": "on it", "observed": None if o is None else [round(v, 2) for v in o], "ok": ok})
        elif kind == "give":
            name = args.get("object") if isinstance(args.get("object"), str) and not _ref(args.get("object")) else held
            to = args.get("to")
            holder = next((a.name for a in truth.b.agents.agents.values() if name is not None and a.holding == name), None)
            if to == "operator" or to is None:
                o = truth.obj(name) if name else None
                dist = math.hypot(o[0] - start[0], o[1] - start[1]) if o else float("inf")
                ok = holder is not None or (o is not None and dist < 1.2 and o[2] > 0.3)
                checks.append({"what": f"{name} handed to the operator", "expected": "taken by a person or held out at the operator",
                               "observed": holder or f"{dist:.2f} m from the operator", "ok": ok})
            else:
                who = to if isinstance(to, str) and not _ref(to) else None
                ok = holder is not None and (who is None or holder == who)
                checks.append({"what": f"{name} handed to {who or 'the person'}", "expected": who or "someone", "observed": holder, "ok": ok})
        elif kind == "count":
            before = len(snap.get("said", []))
            later = truth.said()[before:]  # the number is reported by a later say task
            said = " ".join(s for s in later if not s.startswith("I could not"))
            got = re.findall(r"\b(\d+)\b", said)
            truth_n = _true_count(truth, args)
            ok = bool(got) and truth_n is not None and int(got[-1]) == truth_n
            checks.append({"what": f"count of {args.get('category') or args.get('object') or args.get('what')}",
                           "expected": truth_n, "observed": int(got[-1]) if got else None, "ok": ok})
        elif kind == "guide":
            who = args.get("person") if isinstance(args.get("person"), str) and not _ref(args.get("person")) else None
            to = args.get("to")
            pos = truth.person(who) if who else None
            if pos is None and who is None:
                pos = min((truth.person(n) for n in truth.b.world.people), key=lambda p: math.hypot(p[0] - truth.robot()[0], p[1] - truth.robot()[1]))
            # a place: within 2 m of where one stands to use it (its approach pose, where the robot
            # stops; the person walks 1-1.2 m behind: 2.2 m from the coat rack itself, eval seed 437)
            spot = _approach_xy(d, to) or _place_xy(d, to)
            where_ok = pos is not None and (_room_of(d, *pos) == to if to in d["floorplan"]["rooms"]
                                            else (spot is not None and math.dist(pos, spot) < 2.0))
            seen = None if pos is None else (_room_of(d, *pos) if to in d["floorplan"]["rooms"] or spot is None
                                              else f"{math.dist(pos, spot):.2f} m from its approach pose")
            checks.append({"what": f"{who or 'the person'} at the {to}", "expected": to, "observed": seen, "ok": bool(where_ok)})
        elif kind == "follow":
            to = args.get("to")
            rx, ry = truth.robot()
            if to is not None and to not in d["floorplan"]["rooms"]:  # "follow them to the entrance": a place, not a room
                xy = _place_xy(d, to)
                dist = math.hypot(rx - xy[0], ry - xy[1]) if xy else float("inf")
                checks.append({"what": f"robot followed to the {to}", "expected": "<= 2.5 m", "observed": f"{dist:.2f} m",
                               "ok": dist <= 2.5})
            elif to is not None:
                checks.append({"what": f"robot followed to the {to}", "expected": to, "observed": _room_of(d, rx, ry),
                               "ok": _room_of(d, rx, ry) == to})
            else:  # "follow them": they walked on to a room of their choosing; the robot is with them there
                walker = next((a for a in truth.b.agents.agents.values() if a.walked_to), None)
                pos = truth.person(walker.name) if walker is not None else None
                dist = math.hypot(pos[0] - rx, pos[1] - ry) if pos is not None else float("inf")
                checks.append({"what": "robot followed the person", "expected": "within 2.5 m of them, in their room",
                               "observed": "nobody walked" if walker is None else f"{dist:.2f} m, {_room_of(d, rx, ry)} / {_room_of(d, *pos)}",
                               "ok": dist <= 2.5 and _room_of(d, rx, ry) == _room_of(d, *pos)})
        elif kind == "answer":
            asked = [q for a in truth.b.agents.agents.values() for q in a.said if q.endswith("?")]
            from skills.hri.knowledge import answer_question

            expected = answer_question(asked[-1]) if asked else None
            ok = expected is not None and expected in truth.said()
            checks.append({"what": "answered the question", "expected": expected, "observed": truth.said()[-1] if truth.said() else None, "ok": ok})
        elif kind == "ask":
            q = str(args.get("question", ""))
            if "name" in q:
                people = [n for n, a in truth.b.agents.agents.items() if a.said and a.said[-1].startswith("My name")]
                last_answer_name = people[-1] if people else None
            replied = any(a.said for a in truth.b.agents.agents.values())
            checks.append({"what": "a person answered the question", "expected": True, "observed": replied, "ok": replied})
        elif kind == "say":
            info = args.get("info")
            said = truth.said()
            if info == "$answer" and last_answer_name:
                ok = any(last_answer_name in s for s in said)
                checks.append({"what": "said the person's name", "expected": last_answer_name, "observed": said[-1] if said else None, "ok": ok})
            elif isinstance(info, str) and not _ref(info):
                from skills.hri.knowledge import talk_text

                exp = (talk_text(info) or info)
                ok = any(s.split()[:2] == exp.split()[:2] for s in said)
                checks.append({"what": f"said {info}", "expected": exp, "observed": said[-1] if said else None, "ok": ok})
        elif kind == "find_person" and args.get("count") != "all":
            name = args.get("name")
            rx, ry = snap.get("robot", truth.robot())
            near = [n for n in truth.b.world.people if (p := snap.get("people", {}).get(n)) and math.hypot(p[0] - rx, p[1] - ry) < 3.5]
            ok = (name in near) if name else bool(near)
            ok = ok and i < len(outcome_by_task) and outcome_by_task[i] == "succeeded"
            checks.append({"what": f"found {name or 'the person'}", "expected": name or "a person within 3.5 m",
                           "observed": f"{outcome_by_task[i] if i < len(outcome_by_task) else 'not run'}; near: {near}", "ok": ok})
        elif kind == "open_door":
            door = args.get("door") or f"{args.get('to')} door"
            try:
                angle = truth.b.oracle.door_angles(door)[0]
                ok = abs(math.degrees(angle)) > 45
                obs = f"{math.degrees(angle):.0f} deg"
            except Exception:  # noqa: BLE001 - not a hinged door of the world
                ok, obs = False, "no such door"
            checks.append({"what": f"{door} open", "expected": "> 45 deg", "observed": obs, "ok": ok})
        elif kind == "close_door":
            door = args.get("door") or f"{args.get('to')} door"
            try:
                angle = abs(math.degrees(truth.b.oracle.door_angles(door)[0]))
                ok, obs = angle < 5.0, f"{angle:.0f} deg"
            except Exception:  # noqa: BLE001 - not a hinged door of the world
                ok, obs = False, "no such door"
            checks.append({"what": f"{door} closed", "expected": "< 5 deg", "observed": obs, "ok": ok})
        elif kind in ("pour", "describe", "remember", "for_each"):
            ok = i < len(outcome_by_task) and outcome_by_task[i] == "succeeded"
            checks.append({"what": f"{kind} done", "expected": "succeeded", "observed": outcome_by_task[i] if i < len(outcome_by_task) else "not run", "ok": ok})
    return checks


def _wears(clothing: Any, color: Any, clothes: Any) -> bool:
    """Whether a person's clothing (the world's truth) is the colour and kind a command names
    ("wearing white shirts": colour white, a shirt; a t shirt is not a shirt)."""
    if color:
        want = "grey" if str(color) == "gray" else str(color)
        if getattr(clothing, "colour", None) != want:
            return False
    if clothes:
        word = " ".join(str(clothes).lower().replace("-", " ").split())
        word = word[:-1] if word.endswith("s") and word[:-1] in CLOTHES else word
        if CLOTHES.get(word, word) != getattr(clothing, "type", None):
            return False
    return True


def _true_count(truth: Truth, args: dict) -> int | None:
    d = truth.d
    where = args.get("where")
    if args.get("what") in ("persons", "people"):
        n = 0
        for name, pbp in truth.b.world.people.items():
            pos = truth.person(name)
            if pos is None or _room_of(d, *pos) != (where if where in d["floorplan"]["rooms"] else None) and where in d["floorplan"]["rooms"]:
                continue
            g = args.get("gesture")
            if g and GESTURES.get(g, g) != pbp.spec.gesture:
                continue
            gender = GENDER.get(str(args.get("gender")))
            if gender and pbp.spec.gender != gender:
                continue
            if args.get("pose") in ("sitting", "standing", "lying") and pbp.spec.posture != args["pose"]:
                continue  # "how many sitting persons": the posture the person has, not just anyone there
            if not _wears(pbp.spec.clothing, args.get("color"), args.get("clothes")):
                continue
            n += 1
        return n
    xy = _place_xy(d, where) if isinstance(where, str) else None
    cats = {c.get("plural"): c.get("plural") for c in d.get("categories", [])} | {c.get("singular"): c.get("plural") for c in d.get("categories", [])}
    want_cat = cats.get(args.get("category")) if args.get("category") else None
    n = 0
    for o in d.get("objects", []):
        if args.get("object") and o["name"] != args["object"]:
            continue
        if want_cat and o.get("category") != want_cat:
            continue
        p = truth.obj(o["name"])
        if p is None:
            continue
        if xy is not None and math.hypot(p[0] - xy[0], p[1] - xy[1]) < 0.9 and p[2] > 0.2:
            n += 1
    return n
