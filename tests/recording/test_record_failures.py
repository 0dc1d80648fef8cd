"""``homebot eval --record-failures DIR``: a failed episode leaves its MCAP recording (and trace)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("pybullet")
pytest.importorskip("mcap")
pytest.importorskip("foxglove")


def test_failed_episode_leaves_its_recording(tmp_path: Path) -> None:
    from engine.cli import main
    from engine.recording.decode import messages
    from engine.recording.recorder import read_summary

    cmds, out, failed = tmp_path / "cmds.txt", tmp_path / "results.jsonl", tmp_path / "failed"
    cmds.write_text("Tell me what day is today\n")
    # half a second of simulated time is too little to say anything: a cheap, certain failure
    assert main(["eval", "--commands", str(cmds), "--episodes", "1", "--seed", "1", "--time-limit", "0.5",
                 "--record-failures", str(failed), "--out", str(out)]) == 0
    (line,) = [json.loads(x) for x in out.read_text().splitlines()]
    assert line["success"] is False and line["seed"] == 1
    assert sorted(p.name for p in failed.iterdir()) == ["episode_1.jsonl", "episode_1.mcap"]
    s = read_summary(failed / "episode_1.mcap")
    topics = {c["topic"]: c for c in s["channels"]}
    assert {"/tf", "/truth/tf", "/scan", "/map", "/camera/color", "/camera/calibration", "/robot_description",
            "/mission/active", "/mission/queue"} <= set(topics)
    assert topics["/camera/color"]["count"] == 3  # 5 Hz over 0.5 s: at 0.05, 0.25 and 0.45 s
    assert s["end"] <= 0.5 + 1e-9
    queue = [m for _t, _s, m in messages(failed / "episode_1.mcap", {"/mission/queue"})]
    assert queue[0]["current"]["kind"] == "say"  # the episode's task, as the queue ran it


def test_failed_competition_episode_leaves_its_recording(tmp_path: Path) -> None:
    """A competition mission (``homebot eval MISSION``) records its failed episodes too."""
    from engine.cli import main
    from engine.recording.decode import messages
    from engine.recording.recorder import read_summary

    out, failed = tmp_path / "results.jsonl", tmp_path / "failed"
    # Bring Me in half a second of simulated time: nothing is brought, a cheap and certain failure
    assert main(["eval", "bring_me", "--episodes", "1", "--seed", "2", "--time-limit", "0.5",
                 "--record-failures", str(failed), "--out", str(out)]) == 0
    (line,) = [json.loads(x) for x in out.read_text().splitlines()]
    assert line["success"] is False and line["seed"] == 2 and line["tasks"] == ["bring_me"]
    assert sorted(p.name for p in failed.iterdir()) == ["episode_2.jsonl", "episode_2.mcap"]
    s = read_summary(failed / "episode_2.mcap")
    topics = {c["topic"]: c for c in s["channels"]}
    assert {"/tf", "/truth/tf", "/scan", "/map", "/camera/color", "/camera/calibration", "/robot_description",
            "/mission/active"} <= set(topics)
    assert topics["/camera/color"]["count"] == 3  # 5 Hz over 0.5 s: at 0.05, 0.25 and 0.45 s
    assert s["end"] <= 0.5 + 1e-9
    # the mission's own states, as the runner ticked them; the trace beside it has the same run
    active = [m["active"] for _t, _s, m in messages(failed / "episode_2.mcap", {"/mission/active"})]
    assert any(path.startswith("bring_me/") for paths in active for path in paths)
    trace = [json.loads(x) for x in (failed / "episode_2.jsonl").read_text().splitlines() if x.strip()]
    assert trace and max(e["t"] for e in trace if "t" in e) <= 0.5 + 1e-9
