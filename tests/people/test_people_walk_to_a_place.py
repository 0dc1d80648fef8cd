"""A person told "I will follow you ... walk to the entrance" walks to that place, not to a room
picked at random (no physics: the agents' route planning on the apartment's floor plan)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from sim.people_agents import PeopleAgents, PersonAgent
from sim.worlds.loader import load_world


@pytest.fixture(scope="module")
def world():  # type: ignore[no-untyped-def]
    return load_world("apartment")


def _agents(world, at: tuple[float, float]) -> PeopleAgents:  # type: ignore[no-untyped-def]
    a = object.__new__(PeopleAgents)  # the route logic only: no simulator, the person at ``at``
    a.b = SimpleNamespace(spec=world, time=0.0, robot=SimpleNamespace(speech=SimpleNamespace(hear=lambda *_: None)))
    a.agents = {"Morgan": PersonAgent("Morgan", wants="cola", question="?")}
    a._rng = __import__("random").Random(0)
    a.operator = {}
    a.nearest = lambda: "Morgan"  # type: ignore[method-assign]
    a.position = lambda _n: (at[0], at[1], 0.0)  # type: ignore[method-assign]
    return a


@pytest.mark.parametrize(("said", "room", "place"), [
    ("Please walk to the entrance.", "hallway", "entrance"),     # a place: its room, and by it
    ("Please walk to the hallway.", "hallway", None),            # a room: its middle
])
def test_a_person_walks_to_the_place_or_room_said(world, said: str, room: str, place: str | None) -> None:  # type: ignore[no-untyped-def]
    a = _agents(world, (1.3, 3.0))  # in the office, by the desk
    a.hear(0.0, f"I will follow you, Morgan. {said}")
    m = a.agents["Morgan"]
    assert m.mode == "walking" and m.walked_to == room
    assert m.route[0] == (3.5, 2.5)  # through the office doorway
    end = m.route[-1]
    assert a.room_of(*end) == room
    if place is not None:
        f = next(f for f in world.geometry.furniture if f.name == place)
        ax, ay, _ = f.approach
        assert 0.7 < math.hypot(end[0] - ax, end[1] - ay) < 0.9  # beside its approach pose, which stays free


def test_the_operator_answers_what_the_referee_gave_them_only_by_the_start(world) -> None:  # type: ignore[no-untyped-def]
    heard: list[str] = []
    a = _agents(world, (8.0, 3.0))
    a.b.robot = SimpleNamespace(speech=SimpleNamespace(hear=lambda text, delay: heard.append(text)))
    a.operator = {"where is jamie": "Jamie is at the desk."}
    sx, sy, _ = world.geometry.robot_start
    a._robot_xy = lambda: (sx, sy)  # type: ignore[method-assign]
    a.hear(0.0, "Where is Jamie?")
    a._robot_xy = lambda: (8.5, 3.0)  # type: ignore[method-assign]  # in the bedroom, far from the operator
    a.hear(0.0, "Where is Jamie?")
    assert heard == ["Jamie is at the desk."]


def test_a_person_asked_to_wait_waits_and_goes_on_when_seen_again(world) -> None:  # type: ignore[no-untyped-def]
    """The follower lost them ("Please wait for me."): they stop, keep their route, and walk on
    when it says it sees them again; a person standing about is not set walking by either."""
    a = _agents(world, (1.3, 3.0))
    a.hear(0.0, "I will follow you, Morgan. Please walk to the hallway.")
    route = list(a.agents["Morgan"].route)
    a.hear(0.0, "I lost sight of Morgan. Please wait for me.")
    assert a.agents["Morgan"].mode == "waiting" and a.agents["Morgan"].route == route
    a.hear(0.0, "I see you again, Morgan. Please go on.")
    assert a.agents["Morgan"].mode == "walking"
    idle = _agents(world, (1.3, 3.0))
    idle.hear(0.0, "Please wait for me.")
    idle.hear(0.0, "Please go on.")
    assert idle.agents["Morgan"].mode == "idle"


@pytest.mark.parametrize("room", ["living room", "hallway", "kitchen", "office", "bedroom"])
def test_a_person_walking_into_a_room_stops_clear_of_the_furniture(world, room: str) -> None:  # type: ignore[no-untyped-def]
    """The living room's centre is the coffee table (eval seed 432: the follower could not get near)."""
    import numpy as np

    from sim.worlds.layout import footprint, point_polygon_distance

    x, y = _agents(world, (1.3, 3.0)).free_spot(room)
    r = world.geometry.floorplan.rooms[room]
    assert r.min[0] < x < r.max[0] and r.min[1] < y < r.max[1]
    assert all(point_polygon_distance(np.array([x, y]), footprint(f)) > 0.5 for f in world.geometry.furniture if f.size[2] >= 0.05)
