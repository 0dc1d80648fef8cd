"""World files: the default apartment's contents, located errors, seeded placement, the picture."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from engine.errors import SourceErrors
from sim.worlds import default_world_path, world_names
from sim.worlds.layout import footprint, point_polygon_distance
from sim.worlds.loader import ROBOT_RADIUS, load_world

LAB = (Path(__file__).resolve().parents[2] / "sim" / "worlds" / "lab.yaml")


def test_default_apartment_has_what_the_tasks_need() -> None:
    w = load_world("apartment")
    assert default_world_path() == w.path
    assert {"kitchen", "living room", "bedroom", "office", "hallway"} <= set(w.arena.rooms)
    assert len(w.arena.locations) >= 14
    assert len(w.objects) >= 25 and len({o.model.category for o in w.objects}) >= 6
    assert {o.name for o in w.objects} == {o.name for o in w.arena.objects}  # every object placed
    kinds = {f.kind for f in w.geometry.furniture}
    assert {"drawer_cabinet", "refrigerator", "bookshelf", "table", "counter", "couch", "bed", "sink", "trash_bin"} <= kinds
    assert len(w.doors) == 1 and w.doors[0].links[2].role == "lever"
    assert len(w.geometry.people) == 3
    assert {p.posture for p in w.geometry.people} == {"standing", "sitting", "lying"}
    assert all(d.width >= 0.9 for d in w.geometry.floorplan.doorways)


def test_arena_keys_stay_plain_for_the_language_loader() -> None:
    raw = yaml.safe_load(default_world_path().read_text())
    for loc in raw["locations"]:
        assert set(loc) <= {"name", "room", "placement", "category"}
    for obj in raw["objects"]:
        assert set(obj) <= {"name", "category"}


def test_every_location_has_a_free_approach_pose_facing_it() -> None:
    """Free for the loader's 0.25 m, and in the default world for either robot's footprint."""
    from robots import load_robot

    radius = max(ROBOT_RADIUS, *(load_robot(n).footprint_radius for n in ("hsr", "msr1")))
    w = load_world("apartment")
    by_name = {f.name: f for f in w.geometry.furniture}
    for loc in w.arena.locations:
        f = by_name[loc.name]
        x, y, yaw = w.approach(loc.name)
        assert w.room_of(x, y) == f.room
        for other in w.geometry.furniture:
            if other.kind != "doormat":
                assert point_polygon_distance(np.array([x, y]), footprint(other)) >= radius, (loc.name, other.name)
        cx, cy = footprint(f).mean(axis=0)
        assert abs((math.atan2(cy - y, cx - x) - yaw + math.pi) % (2 * math.pi) - math.pi) < math.radians(35)


def test_placement_jitter_is_seeded() -> None:
    a = [(o.name, o.x, o.y) for o in load_world("apartment", seed=4).objects]
    b = [(o.name, o.x, o.y) for o in load_world("apartment", seed=4).objects]
    c = [(o.name, o.x, o.y) for o in load_world("apartment", seed=5).objects]
    assert a == b and a != c


BROKEN = """\
rooms: [lab]
locations:
  - {name: work table, room: lab, placement: true}
  - {name: shelf, room: lab, placement: true}
names: [Robin]
objects:
  - {name: cola, category: drinks}
  - {name: apple, category: fruits}
categories:
  - {singular: drink, plural: drinks}
floorplan:
  rooms:
    lab: {min: [0, 0], max: [4, 4]}
  doorways:
    - {between: [lab, kitchen], center: [2.0, 1.0], width: 1.0}
furniture:
  - {name: work table, kind: table, room: lab, pose: [1.0, 2.0, 0], size: [0.6, 1.0, 0.72], approach: [1.2, 2.0, 180]}
  - {name: bench, kind: tabel, room: lab, pose: [3.0, 3.0, 0], size: [0.5, 0.5, 0.5]}
placements:
  - {object: cola, location: work tabel}
  - {object: colla, location: work table}
people:
  - {name: Robyn, room: lab, pose: [3.0, 1.0, 0], colour: red}
