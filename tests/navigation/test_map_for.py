"""navigate plans on the map the robot localises in: ``homebot eval`` stages a copy of the world
(another file, another content hash) and gives the backend the unstaged world's map; looking the
map up by the staged file found none, so every navigate on a generated home failed at t=0.05 s."""

from __future__ import annotations

from pathlib import Path

from robots.hal import RobotBase
from skills.navigation.skills import map_for


class _Robot(RobotBase):
    name = "fake"


def test_the_robots_own_map_wins_over_the_worlds(tmp_path: Path) -> None:
    r = _Robot()
    r.map_path = tmp_path / "built.yaml"
    staged = tmp_path / "staged-world.yaml"
    assert map_for(None, r, staged) == tmp_path / "built.yaml"
    assert map_for("other.yaml", r, staged) == Path("other.yaml"), "the skill's parameter first"


def test_a_robot_without_a_map_falls_back_to_the_worlds_map(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("HOMEBOT_MAP", str(tmp_path / "env.yaml"))
    r = _Robot()  # map_path None (and no MissingPart from RobotBase.__getattr__)
    assert map_for(None, r, tmp_path / "w.yaml") == tmp_path / "env.yaml"
    assert map_for(None, None, tmp_path / "w.yaml") == tmp_path / "env.yaml"
