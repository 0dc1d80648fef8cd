"""Seeded manipulation scenes for ``benchmarks/manipulation.py`` and ``tests/manipulation``.

One small room per episode, written as an ordinary world file: a table (or a low table, or the
floor) whose height, pose and place the seed draws, one object of the kinds the motion is for at
a seeded spot and yaw on it, the robot standing about a metre away facing it with seeded error.
Doors, drawers and the refrigerator use the ``lab`` world with the robot's start drawn the same
way. Nothing here runs a robot: it only writes worlds and says what to expect.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from sim.worlds import world_path
from sim.worlds.loader import load_library

LIBRARY = Path(world_path("lab")).parent / "objects" / "library.yaml"

OBJECTS = {
    "high_horizontal": ["cola", "water", "iced tea", "soap", "candle", "orange juice", "milk"],
    "high_vertical": ["fork", "spoon", "knife", "chocolate bar"],
    "medium_straight": ["cola", "water", "candle", "orange juice", "soap"],
    "low_horizontal": ["cola", "candle", "soap", "iced tea"],
    "low_vertical": ["apple", "orange", "sponge", "lemon", "cola"],
    "suction": ["postcard"],
    "place": ["cola", "candle", "soap", "orange juice"],
}
TABLE_HEIGHT = {  # (HSR, MSR-1) ranges of the support's height per motion, metres
    "high_horizontal": ((0.70, 0.80), (0.70, 0.80)),
    "high_vertical": ((0.70, 0.80), (0.70, 0.80)),
    "medium_straight": ((0.40, 0.55), (0.50, 0.58)),
    "low_horizontal": ((0.12, 0.22), (0.30, 0.40)),
    "low_vertical": ((0.0, 0.0), (0.25, 0.35)),
    "suction": ((0.70, 0.80), (0.70, 0.80)),
    "place": ((0.70, 0.80), (0.70, 0.80)),
}


@dataclass
class Scene:
    path: Path
    object: str
    table: str | None
    height: float
    motion: str
    place_table: str | None = None


def _library() -> dict:
    lib, _ = load_library(LIBRARY)
    return lib


def scene(motion: str, robot: str, seed: int, out_dir: Path | None = None) -> Scene:
    """Write the world of episode ``seed`` of ``motion`` for ``robot`` and say what it holds."""
    rng = np.random.default_rng([seed, sum(map(ord, motion)), sum(map(ord, robot))])
    lib = _library()
    name = str(rng.choice(OBJECTS[motion]))
    model = lib[name]
    lo, hi = TABLE_HEIGHT[motion][0 if robot == "hsr" else 1]
    h = float(rng.uniform(lo, hi))
    yaw = float(rng.uniform(-180, 180))
    tx, ty = 2.5 + rng.uniform(-0.2, 0.2), 2.5 + rng.uniform(-0.2, 0.2)
    fwd = np.array([math.cos(math.radians(yaw)), math.sin(math.radians(yaw))])
    left = np.array([-fwd[1], fwd[0]])
    depth, width = 0.6, 1.0
    objects = [{"name": name, "category": model.category}]
    furniture = []
    placements = []
    on_floor = h < 0.05
    if not on_floor:
        ap = np.array([tx, ty]) + (depth / 2 + 0.6) * fwd
        furniture.append({"name": "table", "kind": "table", "room": "room", "pose": [round(tx, 3), round(ty, 3), round(yaw, 1)],
                          "size": [depth, width, round(h, 3)],
                          "approach": [round(float(ap[0]), 3), round(float(ap[1]), 3), round(yaw + 180.0, 1)]})
        at = [float(rng.uniform(0.08, 0.2)), float(rng.uniform(-0.3, 0.3))]
        # the whole object on the top, whatever its yaw (a 20 cm knife near the edge did not fit)
        r = float(max(model.size[0], model.size[1])) / 2 + 0.015
        at = [min(at[0], depth / 2 - r), max(-(width / 2 - r), min(width / 2 - r, at[1]))]
        placements.append({"object": name, "location": "table", "at": [round(v, 3) for v in at], "jitter": 0.0})
        spot = np.array([tx, ty]) + at[0] * fwd + at[1] * left
        front = np.array([tx, ty]) + (depth / 2) * fwd
    else:
        spot = np.array([tx, ty])
        placements.append({"object": name, "pose": [round(tx, 3), round(ty, 3), 0.0, round(float(rng.uniform(-180, 180)), 1)]})
        front = spot
    place_table = None
    if motion == "place":
        # a second table beside the first, to put the object on
        p2 = np.array([tx, ty]) + 1.3 * left
        a2 = p2 + 0.85 * fwd
        furniture.append({"name": "shelf table", "kind": "table", "room": "room", "pose": [round(float(p2[0]), 3), round(float(p2[1]), 3), round(yaw, 1)],
                          "size": [0.5, 0.8, round(float(rng.uniform(0.70, 0.80)), 3)],
                          "approach": [round(float(a2[0]), 3), round(float(a2[1]), 3), round(yaw + 180.0, 1)]})
        place_table = "shelf table"
    # the robot about 0.55-0.75 m from the table front, facing it give or take 15 degrees
    stand = front + float(rng.uniform(0.55, 0.75)) * fwd + float(rng.uniform(-0.1, 0.1)) * left
    facing = math.degrees(math.atan2(-fwd[1], -fwd[0])) + float(rng.uniform(-15, 15))
    doc = {
        "rooms": ["room"],
        "locations": [{"name": f["name"], "room": "room", "placement": True} for f in furniture],
        "names": ["Robin"],
        "categories": sorted({(o["category"]) for o in objects}) and [{"singular": c, "plural": c} for c in sorted({o["category"] for o in objects})],
        "objects": objects,
        "robot_start": [round(float(stand[0]), 3), round(float(stand[1]), 3), round(facing, 1)],
        "floorplan": {"wall_height": 2.2, "wall_thickness": 0.1, "rooms": {"room": {"min": [0.0, 0.0], "max": [5.0, 5.0]}}, "doorways": []},
        "furniture": furniture,
        "placements": placements,
        "people": [],
    }
    if not furniture:  # a world needs one location: a mat in the corner
        furniture.append({"name": "mat", "kind": "doormat", "room": "room", "pose": [0.5, 0.5, 0.0], "size": [0.4, 0.4, 0.01],
                          "approach": [1.2, 0.5, 180.0]})
        doc["locations"] = [{"name": "mat", "room": "room", "placement": False}]
    out = Path(out_dir) if out_dir else Path(tempfile.mkdtemp(prefix="homebot-manip-"))
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{motion}_{robot}_{seed}.yaml"
    doc["object_library"] = str(LIBRARY)
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return Scene(path, name, None if on_floor else "table", 0.0 if on_floor else h, motion, place_table)


# -- the depth-only perception stand-in --------------------------------------------------------

def look(b, point):  # type: ignore[no-untyped-def]
    """Aim the camera at ``point`` and capture (head; the MSR-1's wrist camera through its arm)."""
    from types import SimpleNamespace

    r = b.robot
    if r.has("head"):
        h = r.head.look_at([float(v) for v in point])
    else:
        from skills.manipulation.body import Body
        from skills.manipulation.sensing import wrist_view

        # no head: turn the base to face the spot first (the wrist camera's reach is narrow)
        pose = r.base.pose
        turn = math.remainder(math.atan2(point[1] - pose.y, point[0] - pose.x) - pose.yaw, 2 * math.pi)
        if abs(turn) > 0.05:
            h = r.base.go_rel(0.0, 0.0, turn)
            for _ in range(200):
                if h.done:
                    break
                b.step(0.05)
        h = r.arm.move_to_neutral()
        while not h.done:
            b.step(0.05)
        body = Body(SimpleNamespace(ctx=SimpleNamespace(robot=r)))
        T = wrist_view(body, point)
        if T is not None:  # else: look from neutral (the camera's default view ahead)
            h = r.arm.move_to_joint_positions(dict(zip(body.names, map(float, body.solve(T)[1:]))))
    for _ in range(200):
        if h.done:
            break
        b.step(0.05)
    for _ in range(4):
        b.step(0.05)
    return r.camera.capture()


def expected_spot(b, name: str) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Where the world file put ``name`` (its middle): the spot to look at, not its true pose."""
    o = next(p for p in b.spec.objects if p.name == name)
    return np.array([o.x, o.y, o.z + o.model.size[2] / 2])


def perceive(b, name: str, hint=None):  # type: ignore[no-untyped-def]
    """(ObjectPose, Surface) of ``name`` measured from depth around its expected spot, or None."""
    from skills.manipulation.sensing import measure_object

    hint = expected_spot(b, name) if hint is None else np.asarray(hint, float)
    img = look(b, hint)
    if img is None:
        return None
    return measure_object(img, hint, viewer=np.asarray(img.pose, float)[:3, 3], label=name)


def perceive_pipeline(b, name: str):  # type: ignore[no-untyped-def]
    """(ObjectPose, Surface, source): the object as the perception pipeline's ``detect_objects``
    locates it (default detector, per-object cloud, centroid + PCA pose) in one look at its
    expected spot, the surface's edge from the depth stand-in; where the pipeline gives no pose
    of that label (thin things: forks, postcards; nothing detected in the MSR-1's wrist view),
    the depth stand-in's measurement, and ``source`` says which."""
    from skills.perception.scene import scene_for

    hint = expected_spot(b, name)
    seen = perceive(b, name, hint)  # looks at the spot (the camera stays there)
    sc = scene_for(b.robot, b.world_path)
    frame = sc.perceive(b.robot, sc.detector("default"))
    mine = [o for o in frame.objects if o.label == name]
    if not mine:
        return (seen[0], seen[1], "depth") if seen is not None else None
    o = min(mine, key=lambda o: float(np.hypot(o.position[0] - hint[0], o.position[1] - hint[1])))
    surf = seen[1] if seen is not None else None
    return o, surf, "pipeline"


# -- hand-over scenes ----------------------------------------------------------------------------

HAND_OBJECTS = ["apple", "orange", "cola", "soap", "candle", "lemon"]
"""What people hand to the robot and take from it (one hand, 5-10 cm across, 0.1 kg or more:
take_from_person knows an arrival by its weight, 0.5 N by default; a 30 g sponge is below it)."""


@dataclass
class HandScene:
    path: Path
    object: str
    person: str
    stance: tuple[float, float, float]
    """Where the person stands (x, y, yaw): for the simulated hand and the judge only; the robot
    finds the person with its camera (``skills.manipulation.person_view``)."""


def hand_scene(kind: str, robot: str, seed: int, out_dir: Path | None = None) -> HandScene:
    """One room with a person standing at a seeded spot and facing, give or take 30 degrees, a
    robot that starts 1.3-2.2 m away facing them give or take 20 degrees; the object (seeded)
    on a small table beside the person (the person picks it up to hand it over; for ``hand_over``
    it is put in the robot's hand before the run)."""
    rng = np.random.default_rng([seed, sum(map(ord, kind)), sum(map(ord, robot))])
    lib = _library()
    name = str(rng.choice(HAND_OBJECTS))
    px, py = 3.0 + float(rng.uniform(-0.4, 0.4)), 3.0 + float(rng.uniform(-0.4, 0.4))
    bearing = float(rng.uniform(-math.pi, math.pi))  # from the person to the robot
    dist = float(rng.uniform(1.3, 2.2))
    rx, ry = px + dist * math.cos(bearing), py + dist * math.sin(bearing)
    # keep the robot inside the room (0.5 m off the walls): pull it toward the person if needed
    rx, ry = min(max(rx, 0.6), 5.4), min(max(ry, 0.6), 5.4)
    face_robot = math.degrees(math.atan2(ry - py, rx - px))
    pyaw = face_robot + float(rng.uniform(-30, 30))
    ryaw = math.degrees(math.atan2(py - ry, px - rx)) + float(rng.uniform(-20, 20))
    side = np.array([math.cos(math.radians(pyaw + 90)), math.sin(math.radians(pyaw + 90))]) * 0.6
    tx, ty = px + float(side[0]), py + float(side[1])
    doc = {
        "rooms": ["room"],
        "locations": [{"name": "side table", "room": "room", "placement": True}],
        "names": ["Robin"],
        "categories": [{"singular": c, "plural": c} for c in sorted({lib[name].category})],
        "objects": [{"name": name, "category": lib[name].category}],
        "robot_start": [round(rx, 3), round(ry, 3), round(ryaw, 1)],
        "floorplan": {"wall_height": 2.2, "wall_thickness": 0.1, "rooms": {"room": {"min": [0.0, 0.0], "max": [6.0, 6.0]}}, "doorways": []},
        "furniture": [{"name": "side table", "kind": "table", "room": "room", "pose": [round(tx, 3), round(ty, 3), round(pyaw, 1)],
                       "size": [0.4, 0.4, 0.6], "approach": [round(tx + 0.8 * math.cos(math.radians(pyaw)), 3),
                                                             round(ty + 0.8 * math.sin(math.radians(pyaw)), 3), round(pyaw + 180.0, 1)]}],
        "placements": [{"object": name, "location": "side table", "at": [0.0, 0.0], "jitter": 0.0}],
        "people": [{"name": "Robin", "room": "room", "pose": [round(px, 3), round(py, 3), round(pyaw, 1)]}],
        "object_library": str(LIBRARY),
    }
    out = Path(out_dir) if out_dir else Path(tempfile.mkdtemp(prefix="homebot-hand-"))
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{kind}_{robot}_{seed}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return HandScene(path, name, "Robin", (round(px, 3), round(py, 3), math.radians(round(pyaw, 1))))
