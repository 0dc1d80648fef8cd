"""Cost of recording: a mission's wall time without and with ``--mcap`` (camera images at 5 Hz).

For each seed, ``missions/smoke.yaml`` runs on the sim backend twice in one process - once plain,
once recording everything (``/tf`` every link, ``/scan``, ``/map``, ``/camera/color``,
``/camera/depth`` and ``/camera/calibration`` at ``--image-hz``, states, log) to an MCAP file - in alternating order so the
machine's load hits both alike. Each pair is judged from the world's truth: the recorded run must
end with the robot where the plain run left it (``backend.oracle``), i.e. recording changed
nothing the robot did. Prints both wall times, the overhead, and the target (issue 12: <= 10 %),
and the main process's CPU seconds (the images are rendered and encoded by a worker process with
its own copy of the world, sim/render_worker.py: on a loaded machine wall time hides who paid).

  homebot bench recording_cost --seeds 0-1
  homebot bench recording_cost --seeds 0-0 --image-hz 2
  homebot bench recording_cost --seeds 0-0 --image-scale 1     # full-size 640x480 images
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = 0.10


def parse_seeds(text: str) -> list[int]:
    a, _, b = text.partition("-")
    lo, hi = int(a), int(b or a)
    if hi < lo:
        raise SystemExit(f"--seeds {text}: the range is empty")
    return list(range(lo, hi + 1))


def one(seed: int, mcap: Path | None, image_hz: float, image_scale: float = 0.5) -> dict:
    from engine.dsl.mission import global_blackboard, load, root_node
    from engine.runner import Runner
    from sim.backend import SimBackend

    backend = SimBackend("hsr", world="apartment", seed=seed, echo=None)
    mf = load(ROOT / "missions" / "smoke.yaml")
    runner = Runner(root_node(mf), backend=backend, blackboard=global_blackboard(mf), max_time=120.0)
    rec = None
    if mcap is not None:
        from engine.recording import Recorder, attach

        rec = attach(runner, Recorder(mcap, image_hz=image_hz, image_scale=image_scale), backend)
    t0, c0 = time.perf_counter(), time.process_time()
    result = runner.run()
    if rec is not None:
        rec.close()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    p = backend.oracle.robot_pose()
    counts = dict(rec.counts) if rec is not None else {}
    workers = [getattr(c, "worker", None) for c in (rec.collectors if rec is not None else [])]
    worker_cpu = sum(w.cpu or 0.0 for w in workers if w is not None)
    worker_start = sum(w.startup_cpu or 0.0 for w in workers if w is not None)
    backend.close()
    return {"wall": wall, "cpu": cpu, "worker_cpu": worker_cpu, "worker_start": worker_start, "sim": result.time, "ok": result.succeeded, "pose": (p.x, p.y, p.yaw), "counts": counts}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="0-1", help="seed range A-B (default 0-1)")
    ap.add_argument("--image-hz", type=float, default=5.0, help="camera image rate of the recording (default 5)")
    ap.add_argument("--image-scale", type=float, default=0.5,
                    help="recorded image size relative to the camera's (default 0.5, as `homebot run --mcap`)")
    args = ap.parse_args(argv)
    plain_total = rec_total = plain_cpu = rec_cpu = worker_cpu = 0.0
    same = 0
    seeds = parse_seeds(args.seeds)
    with tempfile.TemporaryDirectory() as tmp:
        for i, seed in enumerate(seeds):
            path = Path(tmp) / f"s{seed}.mcap"
            order = [None, path] if i % 2 == 0 else [path, None]
            runs = {("rec" if m else "plain"): one(seed, m, args.image_hz, args.image_scale) for m in order}
            plain, rec = runs["plain"], runs["rec"]
            d = math.dist(plain["pose"][:2], rec["pose"][:2])
            unchanged = d < 1e-6 and plain["ok"] == rec["ok"] and abs(plain["sim"] - rec["sim"]) < 1e-9
            same += unchanged
            plain_total += plain["wall"]
            rec_total += rec["wall"]
            plain_cpu += plain["cpu"]
            rec_cpu += rec["cpu"]
            worker_cpu += rec["worker_cpu"]
            images = rec["counts"].get("/camera/color", 0)
            print(f"seed {seed}: plain {plain['wall']:.2f} s, recording {rec['wall']:.2f} s "
                  f"(+{100 * (rec['wall'] / plain['wall'] - 1):.1f} %); main-process CPU {plain['cpu']:.2f} s plain, "
                  f"{rec['cpu']:.2f} s recording, render worker {rec['worker_cpu']:.2f} s ({rec['worker_start']:.2f} s of it its start); {rec['sim']:.2f} s simulated, {images} images, "
                  f"{path.stat().st_size / 1e6:.1f} MB; same end pose as without recording: "
                  f"{'yes' if unchanged else f'NO ({d:.4f} m apart)'}", flush=True)
    overhead = rec_total / plain_total - 1
    verdict = "meets" if overhead <= TARGET else "MISSES"
    print(f"recording cost over {len(seeds)} seed(s) at {args.image_hz:g} Hz images (scale {args.image_scale:g}): plain {plain_total:.2f} s, "
          f"recording {rec_total:.2f} s, overhead {100 * overhead:.1f} % (target <= {100 * TARGET:.0f} %: {verdict}); "
          f"runs unchanged by recording: {same}/{len(seeds)}; main-process CPU: plain {plain_cpu:.2f} s, "
          f"recording {rec_cpu:.2f} s (+{100 * (rec_cpu / plain_cpu - 1):.1f} %); render worker {worker_cpu:.2f} s "
          f"(its own process: on a free core it keeps pace when it needs less CPU than the run)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
