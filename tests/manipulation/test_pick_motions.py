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
