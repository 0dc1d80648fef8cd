"""Occupancy grid, ROS map_server round trip, frames, costmap, planner errors and smoothing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from engine.errors import SourceErrors
from skills.navigation.grid import GoalError, OccupancyGrid
from skills.navigation.mapio import load_map, save_map
from skills.navigation.planner import NavPlanner
from skills.navigation.smoothing import segment_clear, supercover


def _room(h: int = 120, w: int = 200) -> OccupancyGrid:
    d = np.zeros((h, w), np.int8)
    d[0, :] = d[-1, :] = d[:, 0] = d[:, -1] = 100
    d[:, 100] = 100
    d[50:70, 100] = 0  # a 1 m doorway
    d[20:40, 30:50] = 100  # a table
    d[100:, 150:] = -1  # unexplored corner
    return OccupancyGrid(d, 0.05, (-2.0, -1.0, 0.0))


def test_round_trip(tmp_path):
    g = _room()
    path = save_map(g, tmp_path / "maps" / "home.yaml")
    back = load_map(path)
    assert np.array_equal(back.data, g.data)
    assert back.resolution == g.resolution and back.origin == g.origin
    # image row 0 is the top of the map, as map_server expects
    import cv2

    img = cv2.imread(str(tmp_path / "maps" / "home.pgm"), cv2.IMREAD_UNCHANGED)
    assert img.shape == g.shape and img[-1, 0] == 0 and img[0, 50] == 0 and img[5, 180] == 205 and img[60, 60] == 254


def test_load_ros_scale_negate(tmp_path):
    import cv2

    img = np.array([[0, 128, 255]], dtype=np.uint8)
    cv2.imwrite(str(tmp_path / "m.pgm"), img)
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
    g = load_map(tmp_path / "m.yaml")
    assert g.data.tolist() == [[0, -1, 100]]  # negate: black is free


def test_yaml_errors_are_located(tmp_path):
    (tmp_path / "bad.yaml").write_text("image: missing.pgm\nresolution: -1\norigin: [0, 0]\nmode: fancy\ncolour: red\n")
    with pytest.raises(SourceErrors) as ei:
        load_map(tmp_path / "bad.yaml")
    text = ei.value.render()
    f = str(tmp_path / "bad.yaml")
    for expect in (f"{f}:1:8: cannot read image", f"{f}:2:13: resolution must be", f"{f}:3:9: origin must be [x, y, yaw]",
                   f"{f}:4:7: unknown mode 'fancy'", f"{f}:5:1: unknown key 'colour'"):
        assert expect in text, text


@settings(max_examples=200, deadline=None)
@given(st.floats(-2.0, 7.99), st.floats(-1.0, 4.99), st.floats(-math.pi, math.pi))
def test_world_cell_round_trip(x, y, yaw):
    g = OccupancyGrid(np.zeros((100, 200), np.int8), 0.05, (-2.0, -1.0, yaw))
    r, c = g.world_to_cell(x, y)
    cx, cy = g.cell_to_world(r, c)
    # the cell centre is within half a cell diagonal of the point, and maps back to the same cell
    assert math.hypot(cx - x, cy - y) <= 0.05 * math.sqrt(0.5) + 1e-9
    assert g.world_to_cell(cx, cy) == (r, c)


def test_goal_errors():
    p = NavPlanner(_room(), radius=0.2)
    with pytest.raises(GoalError, match=r"goal \(20.00, 0.00\) is outside the map") as ei:
        p.plan((-1.5, 3.5), (20.0, 0.0))
    assert "the map covers x -2.00..8.00 m" in ei.value.hint
    with pytest.raises(GoalError, match="inside an obstacle") as ei:
        p.plan((-1.5, 3.5), (-0.5, 0.5))  # the table
    assert "nearest reachable free point" in ei.value.hint
    with pytest.raises(GoalError, match="too close to an obstacle"):
        p.plan((-1.5, 3.5), (-1.95, 2.0))  # free, but the body would touch the wall
    with pytest.raises(GoalError, match="unexplored"):
        p.plan((-1.5, 3.5), (7.0, 4.5))


def test_no_path_through_narrow_door():
    g = _room()
    g.data[50:70, 100] = 100
    g.data[58:62, 100] = 0  # 20 cm gap: the robot (r = 0.2) cannot pass
    with pytest.raises(GoalError, match="no path") as ei:
        NavPlanner(g, radius=0.2).plan((-1.5, 3.5), (5.0, 1.0))
    assert ei.value.reference == "nav-no-path"


@pytest.mark.parametrize("mode", ["visibility", "exact"])
def test_plan_is_collision_free_and_straight(mode):
    p = NavPlanner(_room(), radius=0.2, v_max=0.5, a_max=1.0, mode=mode)
    path = p.plan((-1.5, 3.5), (6.0, 0.0))
    w = path.waypoints
    for a, b in zip(w, w[1:]):
        ra, ca = p.grid.world_to_cell(*a)
        rb, cb = p.grid.world_to_cell(*b)
        assert segment_clear(p.costmap, (ra, ca), (rb, cb)) >= 0
    prof = path.profile
    assert prof.v[0] == 0 and prof.v[-1] == 0 and prof.v.max() <= 0.5 + 1e-9
    # acceleration limit holds between samples
    dv2 = np.diff(prof.v**2) / np.diff(prof.s)
    assert np.all(np.abs(dv2) <= 2 * 1.0 + 1e-6)
    if mode == "visibility":
        assert len(w) < 12  # string-pulled into a few straight segments
        assert prof.v.max() >= 0.5 - 1e-9  # reaches top speed in the open


def test_visibility_keeps_more_clearance_than_exact():
    g = _room()
    ex = NavPlanner(g, radius=0.2, mode="exact").plan((-1.5, 3.5), (6.0, 0.0))
    vis = NavPlanner(g, radius=0.2, mode="visibility").plan((-1.5, 3.5), (6.0, 0.0))

    def mean_clear(path, planner):
        r, c = g.world_to_cell(path.profile.xy[:, 0], path.profile.xy[:, 1])
        return float(planner.costmap.clearance[r, c].mean())

    pe, pv = NavPlanner(g, radius=0.2, mode="exact"), NavPlanner(g, radius=0.2)
    assert mean_clear(vis, pv) > mean_clear(ex, pe) + 0.05


def test_supercover_touches_every_crossed_cell():
    rr, cc = supercover(0.5, 0.5, 2.5, 5.5)
    cells = set(zip(rr.tolist(), cc.tolist()))
    # sample densely: every sample's cell is in the supercover
    for t in np.linspace(0, 1, 2001):
        r, c = 0.5 + 2 * t, 0.5 + 5 * t
        assert (math.floor(r), math.floor(c)) in cells


def test_cli_plan_and_info(tmp_path):
    import json
    import subprocess
    import sys

    path = save_map(_room(), tmp_path / "home.yaml")
    out = subprocess.run([sys.executable, "-m", "engine", "nav", "plan", str(path), "--start=-1.5,3.5", "--goal", "6,0",
                          "--radius", "0.2", "--jsonl"], capture_output=True, text=True, check=True).stdout
    rec = json.loads(out)
    assert rec["waypoints"][0] == [-1.5, 3.5] and rec["waypoints"][-1] == [6.0, 0.0] and rec["length_m"] > 7.5
    p = subprocess.run([sys.executable, "-m", "engine", "nav", "plan", str(path), "--start=-1.5,3.5", "--goal=-0.5,0.5",
                        "--radius", "0.2"], capture_output=True, text=True)
    assert p.returncode == 1 and "goal (-0.50, 0.50) is inside an obstacle" in p.stderr and "Traceback" not in p.stderr
    p = subprocess.run([sys.executable, "-m", "engine", "nav", "plan", str(path), "--start", "x", "--goal", "1,1"],
                       capture_output=True, text=True)
    assert p.returncode == 1 and "bad start 'x'" in p.stderr
    info = subprocess.run([sys.executable, "-m", "engine", "map", "info", str(path)], capture_output=True, text=True, check=True)
    assert "200x120 cells at 0.05 m" in info.stdout
