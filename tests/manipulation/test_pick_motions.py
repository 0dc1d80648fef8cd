"""Each arm motion of 4.3 picks its kind of object in a seeded one-room scene (the benchmark's,
``benchmarks/_manipulation_scenes.py``), on measured poses (the depth stand-in, never the oracle),
judged from the world afterwards: the object is off its support and between the finger tips (or on
the HSR's suction nozzle). high_horizontal is tested in ``test_manipulation_sim.py``; one cheap
seed per motion keeps the suite short; ``homebot bench manipulation`` runs the rates."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1] / "benchmarks"))

from _manipulation_scenes import scene
from manip_helpers import SimBackend, perceive, run_skill


def _near_hand(b: SimBackend, name: str) -> float:
    r = b.robot
    tips = sum(r.frame_pose(n)[:3, 3] for n in r.description.gripper.tip_links) / 2
    return float(np.linalg.norm(b.oracle.object_pose(name)[:3, 3] - tips))


@pytest.mark.parametrize(("motion", "robot", "seed"), [
    ("high_vertical", "msr1", 1),      # a spoon from above, force-guarded push-down
    ("high_vertical", "hsr", 2),       # a chocolate bar from above: the finger ends ride the table as they close
    ("medium_straight", "msr1", 1),    # stretched arm, the base advances under the wrist's guard
    ("low_horizontal", "hsr", 1),      # flip, grasp, unflip on a low table
    ("low_vertical", "hsr", 1),        # an apple on the floor from above
    ("suction", "hsr", 1),             # a postcard
])
def test_motion_picks_its_object_off_the_support(motion: str, robot: str, seed: int, tmp_path: Path) -> None:
    sc = scene(motion, robot, seed, out_dir=tmp_path)
    b = SimBackend(robot, world=sc.path, seed=seed, echo=None, people=False)
    try:
        obj, surf = perceive(b, sc.object)
        z0 = float(b.oracle.object_pose(sc.object)[2, 3])
        out, r, logs = run_skill(b, "pick", {"motion": motion}, {"object": obj, "surface": surf})
        assert out == "succeeded", logs
        assert r.blackboard.get("held") == sc.object
        z = float(b.oracle.object_pose(sc.object)[2, 3])
        if motion == "suction":
            assert b.robot.suction.holding and _near_hand(b, sc.object) < 0.15, logs
        else:
            assert _near_hand(b, sc.object) < 0.08, logs  # between the finger tips
            assert b.robot.gripper.get_distance() > 0.006  # the hand measures it
        assert abs(z - z0) > 0.03, logs  # carried off its support, not left or dropped
        assert z > 0.05  # not on the floor (for the floor pick: lifted from it)
    finally:
        b.close()


def test_pick_stands_clear_of_a_bin_where_the_square_approach_would_be(tmp_path: Path) -> None:
    """Approach (4.1) with something in the way: a waste bin stands beside the base pose square to
    the table edge; the lidar sees it, the base stands elsewhere (turned) and never touches it, and
    the can is picked. Without the scan this is the headline's failure: not_reachable, "the base
    could not reach the approach pose (collision)"."""
    import math
    from types import SimpleNamespace

    import yaml

    from skills.manipulation.approach import grip_and_base
    from skills.manipulation.body import Body

    sc = scene("high_horizontal", "hsr", 3, out_dir=tmp_path)
    b = SimBackend("hsr", world=sc.path, seed=3, echo=None, people=False)
    try:
        obj, surf = perceive(b, sc.object)
        body = Body(SimpleNamespace(ctx=SimpleNamespace(robot=b.robot)))
        _, square = grip_and_base(body, obj, surf, "high_horizontal", obstacles=None)
        assert square is not None
    finally:
        b.close()
    left = (-math.sin(square.yaw), math.cos(square.yaw))
    fwd = (math.cos(square.yaw), math.sin(square.yaw))
    bin_xy = (square.x + 0.15 * left[0] + 0.05 * fwd[0], square.y + 0.15 * left[1] + 0.05 * fwd[1])
    doc = yaml.safe_load(sc.path.read_text(encoding="utf-8"))
    doc["furniture"].append({"name": "bin", "kind": "trash_bin", "room": "room", "pose": [round(bin_xy[0], 3), round(bin_xy[1], 3), 0.0],
                             "size": [0.2, 0.2, 0.4]})
    back = (square.x - 0.35 * fwd[0], square.y - 0.35 * fwd[1])  # start behind it
    doc["robot_start"] = [round(back[0], 3), round(back[1], 3), round(math.degrees(square.yaw), 1)]
    doc["furniture"][0]["approach"] = list(doc["robot_start"])  # the world file's own pose is where the bin is
    sc.path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    b = SimBackend("hsr", world=sc.path, seed=3, echo=None, people=False)
    try:
        obj, surf = perceive(b, sc.object)
        touched: list[float] = []

        def watch(info) -> None:  # type: ignore[no-untyped-def]
            if b.pc.getContactPoints(bodyA=b.robot.body, bodyB=b.world.pieces["bin"]):
                touched.append(info.t)

        out, _, logs = run_skill(b, "pick", {"motion": "high_horizontal"}, {"object": obj, "surface": surf}, hooks=(watch,))
        assert out == "succeeded", logs
        assert not touched, f"the robot touched the bin at {touched[:3]}"
        assert _near_hand(b, sc.object) < 0.08
    finally:
        b.close()
