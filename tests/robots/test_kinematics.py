"""FK and analytic IK of both robots: round trips, completeness, limits, singularities, and the
reduction of the generalised HSR solution to the paper's eq. (3)-(8) when the offsets are zero."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robots
from robots.hsr.kinematics import HSRKinematics
from robots.kinematics import pose_error

ROBOTS = ["hsr", "msr1"]
TOL = 1e-9


def kin(name: str):
    return robots.load_robot(name).kinematics


def sample(k, n: int, seed: int) -> np.ndarray:
    lo, hi = k.limits
    return np.random.default_rng(seed).uniform(lo, hi, size=(n, k.n))


# --- independent reference chains, typed from the paper and shared/reference/hsr.md ---------


def Rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def Ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def Ttr(x, y, z):
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def hsr_reference_fk(q):
    """hsr.md section 2, 'Verification': the exact model that reproduces hsrb4s.urdf to 2e-13."""
    t1, l1, flex, roll, wflex, wroll = q
    return (Rz(t1) @ Ttr(0, 0, 0.340 + l1) @ Ttr(0.141, 0.078, 0) @ Ry(-flex) @ Ttr(0.005, 0, 0.345)
            @ Rz(roll) @ Ry(-wflex) @ Rz(wroll) @ Ttr(0.012, 0, 0.1405) @ Rz(math.pi))


def msr1_reference_fk(q, h=0.64, dl=0.34, du=0.30, dw=0.16):
    """Paper eq. (2) with the MSR-1 dimensions of msr1.yaml and the palm flip."""
    t1, t2, t3, t4, t5, t6 = q
    return (Rz(t1) @ Ttr(0, 0, h) @ Ry(t2) @ Ttr(0, 0, dl) @ Ry(t3) @ Ttr(0, 0, du)
            @ Rz(t4) @ Ry(t5) @ Rz(t6) @ Ttr(0, 0, dw) @ Rz(math.pi))


# --- forward kinematics ----------------------------------------------------------------------


def test_interface_and_joint_order():
    h, m = kin("hsr"), kin("msr1")
    assert h.joint_names == ("odom_t", "arm_lift_joint", "arm_flex_joint", "arm_roll_joint",
                             "wrist_flex_joint", "wrist_roll_joint")
    assert m.joint_names == ("odom_t", "shoulder_pitch_joint", "elbow_pitch_joint", "wrist_roll_joint",
                             "wrist_pitch_joint", "hand_roll_joint")
    lo, hi = h.limits
    assert lo[1:].tolist() == [0.0, -2.62, -2.09, -1.92, -1.92]
    assert hi[1:].tolist() == [0.69, 0.0, 3.84, 1.22, 3.67]
    assert robots.load_robot("hsr").ee_link == "hand_palm_link"


@pytest.mark.parametrize("name,ref", [("hsr", hsr_reference_fk), ("msr1", msr1_reference_fk)])
def test_fk_matches_reference_chain(name, ref):
    k = kin(name)
    Q = sample(k, 300, 1)
    T = k.fk_batch(Q)
    for q, t in zip(Q, T):
        np.testing.assert_allclose(t, ref(q), atol=1e-12)
        np.testing.assert_allclose(k.fk(q), t, atol=1e-15)


def test_hsr_named_pose_palm_positions():
    """hsr.md section 1b: move_to_neutral palm (0.2865, 0.078, 0.6731), move_to_go (0.1461, -0.0625, 0.6731)."""
    desc = robots.load_robot("hsr")
    k = desc.kinematics
    for pose, xyz in (("neutral", (0.2865, 0.078, 0.6731)), ("go", (0.1461, -0.0625, 0.6731))):
        q = [0.0] + [desc.named_poses[pose][j] for j in k.joint_names[1:]]
        np.testing.assert_allclose(k.fk(q)[:3, 3], xyz, atol=1e-4)


# --- round trips -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ROBOTS)
def test_batch_round_trip_10000(name):
    """FK(IK(FK(q))) == FK(q) for 10,000 random configurations within the limits."""
    k = kin(name)
    Q = sample(k, 10_000, 2)
    T = k.fk_batch(Q)
    with np.errstate(all="raise"):
        q, ok = k.ik_batch(T)
    assert ok.all()
    assert k.within_limits(q).all()
    dp, dr = pose_error(k.fk_batch(q), T)
    assert dp.max() < TOL and dr.max() < TOL


@pytest.mark.parametrize("name", ROBOTS)
def test_single_ik_every_solution_is_exact_sorted_and_complete(name):
    k = kin(name)
    Q = sample(k, 400, 3)
    for q0, T in zip(Q, k.fk_batch(Q)):
        seed = q0 + 0.05
        sols = k.ik(T, seed=seed)
        assert sols, "the configuration that made the pose must be found"
        dists = [float(np.sum((s - seed) ** 2)) for s in sols]
        assert dists == sorted(dists)
        for s in sols:
            dp, dr = pose_error(k.fk(s), T)
            assert dp < TOL and dr < TOL
            assert k.within_limits(s)
        # completeness: q0 itself is one of the branches (near eq. (5)/(6)'s fold two branches
        # may be closer to each other than to the seed, so it need not be the first)
        assert any(np.allclose(s, q0, atol=1e-7) for s in sols)


def test_batch_agrees_with_single():
    for name in ROBOTS:
        k = kin(name)
        Q = sample(k, 300, 4)
        T = k.fk_batch(Q)
        qb, ok = k.ik_batch(T, seeds=Q)
        for i in range(len(Q)):
            np.testing.assert_allclose(qb[i], k.ik(T[i], seed=Q[i])[0], atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(ROBOTS), st.lists(st.floats(0.0, 1.0), min_size=6, max_size=6))
def test_round_trip_property(name, unit):
    k = kin(name)
    lo, hi = k.limits
    q = lo + np.array(unit) * (hi - lo)
    T = k.fk(q)
    sols = k.ik(T, seed=q)
    assert sols
    for s in sols:
        dp, dr = pose_error(k.fk(s), T)
        assert dp < TOL and dr < TOL


def test_hsr_branches_eq5_eq6_and_both_wrist_flips():
    k = kin("hsr")
    q = np.array([0.3, 0.2, -1.0, 0.4, -0.5, 0.3])
    sols = k.ik(k.fk(q), seed=q)
    same_arm = [s for s in sols if abs(s[1] - 0.2) < 1e-9]
    assert sorted(round(float(s[4]), 9) for s in same_arm) == [-0.5, 0.5]  # theta4 and -theta4
    flipped = next(s for s in same_arm if s[4] > 0)
    assert abs(flipped[3] - (0.4 + math.pi)) < 1e-9 and abs(flipped[5] - (0.3 + math.pi)) < 1e-9
    other = [s for s in sols if abs(s[1] - 0.2) > 1e-3]  # the eq. (6) shoulder branch
    assert len(other) >= 1 and all(s[2] < -1.57 for s in other)
    assert np.allclose(sols[0], q)


def test_msr1_elbow_up_and_down_and_reach_behind():
    k = kin("msr1")
    q = np.array([0.2, 0.6, 1.0, 0.3, 0.8, -0.4])
    sols = k.ik(k.fk(q), seed=q)
    elbows = {round(float(np.sign(s[2])), 0) for s in sols}
    assert elbows == {-1.0, 1.0}
    yaws = {round(abs(float(s[0] - q[0])), 6) for s in sols}  # wrapped to within pi of the seed
    assert yaws == {0.0, round(math.pi, 6)}
    assert len(sols) == 8


# --- limits, unreachable targets, singularities ---------------------------------------------------


@pytest.mark.parametrize("name", ROBOTS)
def test_unreachable_targets_give_nothing_and_no_nan(name):
    k = kin(name)
    far = np.eye(4)
    far[:3, 3] = (5.0, 0.0, 0.5)
    high = np.eye(4)
    high[:3, 3] = (0.3, 0.1, 2.5)  # above the HSR's lift range and the MSR-1's reach
    nan = np.full((4, 4), np.nan)
    with np.errstate(all="raise"):
        for T in (far, high, nan):
            assert k.ik(T) == []
        q, ok = k.ik_batch(np.stack([far, high, nan, k.fk(k.default_seed)]))
    assert ok.tolist() == [False, False, False, True]
    assert np.isfinite(q).all() and (q[:3] == 0).all()


def test_hsr_lift_limit_filters_solutions():
    """A palm that needs the lift above 0.69 m (or below 0) has no solution."""
    k = kin("hsr")
    q = np.array([0.0, 0.69, -1.57, 0.0, -1.57, 0.0])
    T = k.fk(q)
    assert k.ik(T)
    T_up = T.copy()
    T_up[2, 3] += 0.01
    assert k.ik(T_up) == []
    T_down = k.fk(np.array([0.0, 0.0, -1.57, 0.0, -1.57, 0.0]))
    T_down[2, 3] -= 0.01
    assert k.ik(T_down) == []


def test_hsr_wrist_flex_limit_filters_one_flip():
    """wrist_flex in [-1.92, 1.22]: at -1.5 the flipped branch (+1.5) is outside, only one remains."""
    k = kin("hsr")
    q = np.array([0.0, 0.3, -0.8, 0.2, -1.5, 0.2])
    sols = k.ik(k.fk(q), seed=q)
    assert len(sols) == 1 and abs(sols[0][4] + 1.5) < 1e-9


@pytest.mark.parametrize("name", ROBOTS)
def test_singular_wrist_keeps_roll_continuous_with_seed(name):
    k = kin(name)
    q = np.array([0.1, 0.3, -0.7, 0.9, 0.0, -0.2]) if name == "hsr" else np.array([0.1, 0.5, 0.7, 0.9, 0.0, -0.2])
    T = k.fk(q)
    for roll_seed in (-0.5, 0.0, 0.6, 1.2):
        seed = q.copy()
        seed[3] = roll_seed
        sols = k.ik(T, seed=seed)
        assert sols
        best = sols[0]
        assert abs(best[3] - roll_seed) < 1e-12, "first roll stays at its seed"
        assert abs(best[4]) < 1e-9
        dp, dr = pose_error(k.fk(best), T)
        assert dp < TOL and dr < TOL
        qb, ok = k.ik_batch(T[None], seeds=seed)
        assert ok[0] and abs(qb[0, 3] - roll_seed) < 1e-12


def test_singular_wrist_clips_roll_seed_into_feasible_range():
    """HSR arm_roll seed 3.8 with roll sum 0: wrist_roll would need -3.8 (< -1.92); the first roll
    is clipped to the nearest value that keeps the second within its limits."""
    k = kin("hsr")
    q = np.array([0.0, 0.3, -0.7, 0.0, 0.0, 0.0])
    seed = q.copy()
    seed[3] = 3.8
    s = k.ik(k.fk(q), seed=seed)[0]
    assert k.within_limits(s)
    assert abs(s[3] + s[5] - 2 * math.pi) < 1e-9 or abs(s[3] + s[5]) < 1e-9
    dp, dr = pose_error(k.fk(s), k.fk(q))
    assert dp < TOL and dr < TOL


# --- the zero-offset reduction to the paper's equations -------------------------------------


def paper_hsr_ik(T, d_arm, d_wrist):
    """Eq. (3)-(8) exactly as printed (angles in the paper's convention)."""
    p = T @ Ttr(0, 0, -d_wrist) @ np.array([0, 0, 0, 1.0])
    x, y, z = p[:3]
    t1 = math.atan2(y, x)  # (4)
    r = math.hypot(x, y)
    out = []
    for l1, t2 in ((z - math.sqrt(d_arm**2 - r**2), math.asin(r / d_arm)),  # (5)
                   (z + math.sqrt(d_arm**2 - r**2), math.pi - math.asin(r / d_arm))):  # (6)
        R = Ttr(0, 0, -d_arm) @ Ry(-t2) @ Ttr(0, 0, -l1) @ Rz(-t1) @ T @ Ttr(0, 0, -d_wrist)  # (7)
        t3 = math.atan2(R[1, 2], R[0, 2])  # (8)
        t4 = math.acos(R[2, 2])
        t5 = math.atan2(R[2, 1], -R[2, 0])
        out.append(np.array([t1, l1, t2, t3, t4, t5]))
    return out


def test_zero_offsets_reduce_to_paper_equations():
    d_arm, d_wrist = 0.345, 0.1405
    k = HSRKinematics.from_parameters(d_arm=d_arm, d_wrist=d_wrist)
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(300):
        th = np.array([rng.uniform(-3, 3), rng.uniform(0.05, 0.6), rng.uniform(0.1, 2.5),
                       rng.uniform(-2.0, 3.0), rng.uniform(0.05, 1.2), rng.uniform(-1.8, 3.0)])
        q = th * k.signs  # paper angles -> URDF joint values (flex joints turn about -y)
        T = k.fk(q)
        # eq. (1) as printed
        paper_T = Rz(th[0]) @ Ttr(0, 0, th[1]) @ Ry(th[2]) @ Ttr(0, 0, d_arm) @ Rz(th[3]) @ Ry(th[4]) @ Rz(th[5]) @ Ttr(0, 0, d_wrist)
        np.testing.assert_allclose(T, paper_T, atol=1e-12)
        ours = [s * k.signs for s in k.ik(T, seed=q)]  # back to the paper's convention
        for ref in paper_hsr_ik(T, d_arm, d_wrist):
            lo, hi = k.limits
            qref = ref * k.signs
            inside = ((qref[1:] >= lo[1:] - 1e-9) & (qref[1:] <= hi[1:] + 1e-9)).all()
            if not inside:
                continue
            match = [o for o in ours if np.allclose(np.cos(o - ref), 1.0, atol=1e-12) and abs(o[1] - ref[1]) < 1e-9]
            assert match, f"paper solution {ref} missing from {ours}"
            checked += 1
    assert checked > 100


def test_msr1_elbow_up_branch_is_paper_eq_9_to_11():
    """MSR-1's dimensions put the shoulder on the yaw axis, so eq. (9)-(11) apply as printed."""
    k = kin("msr1")
    h, dl, du, dw = 0.64, 0.34, 0.30, 0.16
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(200):
        q = np.array([rng.uniform(-3, 3), rng.uniform(-1.5, 2.5), rng.uniform(0.1, 2.6),
                      rng.uniform(-3, 3), rng.uniform(0.1, 1.9), rng.uniform(-3, 3)])
        T = k.fk(q)
        Tp = np.linalg.inv(Ttr(0, 0, h)) @ T @ Rz(-math.pi)  # the paper's chain has no shoulder height or palm flip
        x, y, z = (Tp @ Ttr(0, 0, -dw))[:3, 3]  # (3)
        t1 = math.atan2(y, x)  # (4)
        D2 = x * x + y * y + z * z
        t2 = math.pi / 2 - math.acos((dl**2 + D2 - du**2) / (2 * dl * math.sqrt(D2))) - math.atan2(z, math.hypot(x, y))  # (9)
        t3 = math.acos((D2 - dl**2 - du**2) / (2 * dl * du))
        R = Ttr(0, 0, -du) @ Ry(-t3) @ Ttr(0, 0, -dl) @ Ry(-t2) @ Rz(-t1) @ Tp @ Ttr(0, 0, -dw)  # (10)
        ref = np.array([t1, t2, t3, math.atan2(R[1, 2], R[0, 2]), math.acos(R[2, 2]), math.atan2(R[2, 1], -R[2, 0])])  # (11)
        lo, hi = k.limits
        if not ((ref[1:] >= lo[1:]) & (ref[1:] <= hi[1:])).all():
            continue
        sols = k.ik(T, seed=q)
        assert any(np.allclose(np.cos(s - ref), 1.0, atol=1e-12) for s in sols), (ref, sols)
        checked += 1
    assert checked > 100


@pytest.mark.parametrize("name,front_edge", [("hsr", 0.215), ("msr1", 0.25)])
def test_grasp_heights_from_floor_to_shelf_are_reachable_beyond_the_base(name, front_edge):
    """Every height from 0.05 m to 1.2 m (MSR-1) / 1.0 m (HSR) has a top or a front grasp
    reachable in front of the base's edge: the base closes any remaining distance."""
    k = kin(name)
    top = np.array([[-1.0, 0, 0], [0, 1.0, 0], [0, 0, -1.0]])  # palm z pointing down
    front = np.array([[0, 0, 1.0], [0, -1.0, 0], [1.0, 0, 0]])  # palm z pointing forward
    top_z = 1.2 if name == "msr1" else 1.0
    for z in np.linspace(0.05, top_z, 24):
        ok = False
        for x in np.linspace(front_edge + 0.05, front_edge + 0.45, 17):
            for R in (top, front):
                T = np.eye(4)
                T[:3, :3], T[:3, 3] = R, (x, 0.0, z)
                if k.ik(T):
                    ok = True
                    break
            if ok:
                break
        assert ok, f"nothing reaches z = {z:.2f}"


@pytest.mark.parametrize("name", ROBOTS)
def test_round_trip_near_the_wrist_singularity(name):
    """theta4 from 1e-12 to 1e-2: eq. (8)'s rolls alone would be off by ~eps/sin(theta4) (1e-6 at
    1e-10); the second roll is solved from the first, so every solution stays within 1e-9."""
    k = kin(name)
    rng = np.random.default_rng(13)
    lo, hi = k.limits
    Q = rng.uniform(lo, hi, size=(400, k.n))
    Q[:, 4] = np.logspace(-12, -2, 400) * rng.choice([-1.0, 1.0], 400)
    T = k.fk_batch(Q)
    for q, t in zip(Q, T):
        sols = k.ik(t, seed=q)
        assert sols
        for s in sols:
            dp, dr = pose_error(k.fk(s), t)
            assert dp < TOL and dr < TOL
    qb, ok = k.ik_batch(T, seeds=Q)
    dp, dr = pose_error(k.fk_batch(qb), T)
    assert ok.all() and dp.max() < TOL and dr.max() < TOL


def test_ik_path_follows_a_line_without_branch_flips():
    from robots.kinematics import line_poses

    k = kin("hsr")
    q0 = np.array([0.0, 0.3, -0.6, 0.0, -0.9, 0.0])
    T0 = k.fk(q0)
    Ts = line_poses(T0, (1.0, 0.0, 0.0), 0.10, 30)  # 10 cm forward, orientation fixed
    Q, ok = k.ik_path(Ts, seed=q0)
    assert ok and len(Q) == 31
    dp, dr = pose_error(k.fk_batch(Q), Ts)
    assert dp.max() < TOL and dr.max() < TOL
    assert np.abs(np.diff(Q, axis=0)).max() < 0.1  # smooth: no jump between branches
    far = line_poses(T0, (1.0, 0.0, 0.0), 2.0, 40)  # runs out of reach part way
    Q2, ok2 = k.ik_path(far, seed=q0)
    assert not ok2 and 0 < len(Q2) < 41


@pytest.mark.parametrize("name", ROBOTS)
def test_base_placement_reaches_the_target_with_the_arm_alone(name):
    from robots.hal import Pose2D

    k = kin(name)
    rng = np.random.default_rng(17)
    front = np.array([[0, 0, 1.0], [0, -1.0, 0], [1.0, 0, 0]])  # palm z along map x
    for _ in range(20):
        yaw = rng.uniform(-math.pi, math.pi)
        T = np.eye(4)
        T[:3, :3] = Rz(yaw)[:3, :3] @ front
        T[:3, 3] = (rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(0.3, 0.9))
        placement = k.base_placement(T, yaw=yaw)
        assert placement is not None and placement.q[0] == 0.0
        T_base = np.linalg.inv(placement.base.matrix()) @ T
        dp, dr = pose_error(k.fk(placement.q), T_base)
        assert dp < TOL and dr < TOL
        lo, hi = placement.reach_interval
        assert lo < hi
        # backing the base off along the approach by up to the slack keeps the target reachable
        assert lo <= placement.u <= hi
        for u in (lo + 1e-3, hi - 1e-3):
            back = placement.base.compose(Pose2D(placement.u - u, 0.0, 0.0))
            assert k.ik(np.linalg.inv(back.matrix()) @ T)
    high = np.eye(4)
    high[:3, 3] = (1.0, 0.0, 3.0)
    assert k.base_placement(high, yaw=0.0) is None
