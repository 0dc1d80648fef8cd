"""Sensors against known geometry: camera depth, lidar returns from table legs, F/T, odometry."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb

from simtools import run


def test_head_camera_has_the_xtion_intrinsics(lab_hsr) -> None:
    K = lab_hsr.robot.head_camera.intrinsics
    assert (K.width, K.height) == (640, 480)
    assert abs(math.degrees(K.horizontal_fov) - 60.0) < 0.1


def test_camera_depth_matches_the_wall_plane(lab_hsr) -> None:
    """The robot faces the lab's west wall (inner face x = 0.05) over the work table: every pixel
    of the image's top rows sees the wall, so its depth is where its ray meets that plane."""
    cam = lab_hsr.robot.head_camera
    img = cam.capture()
    K, T = img.intrinsics, img.pose
    assert img.segmentation is None  # ground truth only through the oracle
    v, u = np.mgrid[0:120, 0:640]
    rays = np.stack([(u - K.cx) / K.fx, (v - K.cy) / K.fy, np.ones_like(u, float)], axis=-1)
    world_dir = rays @ T[:3, :3].T
    expected = (0.05 - T[0, 3]) / world_dir[..., 0]
    got = img.depth[0:120, :]
    assert np.isfinite(got).all()
    err = np.abs(got - expected)
    assert float(np.median(err)) < 0.01 and float(np.percentile(err, 99)) < 0.03
    assert img.rgb.shape == (480, 640, 3) and img.rgb.dtype == np.uint8
    # the wall's colour (sim/worlds/layout.py "wall": 0.92 0.9 0.85), lit, fills those rows
    assert img.rgb[0:120].reshape(-1, 3).mean(axis=0).min() > 120


def test_oracle_segmentation_names_the_bodies(lab_hsr) -> None:
    img = lab_hsr.oracle.segmentation()
    ids = set(np.unique(img.segmentation).tolist())
    names = lab_hsr.oracle.names
    seen = {names[i] for i in ids if i in names}
    assert "work table" in seen and "house" in seen


def test_lidar_sees_the_table_legs_and_through_between_them(lab_hsr) -> None:
    scan = lab_hsr.robot.lidar.scan()
    assert len(scan.ranges) == 721 and abs(scan.angle_min + 2.1) < 1e-9
    pts = scan.points()
    world = pts @ scan.pose[:2, :2].T + scan.pose[:2, 3]
    legs = [(1.0 + sx * 0.24, 2.0 + sy * 0.44) for sx in (-1, 1) for sy in (-1, 1)]  # work table, 0.6 x 1.0
    for leg in legs:
        d = np.linalg.norm(world - np.array(leg), axis=1)
        assert d.min() < 0.04, f"no return from the leg at {leg}"
    # straight ahead (beam 360) passes under the table top to the west wall at x = 0.05
    ahead = float(scan.ranges[360])
    assert abs((scan.pose[0, 3] - ahead) - 0.05) < 0.02


def test_wrist_force_torque_reads_a_pull_on_the_hand(make_backend) -> None:
    b = make_backend("hsr")
    r = b.robot
    assert run(b, r.arm.move_to_neutral()).succeeded
    for _ in range(5):
        b.step(0.05)
    r.wrist_ft.reset()
    assert np.linalg.norm(r.wrist_ft.wrench.force) < 0.5
    palm = r.real_link(r.description.ee_link)
    pos = r.frame_pose(r.description.ee_link)[:3, 3].tolist()
    for _ in range(24):
        b.pc.applyExternalForce(r.body, palm, (0.0, 0.0, -20.0), pos, pb.WORLD_FRAME)
        b.pc.stepSimulation()
    f = np.linalg.norm(r.wrist_ft.wrench.force)
    assert 12.0 < f < 28.0, f


def _odometry_after_drive(make_backend, seed: int):  # type: ignore[no-untyped-def]
    b = make_backend("hsr", seed=seed)
    assert run(b, b.robot.base.go_rel(-1.2, 0.0, 0.0)).succeeded  # backwards, into free floor
    return b.robot.base.odometry, b.robot.base.pose


def test_odometry_drifts_with_seeded_noise(make_backend) -> None:
    o1, true1 = _odometry_after_drive(make_backend, 1)
    o2, _ = _odometry_after_drive(make_backend, 1)
    o3, _ = _odometry_after_drive(make_backend, 2)
    assert (o1.x, o1.y, o1.yaw) == (o2.x, o2.y, o2.yaw)  # one seed, one drift
    assert (o1.x, o1.y) != (o3.x, o3.y)
    travelled = math.hypot(o1.x, o1.y)
    assert abs(travelled - 1.2) < 0.06  # about 1 % noise per metre
    assert (o1.x, o1.y) != (-1.2, 0.0)
    assert math.hypot(true1.x - 3.2, true1.y - 2.0) < 0.02
