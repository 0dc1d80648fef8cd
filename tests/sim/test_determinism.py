"""Same seed, same trace: the smoke mission through `homebot run`, twice, byte for byte."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from engine.cli import main

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_smoke_mission_succeeds_and_two_runs_with_one_seed_give_identical_traces(tmp_path: Path, robot: str) -> None:
    traces = []
    for k in range(2):
        out = tmp_path / f"run{k}.jsonl"
        code = main(["run", str(ROOT / "missions" / "smoke.yaml"), "--robot", robot, "--seed", "7", "--trace", str(out)])
        assert code == 0
        traces.append(out.read_text())
    assert traces[0] == traces[1]
    rows = [json.loads(line) for line in traces[0].splitlines()]
    # the event times are simulated times set by the physics (when the base arrived, when the
    # hand got there): identical traces mean identical dynamics, not merely the same states
    times = [r["t"] for r in rows if "t" in r]
    assert len(rows) >= 12 and max(times) > 5.0 and len(set(times)) >= 6


def test_backend_state_is_identical_for_one_seed() -> None:
    """Poses of the robot, every object and the odometry after the same commands, two runs."""
    import math

    from sim.backend import SimBackend

    def episode() -> list:
        b = SimBackend("hsr", world="apartment", seed=11, echo=None)
        try:
            b.robot.base.go_abs(4.5, 3.5, math.pi / 2)
            b.robot.arm.move_to_neutral()
            states = []
            for _ in range(60):
                b.step(0.05)
                o = b.robot.base.odometry
                states.append((b.robot.base.pose, (o.x, o.y, o.yaw), tuple(b.robot.joint_state().positions)))
            states.append(tuple(tuple(b.oracle.object_pose(n)[:3, 3].round(9)) for n in sorted(b.world.objects)))
            return states
        finally:
            b.close()

    assert episode() == episode()
