#!/usr/bin/env python3
"""Localisation tour: arrival and localisation error after each of missions/tour.yaml's 20 legs, on one localiser run.

Runs the mission ``missions/tour.yaml`` (the bedroom door opened by a stage direction, then 20
``navigate`` legs through every room and back to the operator) on the simulated robot with
sensor noise on, the robot's localiser started from the world's ``robot_start`` and never reset.
While the robot stands in each leg's ``at_<place>`` state the oracle's pose is read: the arrival
error against the leg's goal (the location's approach pose) and the localisation error (estimate
against truth). Targets: arrival within 5 cm and 5 degrees on every leg; localisation error
5 cm or less on average and 10 cm at most.

    homebot bench tour [--seeds 0-4] [--robot hsr|msr1] [--legs 20] [--jsonl]
    homebot bench tour --world generated:123 --seeds 0 [--oracle-map]

``--world`` (a name, a file or ``generated:SEED``): another home's tour, its legs made from that
home's rooms and locations by ``sim.worlds.tour`` (every hinged door opened first, each leg to a
neighbouring room, the last to the operator), on the map ``homebot map build --world W`` cached
for it (``--oracle-map``: the map rasterised from the world file instead).

Measured 2026-12-17, fifth session (``--seeds 0-4 --jsonl``, the layer re-surveyed with the SLAM
matched to both sides of each surface, skills/navigation/survey.py): HSR 99 of 100 legs within 5 cm
and 5 degrees (seed 1's coffee table: 5.02 cm, the estimate 0.39 cm off the truth there), arrival
mean 1.00-1.19 cm, max 2.07-3.25 cm elsewhere, localisation mean 0.71-0.74 cm (median 0.49-0.58 cm),
max 2.53 cm (always the office chair); MSR-1 100 of 100, arrival mean 0.88-1.12 cm, max 2.79 cm,
localisation mean 0.75-0.79 cm, max 2.51 cm.

Before (the first survey layer, whose surfaces the survey's SLAM had put 1-2 cm off): HSR: arrival
mean 2.05-2.14 cm, max 3.39-3.76 cm (always the sink), max yaw 0.58 deg, localisation mean
1.77-1.82 cm, max 3.04 cm; 330-549 s of wall per tour on a loaded 2-core machine. MSR-1: arrival
mean 1.91-2.05 cm, max 3.56-3.99 cm (the sink), max yaw 0.81 deg, localisation mean 1.73-1.77 cm,
max 3.17 cm; 163-214 s per tour. (On the 5 cm map alone the sink missed: 5.8-5.9 cm.)
"""

from __future__ import annotations

import argparse
import json
import math
import re
import statistics
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

MISSION = ROOT / "missions" / "tour.yaml"
TARGETS = {"arrival_m": 0.05, "arrival_deg": 5.0, "loc_mean_m": 0.05, "loc_max_m": 0.10}


