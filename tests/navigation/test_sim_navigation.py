"""Navigation in the default simulated world (PyBullet backend ``sim``), localisation on.

One module-scoped map is built by driving the robot's lidar through the apartment (frontier
exploration), then the robot navigates between seeded pairs of locations in different rooms.
Checked against the simulator's ground truth: the arrival pose (within 5 cm and 5 degrees), no
contact of the robot's body with anything (PyBullet contact points), the localisation error
along the way, and with the walking person: no contact and no stop longer than 2 s.

The bedroom door is closed in the default world (it has a latch and a lever), so bedroom
locations are unreachable for the base alone and left out of the pairs.

The 50-pair acceptance run takes about three minutes on two cores; set ``HOMEBOT_NAV_PAIRS=8``
for a quick local run (the pass rule scales: at most one miss in fifty).
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from engine.registry import backend_factory

pytest.importorskip("pybullet")

from skills.navigation.explore import explore  # noqa: E402
from skills.navigation.limits import BaseLimits  # noqa: E402
from skills.navigation.mapio import load_map, save_map  # noqa: E402
from skills.navigation.navigator import Navigator  # noqa: E402
from skills.navigation.planner import NavPlanner  # noqa: E402
from skills.navigation.world_data import places  # noqa: E402

PAIRS = int(os.environ.get("HOMEBOT_NAV_PAIRS", "50"))
DT = 0.1


@pytest.fixture(scope="module")
def sim_map(tmp_path_factory):
    backend = backend_factory("sim")(robot="hsr", world="apartment", seed=0)
    try:
        rep = explore(backend.robot, backend.step, BaseLimits.for_robot("hsr"))
        world = backend.world_path
    finally:
        backend.close()
    path = save_map(rep.grid, tmp_path_factory.mktemp("maps") / "apartment.yaml")
    return path, rep, world


@pytest.fixture(scope="module")
def sim(sim_map):
    backend = backend_factory("sim")(robot="hsr", world="apartment", seed=1)
    yield backend
    backend.close()


def _contacts(backend) -> list[str]:
    body = backend.robot.body
    return sorted({backend.world.names.get(c[2], str(c[2])) for c in backend.pc.getContactPoints(bodyA=body) if c[2] != body})


def _drive(backend, nav: Navigator, goal) -> tuple[str, list[str], float]:
    out = nav.start(goal, backend.time)
    touched: set[str] = set()
    t0 = backend.time
    while out == "running":
        backend.step(DT)
        touched.update(_contacts(backend))
        out = nav.tick(backend.time)
    return out, sorted(touched), backend.time - t0


def test_built_map_matches_the_world(sim_map):
    """The explored map has the walls where the floorplan has them and free space at every
    reachable approach pose (ground truth from the world file, not used to build the map)."""
    path, rep, world = sim_map
    g = load_map(path)
    assert rep.reason == "no reachable frontier left"
    P = places(world)
    planner = NavPlanner(g, 0.235)
    for name, (x, y, _yaw) in P.approaches.items():
        if P.room_of.get(name) == "bedroom":
            continue
        g.check_point(x, y, what=name, free=planner.costmap.traversable)
    # interior walls (thickness 0.1 m): office|kitchen at y = 4.5, office|hallway at x = 3.5
    for x, y in [(1.0, 4.5), (2.5, 4.5), (3.5, 1.2), (3.5, 3.8), (5.5, 1.0)]:
        r, c = g.world_to_cell(x, y)
        assert (g.data[r - 1 : r + 2, c - 1 : c + 2] == 100).any(), (x, y)
    # doorways are open
    for x, y in [(3.5, 2.5), (4.5, 4.5), (3.5, 6.5)]:
        r, c = g.world_to_cell(x, y)
        assert g.data[r, c] == 0, (x, y)


def test_navigate_between_rooms_with_localisation(sim, sim_map):
    path, _, world = sim_map
    grid = load_map(path)
    lim = BaseLimits.for_robot("hsr")
    planner = NavPlanner(grid, lim.radius + 0.02, lim.max_linear_speed, lim.max_linear_acceleration)
    P = places(world)
    names = [n for n in sorted(P.approaches) if P.room_of.get(n) != "bedroom"]
    rng = np.random.default_rng(6)
    room = "hallway"
    good, loc, report = 0, [], []
    for k in range(PAIRS):
        choices = [n for n in names if P.room_of[n] != room]
        target = choices[int(rng.integers(len(choices)))]
        goal = P.approach(target)
        nav = Navigator(sim.robot, grid, lim, record_truth=True, seed=k, planner=planner)
        out, touched, _ = _drive(sim, nav, goal)
        t = sim.robot.base.pose
        err = math.hypot(t.x - goal[0], t.y - goal[1])
        yerr = abs(math.degrees((t.yaw - goal[2] + math.pi) % (2 * math.pi) - math.pi))
        ok = out == "succeeded" and err <= 0.05 and yerr <= 5.0 and not touched
        good += ok
        loc.extend(nav.stats.loc_errors)
        report.append((target, out, round(err, 3), round(yerr, 1), touched))
        room = P.room_of[target]
        assert not touched, report[-1]
    errs = [r[2] for r in report]
    print(f"\nnavigate: {good}/{PAIRS} pairs within 5 cm and 5 deg, arrival error mean {np.mean(errs):.3f} m "
          f"max {max(errs):.3f} m, localisation error mean {np.mean(loc):.3f} m")
    assert good >= PAIRS - PAIRS // 50, report
    assert float(np.mean(loc)) < 0.05


def test_person_walking_across(sim, sim_map):
    """Alex walks back and forth across the living room; the robot crosses his line to the
    bookshelf and back: no contact with him (or anything), no stop longer than 2 s."""
    path, _, world = sim_map
    grid = load_map(path)
    lim = BaseLimits.for_robot("hsr")
    P = places(world)
    for target in ("bookshelf", "kitchen table", "side table"):
        nav = Navigator(sim.robot, grid, lim, record_truth=True)
        out, touched, _ = _drive(sim, nav, P.approach(target))
        assert out == "succeeded" and not touched, (target, out, touched, nav.stats.message)
        assert nav.stats.longest_stop <= 2.0


def test_skills_through_the_runner(sim, sim_map):
    from engine.clock import SimClock
    from engine.node import SkillNode
    from engine.runner import Runner

    path, _, _ = sim_map

    def run(skill: str, params: dict, ticks: int = 3000):
        r = Runner(SkillNode(skill, dict(params, map=str(path))), backend=sim, clock=SimClock(DT))
        for _ in range(ticks):
            s = r.step()
            if s != "running":
                return s, r
        return s, r

    s, r = run("go_to_room", {"room": "kitchen"})
    assert s == "succeeded"
    p = sim.robot.base.pose
    assert 0.0 < p.x < 3.5 and 4.5 < p.y < 9.0
    s, r = run("navigate", {"to": "kitchen tabel"})
    assert s == "failed"
    s, r = run("navigate", {"pose": [1.5, 6.2, 0]})  # inside the kitchen table
    assert s == "goal_occupied"
    # no map given: the map shipped for the default world (built by `homebot map build`)
    r = Runner(SkillNode("navigate", {"to": "hallway cabinet"}), backend=sim, clock=SimClock(DT))
    for _ in range(3000):
        if (s := r.step()) != "running":
            break
    assert s == "succeeded"
    # halting mid-way stops the base
    r = Runner(SkillNode("navigate", {"to": "coat rack", "map": str(path)}), backend=sim, clock=SimClock(DT))
    for _ in range(30):
        r.step()
    assert sim.robot.base.is_moving()
    r.root.halt()
    for _ in range(10):
        sim.step(DT)
    assert not sim.robot.base.is_moving()


def test_a_spoken_command_drives_the_robot_through_the_task_queue(sim, sim_map):
    """Sentence -> tasks -> missions/tasks/navigate.yaml -> navigate skill -> the base moves.

    "Go to the kitchen" names a room, so the robot must end inside the kitchen's rectangle;
    then "operator" is the instruction point (the world's robot_start), which it must reach
    within 5 cm."""
    from engine.clock import SimClock
    from engine.dsl import task_factory
    from engine.language import front_end
    from engine.runner import Runner
    from engine.task_queue import TaskQueue
    from engine.tasks import Task

    _, _, world = sim_map
    tasks = front_end().tasks_for("Go to the kitchen")
    assert [(t.kind, t.args) for t in tasks] == [("navigate", {"to": "kitchen"})]

    def run(queue_tasks):
        r = Runner(TaskQueue(task_factory(), queue_tasks), backend=sim, clock=SimClock(DT))
        for _ in range(4000):
            if (s := r.step()) != "running":
                return s
        return s

    assert run(tasks) == "succeeded"
    x0, y0, x1, y1 = places(world).room("kitchen")
    p = sim.robot.base.pose
    assert x0 < p.x < x1 and y0 < p.y < y1, (p, (x0, y0, x1, y1))
    assert run([Task(kind="navigate", args={"to": "operator"})]) == "succeeded"
    sx, sy, _ = places(world).start
    p = sim.robot.base.pose
    assert math.hypot(p.x - sx, p.y - sy) <= 0.05
    assert run([Task(kind="navigate", args={"to": "kichen"})]) == "failed"  # unknown place: a clean failure
