"""Map building from belief: the built map and the robot's final estimate scored against the simulator's truth.

Runs the pipeline of ``homebot map build`` (frontier exploration, ICP-based SLAM on noisy
odometry, IMU and lidar, hinged doors opened for the build, the map closed at doorways to
outside) once per seed and judges each episode from the world's truth (``backend.oracle``):

* map agreement with the physics' occupancy at the lidar's height
  (:func:`skills.navigation.mapping.map_agreement`): occupied precision, surface recall, free
  cells truly free;
* the final pose estimate against the true pose;
* every approach pose of the world reachable from the start on the built map.

``--out FILE.yaml`` writes the first seed's map (and its doors file), so the shipped map is the
one this benchmark scored. ``--no-scan-matching`` maps on dead reckoning alone, for comparison.
Run: ``homebot bench map_build --world lab --seeds 0-1``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time

TARGETS = {"precision": 0.75, "recall": 0.95, "free": 0.97, "pose_m": 0.05, "reachable": 0.9}


def _seeds(text: str) -> list[int]:
    a, _, b = text.partition("-")
    return list(range(int(a), int(b or a) + 1))


def episode(world: str, robot: str, seed: int, budget: float, scan_matching: bool, out: str | None,
            resolution: float = 0.05) -> dict:
    from sim.backend import SimBackend
    from skills.navigation.cli_map import build_map
    from skills.navigation.doors import save_doors
    from skills.navigation.limits import BaseLimits
    from skills.navigation.mapio import save_map
    from skills.navigation.mapping import map_agreement
    from skills.navigation.planner import NavPlanner
    from skills.navigation.world_data import places

    t0 = time.perf_counter()
    b = SimBackend(robot, world=world, seed=seed, echo=None)
    try:
        grid, doors, rep = build_map(b, robot, resolution=resolution, budget=budget, scan_matching=scan_matching)
        truth = b.oracle.occupancy_slice(grid.origin[:2], grid.resolution, grid.shape)
        a = map_agreement(grid, truth)
        t = b.oracle.robot_pose()
        x, y, yaw = rep.pose
        P = places(b.world_path)
    finally:
        b.close()
    lim = BaseLimits.for_robot(robot)
    planner = NavPlanner(grid, lim.radius + 0.02)
    ok, missing = 0, []
    for name, (gx, gy, _) in P.approaches.items():
        try:
            planner.plan(rep.start[:2], (gx, gy))
            ok += 1
        except Exception:  # noqa: BLE001 - GoalError: unreachable on this map
            missing.append(name)
    if out:
        from skills.navigation.cli_map import save_surfaces

        path = save_map(grid, out)
        save_doors(doors, path)
        save_surfaces(rep, grid, path, doors)
    return {**a, "pose_m": math.hypot(x - t.x, y - t.y), "pose_deg": abs(math.degrees(math.remainder(yaw - t.yaw, 2 * math.pi))),
            "reachable": ok / max(len(P.approaches), 1), "missing": missing, "matched": rep.matched / max(rep.scans, 1),
            "sim": rep.sim_time, "wall": time.perf_counter() - t0}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="examples:\n  homebot bench map_build --world lab --seeds 0-1\n"
                                        "  homebot bench map_build --world apartment --seeds 0 --out /tmp/apartment.yaml")
    ap.add_argument("--world", default="apartment", help="world (default apartment)")
    ap.add_argument("--robot", default="hsr", help="hsr (default) or msr1")
    ap.add_argument("--seeds", default="0", help="seeds A-B (default 0)")
    ap.add_argument("--budget", type=float, default=600.0, help="simulated seconds of exploring at most")
    ap.add_argument("--no-scan-matching", action="store_true", help="dead reckoning alone (no ICP), for comparison")
    ap.add_argument("--out", default=None, help="write the first seed's map here (.yaml + .pgm + .doors.yaml)")
    ap.add_argument("--resolution", type=float, default=0.05, help="metres per cell (default 0.05)")
    args = ap.parse_args(argv)
    from rich.console import Console
    from rich.table import Table

    rows = []
    for k, seed in enumerate(_seeds(args.seeds)):
        rows.append((seed, episode(args.world, args.robot, seed, args.budget, not args.no_scan_matching,
                                   args.out if k == 0 else None, args.resolution)))
    t = Table(title=f"map build from belief: {args.world}, {args.robot}, "
                    f"{'dead reckoning' if args.no_scan_matching else 'ICP SLAM'}, seeds {args.seeds}")
    for col in ("seed", "precision", "recall", "free", "pose error", "approaches reachable", "ICP matched",
                "sim s", "wall s"):
        t.add_column(col)
    good = 0
    for seed, r in rows:
        ok = all(r[k] >= TARGETS[k] for k in ("precision", "recall", "free", "reachable")) and r["pose_m"] <= TARGETS["pose_m"]
        good += ok
        t.add_row(str(seed), f"{r['precision']:.3f}", f"{r['recall']:.3f}", f"{r['free']:.3f}",
                  f"{r['pose_m']:.3f} m {r['pose_deg']:.2f} deg",
                  f"{100 * r['reachable']:.0f} %" + (f" (not: {', '.join(r['missing'])})" if r["missing"] else ""),
                  f"{100 * r['matched']:.0f} %", f"{r['sim']:.0f}", f"{r['wall']:.0f}")
    Console(width=180).print(t)
    print(f"{good}/{len(rows)} episodes meet every target (precision >= {TARGETS['precision']}, recall >= "
          f"{TARGETS['recall']}, free >= {TARGETS['free']}, pose error <= {TARGETS['pose_m']} m, approaches "
          f"reachable >= {100 * TARGETS['reachable']:.0f} %)")
    return 0 if good == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
