"""``homebot robot``: exit codes and output of its actions."""

from __future__ import annotations

import json

import numpy as np
import pytest

from engine.cli import main


def test_show_list_urdf(capsys):
    assert main(["robot", "list"]) == 0
    out = capsys.readouterr().out
    assert "hsr:" in out and "msr1:" in out
    assert main(["robot", "show", "msr1", "--jsonl"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert "suction" not in info["parts"] and info["lidar"]["beams"] == 541
    assert main(["robot", "urdf", "hsr"]) == 0
    assert capsys.readouterr().out.strip().endswith(".urdf")


def test_fk_then_ik_round_trip(capsys):
    assert main(["robot", "fk", "hsr", "--pose", "neutral"]) == 0
    out = capsys.readouterr().out
    assert "+0.286510 +0.078000 +0.673112" in out
    assert main(["robot", "ik", "hsr", "0.5", "0.1", "0.8", "0", "1.5708", "0", "--all", "--jsonl"]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert len(rows) == 2 and rows[0]["rank"] == 0
    from robots import load_robot
    from robots.kinematics import xyz_rpy_matrix

    k = load_robot("hsr").kinematics
    for row in rows:
        q = [row["q"][n] for n in k.joint_names]
        np.testing.assert_allclose(k.fk(q), xyz_rpy_matrix((0.5, 0.1, 0.8), (0, 1.5708, 0)), atol=1e-9)


@pytest.mark.parametrize("argv,needle", [
    (["robot", "ik", "hsr", "3", "0", "0.8", "0", "1.57", "0"], "no IK solution"),
    (["robot", "fk", "hsr", "--q", "0", "1", "0", "0", "0", "0"], "arm_lift_joint=1 not in [0, 0.69]"),
    (["robot", "fk", "hsr", "--q", "0", "1"], "needs 6 values"),
    (["robot", "fk", "hsr", "--pose", "nuetral"], "did you mean 'neutral'"),
    (["robot", "show", "hsrb"], "unknown robot"),
])
def test_errors_are_one_line_and_exit_1(capsys, argv, needle):
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err


def test_validate_reports_located_problems(tmp_path, capsys):
    from pathlib import Path

    import robots

    good = Path(robots.__file__).parent / "msr1" / "msr1.yaml"
    bad = tmp_path / "msr1.yaml"
    bad.write_text(good.read_text().replace("beams: 541", "beams: 1"))
    assert main(["robot", "validate", str(good)]) == 0
    assert main(["robot", "validate", str(bad)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:" in err and "sensors.lidar.beams" in err
