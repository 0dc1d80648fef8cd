"""Robot descriptions: the numbers other packages read, and the located errors of bad files."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import robots
from engine.errors import NotAvailable, SourceErrors
from robots.description import load_description

ROBOTS_DIR = Path(robots.__file__).parent


def test_hsr_numbers_from_the_reference():
    d = robots.load_robot("hsr")
    assert d.planar_joint_names == ("odom_x", "odom_y", "odom_t")
    assert d.root_link == "odom" and d.base_link == "base_footprint"
    assert d.joint_limits["arm_lift_joint"] == (0.0, 0.69)
    assert d.joint_limits["odom_t"] == (-math.inf, math.inf)
    assert d.velocity_limits["arm_flex_joint"] == 1.2
    assert (d.max_linear_speed, d.max_angular_speed) == (0.22, 1.8)
    assert d.footprint_radius == 0.215
    mimic = {m.joint: (m.leader, m.multiplier, m.offset) for m in d.mimic}
    assert mimic["torso_lift_joint"] == ("arm_lift_joint", 0.5, 0.0)
    assert mimic["hand_l_distal_joint"] == ("hand_motor_joint", -1.0, -0.087)
    cam = d.main_camera
    assert cam.link == "head_rgbd_sensor_link" and d.head_camera is cam
    assert cam.intrinsics.fx == pytest.approx(554.38, abs=0.01)
    assert (cam.intrinsics.cx, cam.intrinsics.cy, cam.intrinsics.width) == (320.0, 240.0, 640)
    assert d.lidar.beams == 721 and d.lidar.angles[0] == -2.1 and d.lidar.angles[-1] == pytest.approx(2.1)
    assert d.lidar.angle_increment == pytest.approx(4.2 / 720)
    assert (d.lidar.range_min, d.lidar.range_max) == (0.05, 60.0)
    assert d.wrist_ft.frame == "wrist_ft_sensor_frame"
    assert d.suction is not None and d.suction.frame == "hand_l_finger_vacuum_frame"
    assert d.named_poses["go"]["arm_roll_joint"] == -1.57
    assert set(d.parts) >= {"suction", "head", "head_camera"}


def test_hsr_gripper_formula():
    """hsr.md section 2: max opening 0.1349 m at q = 1.2, ~0 closed; set_distance inverts it."""
    g = robots.load_robot("hsr").gripper
    assert g.opening(1.2) == pytest.approx(0.1349, abs=1e-4)
    assert g.opening(5.0) == g.opening(1.2)  # clamped to the API range
    assert abs(g.opening(0.0)) < 0.005
    assert g.open_angle_for(g.opening(0.7)) == pytest.approx(0.7)
    t = g.joint_targets(0.5)
    assert t == {"hand_motor_joint": 0.5, "hand_l_proximal_joint": 0.5, "hand_r_proximal_joint": 0.5,
                 "hand_l_distal_joint": pytest.approx(-0.587), "hand_r_distal_joint": pytest.approx(-0.587)}


def test_msr1_lacks_suction_and_head_and_is_faster():
    h, m = robots.load_robot("hsr"), robots.load_robot("msr1")
    assert m.suction is None and m.head is None and m.head_camera is None
    assert "suction" not in m.parts and "head" not in m.parts and "camera" in m.parts
    assert "no suction" in m.missing_reason("suction")
    assert m.main_camera.link == "hand_camera_link"
    assert m.max_linear_speed > h.max_linear_speed
    g = m.gripper
    assert g.opening(1.2) == pytest.approx(0.10) and g.opening(0.0) == 0.0
    assert g.joint_targets(0.6) == {"hand_l_finger_joint": 0.025, "hand_r_finger_joint": 0.025}


def test_msr1_reaches_grasp_heights_from_005_to_12():
    """Top grasp at 0.05 m and front grasp at 1.2 m above the floor, in front of the base."""
    k = robots.load_robot("msr1").kinematics
    import numpy as np

    down = np.array([[-1.0, 0, 0, 0.40], [0, 1.0, 0, 0], [0, 0, -1.0, 0.05], [0, 0, 0, 1]])  # palm z down
    front = np.array([[0, 0, 1.0, 0.35], [0, -1.0, 0, 0], [1.0, 0, 0, 1.20], [0, 0, 0, 1]])  # palm z forward
    assert k.ik(down) and k.ik(front)


def test_unknown_robot_has_a_did_you_mean():
    with pytest.raises(NotAvailable) as err:
        robots.load_robot("hsrr")
    assert "hsr" in (err.value.hint or "")


def _broken(tmp_path: Path, replacements: list[tuple[str, str]]) -> Path:
    text = (ROBOTS_DIR / "hsr" / "hsr.yaml").read_text()
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / "hsr.yaml"
    path.write_text(text)
    return path


def test_schema_errors_name_file_line_column_and_key(tmp_path, golden):
    path = _broken(tmp_path, [
        ("max_angular_speed: 1.8", "max_angular_sped: 1.8"),
        ("beams: 721", "beams: many"),
        ("{box: [0.10, 0.08, 0.10]", "{box: [0.10, -0.08, 0.10]"),
    ])
    with pytest.raises(SourceErrors) as err:
        load_description(path)
    rendered = err.value.render().replace(str(tmp_path), "<tmp>")
    golden("robots/schema_errors.json", rendered.splitlines())
    first = err.value.problems[0]
    assert first.file == str(path) and first.line > 1 and first.column >= 1


def test_reference_errors_are_located(tmp_path, golden):
    path = _broken(tmp_path, [
        ("child: arm_roll_link, xyz: [0.005", "child: arm_rol_link, xyz: [0.005"),
        ("wrist_flex_joint: -1.57, wrist_roll_joint: 0.0, head_pan_joint: 0.0, head_tilt_joint: 0.0}\n  go",
         "wrist_flex_joint: -2.57, wrist_roll_joint: 0.0, head_pan_joint: 0.0, head_tilt_joint: 0.0}\n  go"),
        ("main_camera: head_rgbd_sensor", "main_camera: head_camera"),
    ])
    with pytest.raises(SourceErrors) as err:
        load_description(path)
    rendered = err.value.render().replace(str(tmp_path), "<tmp>")
    golden("robots/reference_errors.json", rendered.splitlines())
    text = path.read_text().splitlines()
    for p in err.value.problems:  # every problem points at a line that holds what it names
        if "arm_rol_link" in p.message:
            assert "arm_rol_link" in text[p.line - 1]
        if "-2.57" in p.message:
            assert "-2.57" in text[p.line - 1][p.column - 1:]


def test_not_yaml_is_located(tmp_path):
    path = tmp_path / "x.yaml"
    path.write_text("name: x\nbase: [unclosed\n")
    with pytest.raises(SourceErrors) as err:
        load_description(path)
    assert err.value.problems[0].line >= 2 and "YAML" in err.value.problems[0].message
