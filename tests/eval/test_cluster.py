"""``homebot eval --cluster``: episodes run as Ray tasks on a local Ray instance, one JSON line each.

Skipped when Ray is not installed (``pip install -e '.[cluster]'``); Ray is not in the test extra
because starting an instance costs seconds. The commands chosen end before the simulator starts
(they are not understood), so the test proves the Ray plumbing - every
episode's line comes back and is written - not the robot.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")


def test_episodes_run_as_ray_tasks_on_a_local_instance(tmp_path: Path) -> None:
    from sim.eval_cli import add_arguments, run

    cmds = tmp_path / "cmds.txt"
    cmds.write_text("fly to the moon\nfind a cola in the garage\n")  # no garage in the apartment
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    out = tmp_path / "results.jsonl"
    args = parser.parse_args(["--commands", str(cmds), "--episodes", "3", "--seed", "5", "--cluster", "auto", "--out", str(out)])
    try:
        assert run(args) == 0
    finally:
        ray.shutdown()
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert sorted(ln["seed"] for ln in lines) == [5, 6, 7]
    by_seed = {ln["seed"]: ln for ln in lines}
    assert all(ln["outcome"] == "not_understood" and ln["success"] is False for ln in lines)
    assert "garage" in by_seed[6]["failure"]["reason"] and by_seed[7]["sentence"] == "fly to the moon"  # cycled
