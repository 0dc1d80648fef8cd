"""``homebot map survey``: its arguments are checked before the robot moves, each problem one line
and a hint, no traceback, no layer written. (A survey itself drives the robot round a home for
minutes: the shipped layer's properties are tests/localisation/test_localisation_map.py's.)"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.cli import main
from skills.navigation.grid import OccupancyGrid
from skills.navigation.mapio import save_map


def _one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    # the problem, its hint (and a located file problem's count)
    assert 1 <= len(lines) <= 3 and lines[0].startswith("homebot") and "hint" in err and "Traceback" not in err, err
    return err


def test_bad_arguments_are_one_line_and_a_hint(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = np.zeros((40, 40), dtype=np.int8)
    data[0, :] = data[-1, :] = data[:, 0] = data[:, -1] = 100
    small = save_map(OccupancyGrid(data, 0.1, (0.0, 0.0, 0.0)), tmp_path / "small.yaml")
    assert main(["map", "survey", str(tmp_path / "nowhere.yaml"), "--world", "lab"]) == 1
    assert "nowhere.yaml" in _one_line(capsys.readouterr().err)
    assert main(["map", "survey", str(small), "--backend", "dry", "--quiet"]) == 1
    assert "names no world file" in _one_line(capsys.readouterr().err)
    pytest.importorskip("pybullet")
    assert main(["map", "survey", str(small), "--world", "lab", "--route", "work table, attic", "--quiet"]) == 1
    err = _one_line(capsys.readouterr().err)
    assert "unknown location(s) in --route: attic" in err and "work table" in err  # the hint lists them
    assert not (tmp_path / "small.loc.yaml").exists()