"""


def test_malformed_world_gives_located_errors(tmp_path: Path, golden) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text(BROKEN)
    with pytest.raises(SourceErrors) as exc:
        load_world(path)
    text = exc.value.render().replace(str(path), "broken.yaml")
    golden("sim/broken_world_schema.json", text.splitlines())
    assert "broken.yaml:18:25: kind: 'tabel' is not one of" in text  # the misspelt kind, at its value
    assert "did you mean 'table'?" in text
    # with the schema fixed, the cross-reference checks speak
    fixed = BROKEN.replace("kind: tabel", "kind: table").replace(", colour: red", "")
    path.write_text(fixed)
    with pytest.raises(SourceErrors) as exc:
        load_world(path)
    text = exc.value.render().replace(str(path), "broken.yaml")
    golden("sim/broken_world_references.json", text.splitlines())
    for needle in ("unknown room 'kitchen'", "is not on a wall line", "no piece in `furniture`", "unknown furniture 'work tabel'",
                   "unknown object 'colla'", "unknown name 'Robyn'", "a robot of radius 0.25 m collides", "never placed"):
        assert needle in text, needle


def test_an_object_starting_inside_a_body_is_an_error_naming_both(tmp_path: Path) -> None:
    from sim.world import check_world

    text = LAB.read_text().replace("{object: apple, location: work table, at: [0.0, 0.35]}",
                                   "{object: apple, pose: [1.0, 2.0, 0.70, 0]}")
    path = tmp_path / "inside.yaml"
    path.write_text(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "object: apple" in s)
    with pytest.raises(SourceErrors) as exc:
        check_world(load_world(path))
    msg = exc.value.render()
    assert f"inside.yaml:{line}:" in msg and "'apple' starts inside 'work table'" in msg
    # the backend refuses the world too, before anything moves
    from sim.backend import SimBackend

    with pytest.raises(SourceErrors, match="starts inside"):
        SimBackend("hsr", world=path, echo=None)


def test_world_show_draws_a_labelled_picture(tmp_path: Path) -> None:
    from engine.cli import main

    out = tmp_path / "lab.png"
    assert main(["world", "show", "lab", "--out", str(out)]) == 0
    img = cv2.imread(str(out))
    assert img is not None and img.shape[0] > 300 and img.shape[1] > 500
    # the work table's top (wood colour, BGR) is drawn at its place: 80 px per metre, 40 px margin
    from sim.worlds.topdown import MARGIN, PX

    u, v = int(MARGIN + (1.0 - 0.3 + 0.3 + 0.3 - 0.3) * PX), int(MARGIN + (4.3 - 1.75) * PX)
    b, g, r = img[v, u].tolist()
    assert r > g > b, (b, g, r)


def test_world_list_and_validate_cli(capsys) -> None:
    from engine.cli import main

    assert main(["world", "list"]) == 0
    listing = capsys.readouterr().out
    for name in world_names():
        assert name + ":" in listing
    assert main(["world", "validate", "apartment", "lab"]) == 0
    assert main(["world", "validate", "no-such-world"]) == 1


def test_apartment_objects_rest_where_they_were_placed() -> None:
    """Two simulated seconds after the start every object is within 2 cm of its placement:
    nothing starts in the air, inside a board, or on an edge it rolls off."""
    import pybullet as pb
    from pybullet_utils.bullet_client import BulletClient

    from sim.world import SimWorld, quiet_stdout

    world = load_world("apartment", seed=3)
    with quiet_stdout():
        pc = BulletClient(pb.DIRECT)
        sim = SimWorld.build(world, pc)
    try:
        start = {n: np.array(pc.getBasePositionAndOrientation(b)[0]) for n, b in sim.objects.items()}
        for i in range(480):
            if i % 12 == 0:
                sim.before_tick()
            pc.stepSimulation()
        for name, bid in sim.objects.items():
            assert np.linalg.norm(np.array(pc.getBasePositionAndOrientation(bid)[0]) - start[name]) < 0.02, name
    finally:
        sim.close()
        pc.disconnect()
