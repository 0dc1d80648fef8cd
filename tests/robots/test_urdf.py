"""The generated URDFs: PyBullet loads them, their link poses match ``fk`` and the description's
sensor mounts, their inertias are physical, and they live in a cache, not the source tree."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pybullet
import pytest
from scipy.spatial.transform import Rotation

import robots
from robots.kinematics import pose_error
from robots.urdf import link_inertial

ROBOTS = ["hsr", "msr1"]
REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def client():
    cid = pybullet.connect(pybullet.DIRECT)
    yield cid
    pybullet.disconnect(cid)


def load(client, name):
    desc = robots.load_robot(name)
    body = pybullet.loadURDF(str(desc.urdf()), useFixedBase=True, physicsClientId=client)
    joints, links = {}, {}
    for i in range(pybullet.getNumJoints(body, physicsClientId=client)):
        info = pybullet.getJointInfo(body, i, physicsClientId=client)
        joints[info[1].decode()] = i
        links[info[12].decode()] = i
    return desc, body, joints, links


def link_pose(client, body, index) -> np.ndarray:
    st = pybullet.getLinkState(body, index, computeForwardKinematics=True, physicsClientId=client)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(st[5]).as_matrix()
    T[:3, 3] = st[4]
    return T


@pytest.mark.parametrize("name", ROBOTS)
def test_pybullet_link_poses_match_fk(client, name):
    """Random configurations, random base x/y: the ee link's pose in the frame before the base
    yaw (odom_y_link) equals fk(q) to 1e-6 (PyBullet stores poses in float32)."""
    desc, body, joints, links = load(client, name)
    k = desc.kinematics
    lo, hi = k.limits
    rng = np.random.default_rng(7)
    worst_p = worst_r = 0.0
    for q in rng.uniform(lo, hi, size=(200, k.n)):
        x, y = rng.uniform(-3, 3, size=2)
        pybullet.resetJointState(body, joints["odom_x"], x, physicsClientId=client)
        pybullet.resetJointState(body, joints["odom_y"], y, physicsClientId=client)
        values = dict(zip(k.joint_names, q))
        values.update(desc.mimic_targets(values))  # the torso follows the lift; it must not move the palm
        for jname, v in values.items():
            pybullet.resetJointState(body, joints[jname], float(v), physicsClientId=client)
        frame = link_pose(client, body, joints[desc.planar_joint_names[1]])  # its child, before the yaw
        ee = np.linalg.inv(frame) @ link_pose(client, body, links[desc.ee_link])
        dp, dr = pose_error(ee, k.fk(q))
        worst_p, worst_r = max(worst_p, dp), max(worst_r, dr)
    assert worst_p < 1e-6 and worst_r < 1e-6


def test_hsr_sensor_frames_where_the_reference_puts_them(client):
    """hsr.md section 1b (base on the floor, all joints 0): head RGB-D optical centre at
    (-0.0598, 0.022, 0.967), laser at (0.1675, 0, 0.1844); torso at half the lift."""
    desc, body, joints, links = load(client, "hsr")
    for j in joints.values():
        pybullet.resetJointState(body, j, 0.0, physicsClientId=client)
    cam = link_pose(client, body, links["head_rgbd_sensor_link"])
    np.testing.assert_allclose(cam[:3, 3], (-0.059796, 0.022, 0.967172), atol=1e-6)
    np.testing.assert_allclose(cam[:3, 2], (1, 0, 0), atol=1e-6)  # optical z looks forward
    np.testing.assert_allclose(cam[:3, 1], (0, 0, -1), atol=1e-6)  # optical y points down
    laser = link_pose(client, body, links[desc.lidar.link])
    np.testing.assert_allclose(laser[:3, 3], (0.1675, 0, 0.1844), atol=1e-6)
    # the lift raises the camera by half its travel once the backend applies the mimic
    targets = desc.mimic_targets({"arm_lift_joint": 0.4})
    assert targets["torso_lift_joint"] == pytest.approx(0.2)
    pybullet.resetJointState(body, joints["torso_lift_joint"], targets["torso_lift_joint"], physicsClientId=client)
    assert link_pose(client, body, links["head_rgbd_sensor_link"])[2, 3] == pytest.approx(1.167172, abs=1e-6)
    # descriptions resolve a sensor's mount to its moving parent link
    parent, T = desc.fixed_transform("head_rgbd_sensor_link")
    assert parent == "head_tilt_link"
    np.testing.assert_allclose(T[:3, 3], (-0.079796, 0.022, 0.215172))


@pytest.mark.parametrize("name", ROBOTS)
def test_every_referenced_link_and_joint_exists_in_urdf(client, name):
    desc, body, joints, links = load(client, name)
    needed_links = {desc.ee_link, desc.lidar.link, desc.wrist_ft.frame, desc.base_link,
                    *desc.gripper.tip_links, *desc.gripper.pad_links, *(c.link for c in desc.cameras.values())}
    if desc.suction is not None:
        needed_links.add(desc.suction.frame)
    assert needed_links <= set(links)
    assert set(desc.joint_names) <= set(joints)
    for jname in desc.joint_names:
        info = pybullet.getJointInfo(body, joints[jname], physicsClientId=client)
        lo, hi = desc.joint_limits[jname]
        if np.isfinite(lo):
            assert (info[8], info[9]) == pytest.approx((lo, hi))
        assert info[11] == pytest.approx(desc.velocity_limits[jname])
    types = {pybullet.getJointInfo(body, joints[j], physicsClientId=client)[2] for j in desc.planar_joint_names[:2]}
    assert types == {pybullet.JOINT_PRISMATIC}


@pytest.mark.parametrize("name", ROBOTS)
def test_inertias_are_physical(name):
    desc = robots.load_robot(name)
    total = 0.0
    for lname, link in desc.links.items():
        mass, com, inertia = link_inertial(link, is_root=lname == desc.root_link)
        total += mass
        if lname == desc.root_link:
            continue
        eig = np.linalg.eigvalsh(inertia)
        assert mass > 0 and (eig > 0).all()
        assert eig[0] + eig[1] >= eig[2] - 1e-12  # triangle inequality of principal moments
    assert total > 20.0


def test_urdf_is_cached_outside_the_source_tree_and_stable():
    desc = robots.load_robot("hsr")
    path = desc.urdf()
    assert path.exists() and REPO not in path.parents
    assert desc.urdf() == path
    root = ET.parse(path).getroot()
    mimics = {j.get("name"): j.find("mimic").get("joint") for j in root.iter("joint") if j.find("mimic") is not None}
    assert mimics["torso_lift_joint"] == "arm_lift_joint"


@pytest.mark.parametrize("name", ROBOTS)
def test_finger_pads_close_on_an_object_where_the_opening_formula_says(client, name):
    """A sphere of diameter D between the finger tips: each pad's clearance to it is
    (opening(q) - D) / 2, so the fingers meet a 66 mm can when the formula says 66 mm."""
    desc, body, joints, links = load(client, name)
    g = desc.gripper
    D = 0.066
    ball = pybullet.createMultiBody(0, pybullet.createCollisionShape(pybullet.GEOM_SPHERE, radius=D / 2, physicsClientId=client),
                                    physicsClientId=client)
    for angle in (g.open_angle_for(D), g.open_angle_for(D + 0.02), g.command_range[1]):
        for jname, v in g.joint_targets(angle).items():
            pybullet.resetJointState(body, joints[jname], v, physicsClientId=client)
        tips = [link_pose(client, body, links[t])[:3, 3] for t in g.tip_links]
        assert np.linalg.norm(tips[0] - tips[1]) == pytest.approx(g.opening(angle), abs=2e-3)
        pybullet.resetBasePositionAndOrientation(ball, ((tips[0] + tips[1]) / 2).tolist(), (0, 0, 0, 1), physicsClientId=client)
        for pad in g.pad_links:
            pts = pybullet.getClosestPoints(body, ball, 0.2, linkIndexA=links[pad], physicsClientId=client)
            gap = min(p[8] for p in pts)
            assert gap == pytest.approx((g.opening(angle) - D) / 2, abs=3e-3)
    pybullet.removeBody(ball, physicsClientId=client)


@pytest.mark.parametrize("name", ROBOTS)
def test_urdf_is_drivable_under_gravity(name):
    """2 s of PyBullet dynamics: the planar joints follow velocity commands, and every joint held
    by a position motor within its effort limit stays put under gravity (no explosion)."""
    desc = robots.load_robot(name)
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        pybullet.setGravity(0, 0, -9.81, physicsClientId=cid)
        pybullet.createMultiBody(0, pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=cid), physicsClientId=cid)
        body = pybullet.loadURDF(str(desc.urdf()), useFixedBase=True, flags=pybullet.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid)
        J = {pybullet.getJointInfo(body, i, physicsClientId=cid)[1].decode(): i for i in range(pybullet.getNumJoints(body, physicsClientId=cid))}
        hold = dict(desc.named_poses["neutral"])
        hold.update(desc.mimic_targets(hold))
        hold.update(desc.gripper.joint_targets(1.0))
        for n in desc.joint_names:
            if n in desc.planar_joint_names:
                continue
            pybullet.resetJointState(body, J[n], hold.get(n, 0.0), physicsClientId=cid)
            pybullet.setJointMotorControl2(body, J[n], pybullet.POSITION_CONTROL, targetPosition=hold.get(n, 0.0),
                                           force=desc.effort_limits[n], physicsClientId=cid)
        for n, v in zip(desc.planar_joint_names, (0.2, 0.0, 0.5)):
            pybullet.setJointMotorControl2(body, J[n], pybullet.VELOCITY_CONTROL, targetVelocity=v, force=1000, physicsClientId=cid)
        for _ in range(480):
            pybullet.stepSimulation(physicsClientId=cid)
        q = {n: pybullet.getJointState(body, J[n], physicsClientId=cid)[0] for n in desc.joint_names}
        assert q["odom_x"] == pytest.approx(0.4, abs=0.01) and abs(q["odom_y"]) < 1e-3
        assert q["odom_t"] == pytest.approx(1.0, abs=0.02)
        for n in desc.joint_names:
            if n not in desc.planar_joint_names:
                assert q[n] == pytest.approx(hold.get(n, 0.0), abs=1e-2), n
    finally:
        pybullet.disconnect(cid)