def _seeds(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        a, sep, b = part.partition("-")
        out.extend(range(int(a), int(b) + 1) if sep else [int(a)])
    return out


def _goal(places: Any, to: str) -> tuple[float, float, float]:
    return places.start if to == "operator" and to not in places.approaches else places.approach(to)


def run_tour(robot: str = "hsr", seed: int = 0, legs: int = 20, period: float = 0.1, max_time: float = 1500.0,
             log: Any = None, world: str | None = None, use_oracle_map: bool = False,
             **backend_options: Any) -> dict[str, Any]:
    """One tour: per-leg records and the run's outcome. ``legs`` < 20 stops after that many.
    ``world`` other than the apartment: that home's tour (``sim.worlds.tour``), ``legs`` long."""
    import tempfile
    from engine.clock import SimClock
    from engine.dsl.mission import load, root_node
    from engine.runner import Runner
    from sim.backend import SimBackend
    from skills.navigation.world_data import places

    tmp = tempfile.TemporaryDirectory()
    mission = MISSION
    if world not in (None, "apartment"):
        from benchmarks._worlds import oracle_map
        from robots.localisation.maps import world_map_path
        from sim.worlds.loader import load_world
        from sim.worlds.tour import tour_mission

        spec = load_world(world, seed=seed)
        mission = Path(tmp.name) / "tour.yaml"
        mission.write_text(tour_mission(spec, legs, seed))
        backend_options["world"] = world
        if use_oracle_map:
            backend_options["map"] = oracle_map(spec, Path(tmp.name))
        elif not (mp := world_map_path(spec.path)) or not mp.is_file():
            tmp.cleanup()
            raise SystemExit(f"error: no map for {world} (looked for {mp})\n  hint: homebot map build --world {world}"
                             " (or --oracle-map)")
    mf = load(mission)
    root = root_node(mf)
    b = SimBackend(robot=robot, seed=seed, echo=None, **backend_options)
    P = places(b.world_path)
    records: list[dict[str, Any]] = []
    current: dict[str, Any] = {"log": []}
    runner: Runner | None = None

    def hook(info: Any) -> None:
        at = next((p for p in info.active if "/at_" in p), None)
        leg = next((p for p in info.active if re.search(r"/leg\d\d_", p)), None)
        if leg is not None:
            name = leg.rsplit("/", 1)[-1]
            if current.get("leg") != name:
                current.update(leg=name, t0=info.t)
        if at is not None and current.get("measured") != at:
            current["measured"] = at
            k, to = int(at.rsplit("/at_", 1)[1][:2]), current["to"][int(at.rsplit("/at_", 1)[1][:2]) - 1]
            gx, gy, gyaw = _goal(P, to)
            t = b.oracle.robot_pose()
            e = b.robot.base.pose
            records.append({"leg": k, "to": to, "arrival_m": round(math.hypot(t.x - gx, t.y - gy), 4),
                            "arrival_deg": round(abs(math.degrees((t.yaw - gyaw + math.pi) % (2 * math.pi) - math.pi)), 2),
                            "loc_m": round(math.hypot(e.x - t.x, e.y - t.y), 4),
                            "loc_deg": round(abs(math.degrees((e.yaw - t.yaw + math.pi) % (2 * math.pi) - math.pi)), 2),
                            "time_s": round(info.t - current.get("t0", info.t), 1)})
            if k >= legs and runner is not None:
                runner.cancel(f"{legs} legs done")

    seq = mf.mission.states["legs"].sequence  # type: ignore[union-attr]
    current["to"] = [c.params["to"] for c in seq if getattr(c, "skill", "") == "navigate"]
    t0 = time.monotonic()
    try:
        def keep(path: str, message: str) -> None:
            current["log"].append(f"{b.time:.1f}s {path}: {message}")
            if log is not None:
                log(current["log"][-1])

        runner = Runner(root, backend=b, clock=SimClock(period), max_time=max_time, hooks=[hook], log=keep)
        result = runner.run()
    finally:
        b.close()
        tmp.cleanup()
    done = len(records) >= legs
    return {"robot": robot, "seed": seed, "world": world or "apartment", "outcome": result.outcome if not done else "succeeded",
            "reason": result.reason, "legs": records, "log": current["log"], "wall_s": round(time.monotonic() - t0, 1),
            "sim_s": round(result.time, 1)}


def judge(run: dict[str, Any], legs: int) -> dict[str, Any]:
    recs = run["legs"]
    loc = [r["loc_m"] for r in recs]
    arr_ok = all(r["arrival_m"] <= TARGETS["arrival_m"] and r["arrival_deg"] <= TARGETS["arrival_deg"] for r in recs)
    out = {"seed": run["seed"], "robot": run["robot"], "legs_done": len(recs), "legs": legs,
           "arrival_max_m": max((r["arrival_m"] for r in recs), default=None),
           "arrival_mean_m": round(statistics.mean(r["arrival_m"] for r in recs), 4) if recs else None,
           "arrival_max_deg": max((r["arrival_deg"] for r in recs), default=None),
           "loc_mean_m": round(statistics.mean(loc), 4) if loc else None, "loc_max_m": max(loc, default=None)}
    out["ok"] = bool(len(recs) >= legs and arr_ok and out["loc_mean_m"] <= TARGETS["loc_mean_m"]
                     and out["loc_max_m"] <= TARGETS["loc_max_m"])
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="homebot bench tour", description=__doc__.split("\n")[0],
                                 epilog="examples:\n  homebot bench tour --seeds 0-4 --robot msr1\n"
                                        "  homebot bench tour --world generated:123 --seeds 0 --legs 6 --oracle-map",
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="0-4", help="seed range, e.g. 0-4 or 1,5,9")
    ap.add_argument("--robot", choices=["hsr", "msr1"], default="hsr")
    ap.add_argument("--legs", type=int, default=20, help="stop after this many legs (default all 20)")
    ap.add_argument("--jsonl", action="store_true", help="one JSON line per leg and per seed")
    from benchmarks._worlds import add_world_option

    add_world_option(ap)
    ap.add_argument("--oracle-map", action="store_true",
                    help="localise and plan on the map rasterised from the world file (ground truth, doors open) "
                         "instead of the one `homebot map build --world WORLD` cached (not for the apartment)")
    args = ap.parse_args(argv)
    try:
        seeds = _seeds(args.seeds)
    except ValueError:
        print(f"error: --seeds {args.seeds!r} is not a range like 0-4", file=sys.stderr)
        return 1
    from rich.console import Console
    from rich.table import Table

    con = Console()
    summaries = []
    for seed in seeds:
        run = run_tour(args.robot, seed, args.legs, world=args.world, use_oracle_map=args.oracle_map)
        s = judge(run, args.legs)
        summaries.append(s)
        if args.jsonl:
            for r in run["legs"]:
                print(json.dumps({"seed": seed, "robot": args.robot, **r}), flush=True)
            print(json.dumps({"summary": True, **s, "outcome": run["outcome"], "wall_s": run["wall_s"],
                              "log": run["log"][-4:]}), flush=True)
            continue
        for line in run["log"][-4:] if run["outcome"] != "succeeded" else []:
            con.print(f"[dim]{line}[/]")
        t = Table(title=f"tour, {args.world}, {args.robot}, seed {seed}: {run['outcome']} ({run['reason']}), "
                        f"{run['sim_s']} s simulated, {run['wall_s']} s wall")
        for c in ("leg", "to", "arrival (cm)", "arrival (deg)", "loc error (cm)", "loc error (deg)", "time (s)"):
            t.add_column(c)
        for r in run["legs"]:
            bad = r["arrival_m"] > TARGETS["arrival_m"] or r["arrival_deg"] > TARGETS["arrival_deg"]
            t.add_row(str(r["leg"]), r["to"], f"[{'red' if bad else 'green'}]{100 * r['arrival_m']:.1f}[/]",
                      f"{r['arrival_deg']:.1f}", f"[{'red' if r['loc_m'] > TARGETS['loc_max_m'] else 'green'}]"
                      f"{100 * r['loc_m']:.1f}[/]", f"{r['loc_deg']:.1f}", f"{r['time_s']:.0f}")
        con.print(t)
    if args.jsonl:
        return 0
    t = Table(title=f"tour, {args.world}, {args.robot}, seeds {args.seeds}: judged by the oracle after every leg")
    for c in ("seed", "legs", "arrival mean / max (cm)", "arrival max (deg)", "loc mean (cm)", "loc max (cm)", "ok"):
        t.add_column(c)
    for s in summaries:
        f = lambda v, k=100: "-" if v is None else f"{k * v:.1f}"  # noqa: E731
        t.add_row(str(s["seed"]), f"{s['legs_done']}/{s['legs']}", f"{f(s['arrival_mean_m'])} / {f(s['arrival_max_m'])}",
                  f(s["arrival_max_deg"], 1), f(s["loc_mean_m"]), f(s["loc_max_m"]),
                  "[green]yes[/]" if s["ok"] else "[red]no[/]")
    t.caption = (f"targets: arrival <= {100 * TARGETS['arrival_m']:.0f} cm and {TARGETS['arrival_deg']:.0f} deg on every leg, "
                 f"localisation error mean <= {100 * TARGETS['loc_mean_m']:.0f} cm, max <= {100 * TARGETS['loc_max_m']:.0f} cm")
    con.print(t)
    return 0


if __name__ == "__main__":
    sys.exit(main())
