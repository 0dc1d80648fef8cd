"""Generated homes (``homebot world generate``): valid, reachable, no body inside another, deterministic.

The sweep covers 20 seeds over every room count (4-8) and both styles. Geometry only (schema,
layout checks, reachability on the rasterised grid, the PyBullet contact check); the robot drives
in a generated home in ``test_generate_drive.py``.
"""

from __future__ import annotations

import math

import pytest

from sim.worlds.generate import generate, generate_world
from sim.worlds.reach import RADII, check_reachable

SEEDS = [(seed, 4 + seed % 5, "house" if seed % 3 == 2 else "apartment") for seed in range(20)]


@pytest.fixture(scope="module")
def homes():
    return {s: generate(*s) for s in SEEDS}


@pytest.mark.parametrize("spec", SEEDS, ids=[f"{s}-{k}-{st}" for s, k, st in SEEDS])
def test_generated_home_is_valid_reachable_and_recognisable(homes, spec) -> None:
    from sim.world import check_world

    _, rooms, _ = spec
    text, world = homes[spec]
    check_world(world)  # raises SourceErrors if any object starts inside a body
    assert len(world.arena.rooms) == rooms
    assert set(world.arena.rooms) == set(world.geometry.floorplan.rooms)
    # every approach pose reachable from the start, doors open, for both robots
    reach = check_reachable(world)
    assert reach.ok, reach.unreachable
    assert set(reach.unreachable) == set(RADII)
    # at least one hinged door with a lever handle
    assert any(d.door is not None and d.door.lever for d in world.geometry.floorplan.doorways)
    kinds = {f.kind for f in world.geometry.furniture}
    assert {"bed", "counter", "sink", "refrigerator", "bookshelf", "drawer_cabinet", "table", "chair"} <= kinds
    # objects come from the library and sit on a location that holds their category
    default_of = {loc.name: loc.category for loc in world.arena.locations}
    cats = {o.name: o.category for o in world.arena.objects}
    for obj in world.objects:
        assert obj.name in world.library and world.library[obj.name].category == cats[obj.name]
        assert default_of[obj.on] == cats[obj.name], (obj.name, obj.on)
    # every bed's head is against a wall
    for f in world.geometry.furniture:
        if f.kind == "bed":
            r = world.geometry.floorplan.rooms[f.room]
            yaw = math.radians(f.pose[2])
            hx, hy = f.pose[0] - math.cos(yaw) * f.size[0] / 2, f.pose[1] - math.sin(yaw) * f.size[0] / 2
            assert min(abs(hx - r.min[0]), abs(hx - r.max[0]), abs(hy - r.min[1]), abs(hy - r.max[1])) < 0.1
    # people carry names, clothes and the perception descriptors
    assert world.geometry.people
    assert all(p.name in world.arena.names and p.clothing.type for p in world.geometry.people)
    assert text.startswith("# A generated home")


def test_vocabulary_varies_between_homes(homes) -> None:
    location_sets = {frozenset(loc.name for loc in w.arena.locations) for _, w in homes.values()}
    room_sets = {frozenset(w.arena.rooms) for _, w in homes.values()}
    name_sets = {frozenset(w.arena.names) for _, w in homes.values()}
    assert len(location_sets) >= 15 and len(room_sets) >= 8 and len(name_sets) >= 15


def test_same_seed_same_home_and_golden(golden) -> None:
    text = generate_world(123)
    assert generate_world(123) == text
    assert generate_world(124) != text
    golden("sim/generated_123.json", text.splitlines())


def test_world_name_generated_seed_resolves_to_a_cached_file(tmp_path, monkeypatch) -> None:
    from engine.errors import HomebotError
    from sim.worlds import world_path

    monkeypatch.setenv("HOME", str(tmp_path))
    path = world_path("generated:123")
    assert path.is_file() and path.read_text() == generate_world(123)
    with pytest.raises(HomebotError, match="not a whole number"):
        world_path("generated:abc")


def test_cli_generate_then_show(tmp_path, capsys) -> None:
    from engine.cli import main

    out = tmp_path / "h.yaml"
    assert main(["world", "generate", "--seed", "123", "--out", str(out)]) == 0
    assert out.read_text() == generate_world(123)
    assert main(["world", "show", str(out), "--out", str(tmp_path / "h.png")]) == 0
    assert (tmp_path / "h.png").stat().st_size > 10_000
    assert main(["world", "generate", "--seed", "1", "--out", str(tmp_path / "h.png")]) == 1
    assert "use a .yaml file name" in capsys.readouterr().err


def test_tour_legs_walk_the_doorway_graph_through_every_room(homes, tmp_path) -> None:
    """The generated tour (``sim.worlds.tour``): every room with a location visited, each leg in a
    room sharing a doorway with the last, the last leg to the operator; the mission validates."""
    from engine.dsl.mission import load
    from sim.worlds.tour import _doorway_graph, _located, tour_legs, tour_mission

    for spec in SEEDS[:8]:
        _, world = homes[spec]
        legs = tour_legs(world, 20)
        assert len(legs) == 20 and legs[-1] == "operator"
        room = {f.name: f.room for f in world.geometry.furniture}
        graph, located = _doorway_graph(world), _located(world)
        assert {room[n] for n in legs[:-1]} == set(located)
        here = world.room_of(*world.geometry.robot_start[:2])
        for n in legs[:-1]:
            assert room[n] in graph[here], (spec, here, n)
            here = room[n]
        assert tour_legs(world, 20) == legs  # deterministic
    path = tmp_path / "tour.yaml"
    path.write_text(tour_mission(homes[SEEDS[0]][1], 6))
    mf = load(path)
    seq = mf.mission.states["legs"].sequence
    assert [c.params["to"] for c in seq if c.skill == "navigate"][-1] == "operator"
    assert mf.mission.initial.startswith("open_door_")
