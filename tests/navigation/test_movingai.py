"""The planners on the MovingAI benchmark (Sturtevant 2012): exact lengths and valid paths."""

from __future__ import annotations

import json
import subprocess
import sys
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from skills.navigation.astar import GridAStar, path_cost
from skills.navigation.hierarchical import HierarchicalPlanner
from skills.navigation.movingai import load_map, load_scen, spread

MAPS = ("8room_000", "16room_000", "32room_000", "den312d", "lak303d", "arena")


@cache
def _setup(folder: str, name: str):
    d = Path(folder) / "benchmarks" / "movingai"
    free = load_map(d / f"{name}.map")
    scen = load_scen(d / f"{name}.map.scen")
    return free, scen, GridAStar(free), HierarchicalPlanner(free)


def _check_path(cells, free, start, goal):
    assert tuple(cells[0]) == start and tuple(cells[-1]) == goal
    length, ok = path_cost(cells, free)
    assert ok, "path leaves free space, jumps or cuts a corner"
    return length


@pytest.mark.parametrize("name", MAPS)
def test_exact_cost_equals_optimal(shared_dir, name):
    free, scen, exact, _ = _setup(str(shared_dir), name)
    for s in spread(scen, 25):
        start, goal = (s.start[1], s.start[0]), (s.goal[1], s.goal[0])
        res = exact.plan(start, goal)
        assert res is not None
        length = _check_path(res.cells, free, start, goal)
        assert abs(res.cost - s.optimal) <= 1e-3, (s, res.cost)
        assert abs(length - s.optimal) <= 1e-3


@pytest.mark.parametrize("name", MAPS)
def test_hierarchical_within_two_percent(shared_dir, name):
    free, scen, _, hpa = _setup(str(shared_dir), name)
    ratios = []
    for s in spread(scen, 25):
        start, goal = (s.start[1], s.start[0]), (s.goal[1], s.goal[0])
        res = hpa.plan(start, goal)
        assert res is not None
        length = _check_path(res.cells, free, start, goal)
        assert length >= s.optimal - 1e-3  # never shorter than optimal: the checker would be wrong
        ratios.append(length / s.optimal if s.optimal else 1.0)
    assert np.mean(ratios) <= 1.02, ratios


def test_hierarchical_off_grid_clusters(shared_dir):
    """Clusters that do not line up with the rooms' walls still stay within 2 % on average."""
    free, scen, _, _ = _setup(str(shared_dir), "16room_000")
    hpa = HierarchicalPlanner(free, cluster=30)
    ratios = []
    for s in spread(scen, 20):
        start, goal = (s.start[1], s.start[0]), (s.goal[1], s.goal[0])
        res = hpa.plan(start, goal)
        ratios.append(_check_path(res.cells, free, start, goal) / max(s.optimal, 1e-9) if s.optimal else 1.0)
    assert np.mean(ratios) <= 1.02


def test_no_path_between_components():
    free = np.ones((10, 10), dtype=bool)
    free[:, 5] = False
    assert GridAStar(free).plan((0, 0), (0, 9)) is None
    assert HierarchicalPlanner(free, cluster=4).plan((0, 0), (0, 9)) is None
    # diagonal squeeze between two blocked cells is a corner cut, so it is not a passage
    g = np.ones((3, 3), dtype=bool)
    g[0, 1] = g[1, 0] = False
    g[1, 2] = g[2, 1] = False
    assert GridAStar(g, landmarks=0).plan((0, 0), (1, 1)) is None


def test_penalty_keeps_exact_cost_for_that_cost():
    """With a clearance penalty the search is still exact for the penalised cost (vs scipy)."""
    from scipy.sparse.csgraph import dijkstra

    rng = np.random.default_rng(3)
    free = rng.random((30, 30)) > 0.25
    free[0, 0] = free[29, 29] = True
    pen = rng.random((30, 30)) * 3
    a = GridAStar(free, penalty=pen, landmarks=4)
    graph = a.graph().tocoo()
    pen_flat = np.pad(1 + pen, 1).ravel()
    from scipy.sparse import csr_matrix

    g = csr_matrix((graph.data * pen_flat[graph.col], (graph.row, graph.col)), shape=graph.shape)
    d = dijkstra(g, indices=a.flat(0, 0))[a.flat(29, 29)]
    res = a.plan((0, 0), (29, 29))
    if np.isfinite(d):
        assert res is not None and abs(res.cost - d) < 1e-9
    else:
        assert res is None


def test_cli_jsonl(shared_dir, golden):
    d = shared_dir / "benchmarks" / "movingai"
    out = subprocess.run([sys.executable, "-m", "engine", "nav", "movingai", str(d / "arena.map"), str(d / "arena.map.scen"),
                          "--exact", "--limit", "6", "--spread", "--jsonl"], capture_output=True, text=True, check=True).stdout
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == 6
    for r in rows:
        assert set(r) == {"id", "start", "goal", "optimal", "cost", "ms", "path"}
        assert abs(r["cost"] - r["optimal"]) <= 1e-3
        assert r["path"][0] == r["start"] and r["path"][-1] == r["goal"]
        del r["ms"]
    golden("navigation/movingai_arena_exact.jsonl", rows)


def test_cli_bad_scen_is_located(tmp_path, shared_dir):
    bad = tmp_path / "bad.scen"
    bad.write_text("version 1\n1\tx\t49\t49\t1\t1\n")
    d = shared_dir / "benchmarks" / "movingai"
    p = subprocess.run([sys.executable, "-m", "engine", "nav", "movingai", str(d / "arena.map"), str(bad)],
                       capture_output=True, text=True)
    assert p.returncode == 1
    assert f"{bad}:2:1: expected 9 fields" in p.stderr and "Traceback" not in p.stderr
