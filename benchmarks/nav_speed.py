#!/usr/bin/env python3
"""Grid planner speed on the MovingAI room maps, beside the peers, in one run.

For each of 8room_000, 16room_000 and 32room_000 it takes the "spread50" scenarios (50 spread
evenly over the file, the same pick as ``shared/benchmarks/peers/astar_peers.py``), runs

* homebot's exact planner (ALT A*, octile, no corner cutting) and its hierarchical HPA* planner,
* the peers of ``astar_peers.py`` (imported from the shared folder, not copied): plain-Python
  heapq A*, tcod's C pathfinder, scipy's C Dijkstra,

and prints median and p90 milliseconds per query, the number of optimal lengths (within 1e-3)
and the mean/max length ratio against the optimum. Setup (graph building, landmarks, clusters)
is reported separately, as the peers' script does.

    python benchmarks/nav_speed.py [--shared ../shared] [--k 50] [--peers py_astar,tcod_graph,scipy_dijkstra]
                                     [--cluster 32] [--jsonl]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from skills.navigation.astar import GridAStar, path_cost  # noqa: E402
from skills.navigation.hierarchical import HierarchicalPlanner  # noqa: E402
from skills.navigation.movingai import load_map, load_scen, spread  # noqa: E402

MAPS = ("8room_000", "16room_000", "32room_000")


def _peers_module(shared: Path):
    path = shared / "benchmarks" / "peers" / "astar_peers.py"
    if not path.is_file():
        return None
    spec = importlib.util.spec_from_file_location("astar_peers", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


def measure(name: str, setup_ms: float, query, free: np.ndarray, sel) -> dict:
    times, ratios, n_exact, invalid = [], [], 0, 0
    for s in sel:
        sp, gp = (s.start[1], s.start[0]), (s.goal[1], s.goal[0])
        t0 = time.perf_counter()
        cells = query(sp, gp)
        times.append((time.perf_counter() - t0) * 1e3)
        if cells is None:
            invalid += 1
            continue
        length, ok = path_cost([tuple(map(int, c)) for c in cells], free)
        ok = ok and tuple(cells[0]) == sp and tuple(cells[-1]) == gp
        invalid += not ok
        n_exact += abs(length - s.optimal) <= 1e-3
        ratios.append(length / s.optimal if s.optimal > 0 else 1.0)
    return dict(planner=name, n=len(times), setup_ms=round(setup_ms, 1),
                median_ms=round(statistics.median(times), 3), p90_ms=round(float(np.percentile(times, 90)), 3),
                n_exact=n_exact, ratio_mean=round(statistics.fmean(ratios), 5), ratio_max=round(max(ratios), 5),
                invalid=invalid)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--shared", type=Path, default=ROOT.parent / "shared")
    ap.add_argument("--k", type=int, default=50)
    ap.add_argument("--maps", default=",".join(MAPS))
    ap.add_argument("--peers", default="py_astar,tcod_graph,scipy_dijkstra")
    ap.add_argument("--cluster", type=int, default=32,
                    help="HPA* cluster side in cells (32 lines up with the room walls of these maps; try 30)")
    ap.add_argument("--jsonl", action="store_true")
    args = ap.parse_args()
    data = args.shared / "benchmarks" / "movingai"
    if not data.is_dir():
        print(f"no MovingAI data under {data}", file=sys.stderr)
        return 1
    peers = _peers_module(args.shared)
    rows = []
    for m in args.maps.split(","):
        free = load_map(data / f"{m}.map")
        sel = spread(load_scen(data / f"{m}.map.scen"), args.k)
        t0 = time.perf_counter()
        ex = GridAStar(free)
        t1 = time.perf_counter()
        hp = HierarchicalPlanner(free, cluster=args.cluster)
        t2 = time.perf_counter()
        results = [
            measure("homebot exact (ALT A*)", (t1 - t0) * 1e3, lambda s, g: getattr(ex.plan(s, g), "cells", None), free, sel),
            measure("homebot hierarchical (HPA*)", (t2 - t1) * 1e3, lambda s, g: getattr(hp.plan(s, g), "cells", None), free, sel),
        ]
        if peers is not None:
            for name in [p for p in args.peers.split(",") if p]:
                try:
                    setup, q, _info = peers.PEERS[name](free)
                except ImportError as exc:
                    print(f"peer {name} skipped: {exc}", file=sys.stderr)
                    continue
                results.append(measure(f"peer {name}", setup, lambda s, g, q=q: q(s, g)[0], free, sel))
        for r in results:
            r["map"] = m
            rows.append(r)
            if args.jsonl:
                print(json.dumps(r), flush=True)
    if not args.jsonl:
        print(f"{'map':<11} {'planner':<30} {'median ms':>9} {'p90 ms':>8} {'setup ms':>9} {'exact':>6} {'len ratio mean/max':>19}")
        for r in rows:
            print(f"{r['map']:<11} {r['planner']:<30} {r['median_ms']:>9.2f} {r['p90_ms']:>8.2f} {r['setup_ms']:>9.0f} "
                  f"{r['n_exact']:>3}/{r['n']:<2} {r['ratio_mean']:>9.4f}/{r['ratio_max']:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
