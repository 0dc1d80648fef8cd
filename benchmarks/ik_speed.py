"""IK speed and accuracy: homebot's analytic solver beside PyBullet's numerical IK.

    python benchmarks/ik_speed.py [--robot hsr|msr1|all] [--n 2000] [--batch 200000]

For reachable targets (FK of random configurations within the joint limits) it prints:
  * analytic single solve (``kinematics.ik``, every branch, sorted): microseconds per call;
  * analytic batch (``kinematics.ik_batch``): solves per second;
  * the worst position / rotation error of the analytic solutions (FK of the answer vs target);
  * ``pybullet.calculateInverseKinematics`` on the same URDF and targets, started from the same
    seed (the neutral pose), with the planar base x/y, head and finger joints pinned by a large
    joint damping so it solves for the same six DOF as the analytic chain (its null-space mode
    with lower = upper limits for the pinned joints diverges, so that mode is not used):
    microseconds per call, median and 95th-percentile position error, median rotation error, the
    share within 1 mm, and the share whose answer respects the joint limits (PyBullet's DLS does
    not enforce them). Default iterations and a tuned run.

Targets of issue 3: <= 20 us per single solve, >= 500,000 solves/s in batch, error <= 1e-9.
Never run as a timed test.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import robots
from robots.kinematics import pose_error


def _best_of(fn, repeats: int = 3, clock=time.perf_counter) -> float:
    best = float("inf")
    for _ in range(repeats):
        t = clock()
        fn()
        best = min(best, clock() - t)
    return best


def analytic(name: str, n: int, batch: int, rng: np.random.Generator) -> dict:
    k = robots.load_robot(name).kinematics
    lo, hi = k.limits
    T = k.fk_batch(rng.uniform(lo, hi, size=(max(n, batch), k.n)))
    singles = list(T[:n])
    t_single = _best_of(lambda: [k.ik(x) for x in singles]) / n
    t_batch = _best_of(lambda: k.ik_batch(T[:batch]))
    # CPU time of this process: what a solve costs when other processes share the cores
    cpu_single = _best_of(lambda: [k.ik(x) for x in singles], clock=time.process_time) / n
    cpu_batch = _best_of(lambda: k.ik_batch(T[:batch]), clock=time.process_time)
    q, ok = k.ik_batch(T[:batch])
    dp, dr = pose_error(k.fk_batch(q[ok]), T[:batch][ok])
    sols = [k.ik(x) for x in singles]
    worst_single = max(max(pose_error(k.fk(s), x)) for x, ss in zip(singles, sols) for s in ss)
    return {
        "single_us": t_single * 1e6,
        "batch_per_s": batch / t_batch,
        "cpu_single_us": cpu_single * 1e6,
        "cpu_batch_per_s": batch / max(cpu_batch, 1e-9),
        "batch_ok": float(ok.mean()),
        "max_pos_err": float(dp.max()),
        "max_rot_err": float(dr.max()),
        "max_err_single": float(worst_single),
        "mean_solutions": float(np.mean([len(s) for s in sols])),
        "targets": T[:n],
    }


def pybullet_ik(name: str, targets: np.ndarray, iterations: int, threshold: float) -> dict:
    import pybullet as p
    from scipy.spatial.transform import Rotation

    desc = robots.load_robot(name)
    k = desc.kinematics
    cid = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(desc.urdf()), useFixedBase=True, physicsClientId=cid)
        joints, links, movable = {}, {}, []
        for i in range(p.getNumJoints(body, physicsClientId=cid)):
            info = p.getJointInfo(body, i, physicsClientId=cid)
            joints[info[1].decode()] = i
            links[info[12].decode()] = i
            if info[2] != p.JOINT_FIXED:
                movable.append(info[1].decode())
        ee = links[desc.ee_link]
        chain = set(k.joint_names)
        seed = dict(zip(k.joint_names, k.default_seed))
        damping = [1e-3 if j in chain else 1e4 for j in movable]
        idx = [movable.index(j) for j in k.joint_names]
        errs_p, errs_r, inside, elapsed = [], [], [], 0.0
        for T in targets:
            for j in movable:
                p.resetJointState(body, joints[j], seed.get(j, 0.0), physicsClientId=cid)
            quat = Rotation.from_matrix(T[:3, :3]).as_quat()
            t = time.perf_counter()
            sol = p.calculateInverseKinematics(
                body, ee, T[:3, 3].tolist(), quat.tolist(), jointDamping=damping,
                maxNumIterations=iterations, residualThreshold=threshold, physicsClientId=cid,
            )
            elapsed += time.perf_counter() - t
            q = np.array([sol[i] for i in idx])
            dp, dr = pose_error(k.fk(q), T)
            errs_p.append(dp)
            errs_r.append(dr)
            inside.append(bool(k.within_limits(q)))
        errs_p, errs_r = np.array(errs_p), np.array(errs_r)
        return {
            "us": elapsed / len(targets) * 1e6,
            "median_pos": float(np.median(errs_p)),
            "p95_pos": float(np.percentile(errs_p, 95)),
            "median_rot": float(np.median(errs_r)),
            "within_1mm": float((errs_p < 1e-3).mean()),
            "within_limits": float(np.mean(inside)),
        }
    finally:
        p.disconnect(cid)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robot", default="all", choices=["hsr", "msr1", "all"])
    ap.add_argument("--n", type=int, default=2000, help="targets for the single-solve timings")
    ap.add_argument("--batch", type=int, default=200_000, help="targets for the batch timing")
    ap.add_argument("--pybullet-n", type=int, default=500, help="targets for PyBullet's IK")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    names = ["hsr", "msr1"] if args.robot == "all" else [args.robot]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"(load average {load:.1f} on {os.cpu_count()} cores: timings scale with it, the ratios much less)")
    for name in names:
        rng = np.random.default_rng(args.seed)
        a = analytic(name, args.n, args.batch, rng)
        print(f"== {name}: analytic IK (all branches, limits, sorted by seed distance)")
        print(f"   single solve        {a['single_us']:8.2f} us wall, {a['cpu_single_us']:.2f} us CPU   (target <= 20)"
              f"   mean {a['mean_solutions']:.2f} solutions")
        print(f"   batch               {a['batch_per_s']:12,.0f} solves/s wall, {a['cpu_batch_per_s']:,.0f} CPU"
              f"   (target >= 500,000), ok {a['batch_ok']:.4f}")
        print(f"   max error           position {a['max_pos_err']:.2e} m, rotation {a['max_rot_err']:.2e} "
              f"(single: {a['max_err_single']:.2e})   (target <= 1e-9)")
        for label, iters, thr in (("default (20 it, 1e-4)", 20, 1e-4), ("tuned (200 it, 1e-12)", 200, 1e-12)):
            b = pybullet_ik(name, a["targets"][: args.pybullet_n], iters, thr)
            speedup = b["us"] / a["single_us"]
            print(f"   pybullet {label:22s} {b['us']:8.1f} us   position error median {b['median_pos'] * 1000:.2f} mm,"
                  f" p95 {b['p95_pos'] * 1000:.1f} mm, rotation median {b['median_rot']:.2e}, within 1 mm {b['within_1mm']:.0%},"
                  f" within limits {b['within_limits']:.0%}; analytic is {speedup:.0f}x faster")


if __name__ == "__main__":
    main()
