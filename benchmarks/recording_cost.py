"""Cost of recording: a mission's wall time and CPU seconds without and with ``--mcap`` (camera
images at 5 Hz), on the smoke mission and on a longer one.

Each *pair* runs one mission on the sim backend twice in this process - plain, and recording
everything ``homebot run --mcap`` records (``/tf`` every link, ``/truth/tf``, ``/scan``, ``/map``,
``/camera/color``, ``/camera/depth`` and ``/camera/calibration`` at ``--image-hz``, the states,
the log) - the order alternating from pair to pair, with ``--repeats`` pairs per seed, so the
load of a shared machine falls on both alike. A run is timed as ``homebot run`` spends it after
its imports: build the backend, tick the mission to its end, close the recording (its last
frames included) and the backend. The recorded run is prepared as the CLI prepares it
(``engine.recording.prepare``: the render workers' zygote, forked once per process before any GL
context exists; its fork time is added to every recorded run).

Each pair is judged from the world's truth: the recorded run must end with the robot where the
plain run left it (``backend.oracle``) after the same simulated time, i.e. recording changed
nothing the robot did.

Missions: ``smoke`` (missions/smoke.yaml, about 12 s simulated, the issue's example) and ``tour2``
(the first two legs of missions/tour.yaml: open the bedroom door, drive to the desk, then to
the hallway cabinet; navigation with the localiser, about 42 s simulated).

What it prints:

* ``render workers: forked from a zygote (its fork took N ms ...)``: how recorded runs get their
  worker (as ``homebot run --mcap``); the zygote's fork time is added to every recorded run.
* One line per pair: ``wall PLAIN -> RECORDED s (+X %)`` with its parts (``build`` the backend,
  ``ticks`` the mission, ``waiting for the last frames`` in the recorder's close: the frames
  requested but not yet rendered when the mission ended; the worker's own exit is not waited
  for), ``CPU main`` of this process (all its threads) plain -> recorded and, of it, ``the
  recorder's own`` (timed directly with thread CPU clocks), the ``render worker``'s CPU seconds
  (its own process) and how much of it was its start, the simulated time, the images and file
  size, and whether the recorded run ended where the plain one did (from the world's truth).
* ``the run's thread in the ticks, the recorder's hook left out``: CPU seconds of the thread that
  ticks the mission, plain -> recorded, without the recorder's hook (timed directly). It runs the
  same instructions in both runs (skills, physics, the robot's sensors and localiser: the runs end
  identical), so a rise here is that thread running *slower* beside the render worker (a shared
  physical core or cache, being preempted and migrated), not work the recording added; ``of it
  the backend's step`` (physics, sensors, localiser); ``the hook`` (the recorder's work in the
  ticks); ``preempted``: the thread's involuntary context switches during the ticks (getrusage).
* Under it, the worker's CPU per image by phase (``pose`` its copy of the world, ``render``,
  ``noise``, ``encode``), per scan it cast, how many scans were the robot's own (the
  localiser's, logged as taken: no cast), and its start: ``renderer`` (loading EGL, done while
  the backend is built) and ``world`` (building its copy).
* ``== MISSION``: the overhead of the summed wall times against the target (<= 10 %) and the
  spread of the pairs (min / median / max); ``CPU seconds``: main plain and recorded, plus the
  worker, as a total CPU overhead; the recorder's own CPU and the wait for the last frames as
  shares of the plain runs' CPU and wall; the ticks' CPU without the hook summed (identical work:
  its rise is the slowdown beside the worker). On an idle 2-core machine the worker has a core to
  itself and these two shares are the wall overhead; on a loaded one the worker's CPU competes
  with the mission and the wall overhead tends towards the total CPU overhead.
* ``--probe ROUNDS`` prints only: the backend's step (robot at rest) in thread CPU with a forked
  child idle, and how much slower beside it spinning in Python (no memory traffic), streaming
  64 MB of memory, and rendering + noise + encoding like the worker. On an idle machine a
  slowdown beside the spinning child means the two CPUs are not independent (a shared physical
  core): the worker's CPU then slows the run wherever the scheduler puts it.
* Last line: each mission's wall and CPU overhead. Exit status 1 if any recorded run changed
  what the robot did.

  homebot bench recording_cost --seeds 0-1 --repeats 2        # the figures reported for issue 12
  homebot bench recording_cost --seeds 0-1 --repeats 2 --missions tour2   # only the longer mission (about 3 min idle)
  homebot bench recording_cost --seeds 0-0 --repeats 2 --missions tour2 --pin   # run and worker on separate CPUs
  homebot bench recording_cost --probe 15     # does a busy second CPU slow this one? (about 30 s)
  homebot bench recording_cost --seeds 0-1
  homebot bench recording_cost --seeds 0-0 --repeats 3 --missions smoke
  homebot bench recording_cost --seeds 0-0 --missions tour2 --image-hz 2
  homebot bench recording_cost --seeds 0-0 --image-scale 1     # full-size 640x480 images
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
TARGET = 0.10
MISSIONS = ("smoke", "tour2")


def parse_seeds(text: str) -> list[int]:
    a, _, b = text.partition("-")
    lo, hi = int(a), int(b or a)
    if hi < lo:
        raise SystemExit(f"--seeds {text}: the range is empty")
    return list(range(lo, hi + 1))


def mission_file(name: str, tmp: Path) -> Path:
    """The mission file of a benchmark mission name (``tourN``: the tour's first N legs)."""
    if name == "smoke":
        return ROOT / "missions" / "smoke.yaml"
    if name.startswith("tour") and name[4:].isdigit():
        import yaml

        legs = int(name[4:])
        doc = yaml.safe_load((ROOT / "missions" / "tour.yaml").read_text())
        seq = doc["states"]["legs"]["sequence"]
        doc["states"]["legs"]["sequence"] = seq[: 2 * legs]  # each leg: navigate, then at_NN wait
        doc["name"] = f"tour{legs}"
        out = tmp / f"{name}.yaml"
        out.write_text(yaml.safe_dump(doc, sort_keys=False))
        return out
    raise SystemExit(f"unknown mission {name!r}: choose from smoke, tourN (e.g. tour2)")


def _pin(worker: Any, cpus: tuple[int, int] | None) -> None:
    """``--pin``: this process's thread on ``cpus[0]`` and the render worker on ``cpus[1]``."""
    if cpus is None:
        return
    os.sched_setaffinity(0, {cpus[0]})
    if worker is not None and worker._res_ready.wait(10.0) and worker.proc is not None:
        with contextlib.suppress(OSError):
            os.sched_setaffinity(worker.proc.pid, {cpus[1]})


def one(mission: Path, seed: int, mcap: Path | None, image_hz: float, image_scale: float, fork_s: float,
        pin: tuple[int, int] | None = None) -> dict[str, Any]:
    """One run, timed from building the backend to closing it."""
    import resource

    from engine.dsl.mission import global_blackboard, load, root_node
    from engine.runner import Runner
    from sim.backend import SimBackend

    mf = load(mission)
    t0, c0 = time.perf_counter(), time.process_time()
    if mcap is not None:
        from engine.recording import prepare

        prepare()  # as `homebot run --mcap` does before building its backend
    backend = SimBackend("hsr", world="apartment", seed=seed, echo=None)
    built = time.perf_counter()
    runner = Runner(root_node(mf), backend=backend, blackboard=global_blackboard(mf), max_time=300.0)
    rec = None
    own = 0.0  # the recorder's CPU seconds on this thread: attach, every tick's hook, close
    if mcap is not None:
        from engine.recording import Recorder, attach

        c = time.thread_time()
        rec = attach(runner, Recorder(mcap, image_hz=image_hz, image_scale=image_scale), backend)
        own += time.thread_time() - c
        tick = rec.tick

        def timed_tick(info: Any) -> None:
            nonlocal own
            c = time.thread_time()
            tick(info)
            own += time.thread_time() - c

        runner.hooks[runner.hooks.index(tick)] = timed_tick
    attach_cpu = own  # attach's part: not in the ticks
    step_cpu = 0.0  # the backend's step on this thread (physics, the robot's sensors and localiser)
    step = backend.step

    def timed_step(dt: float) -> None:
        nonlocal step_cpu
        c = time.thread_time()
        step(dt)
        step_cpu += time.thread_time() - c

    backend.step = timed_step  # type: ignore[method-assign]
    affinity = os.sched_getaffinity(0) if pin is not None else None
    workers0 = [c.worker for c in (rec.collectors if rec is not None else []) if getattr(c, "worker", None) is not None]
    _pin(workers0[0] if workers0 else None, pin)
    ru0 = resource.getrusage(resource.RUSAGE_THREAD)
    t_run = time.thread_time()
    result = runner.run()
    t_run = time.thread_time() - t_run
    ru1 = resource.getrusage(resource.RUSAGE_THREAD)
    in_ticks = own - attach_cpu  # the recorder's hook, inside the ticks
    if affinity is not None:
        os.sched_setaffinity(0, affinity)
    ran = time.perf_counter()
    if rec is not None:
        c = time.thread_time()
        rec.close()  # waits for the worker's last frames
        own += time.thread_time() - c
    closed = time.perf_counter()
    p = backend.oracle.robot_pose()
    backend.close()
    wall, cpu = time.perf_counter() - t0 + (fork_s if mcap is not None else 0.0), time.process_time() - c0
    counts = dict(rec.counts) if rec is not None else {}
    sensors = [c for c in (rec.collectors if rec is not None else []) if getattr(c, "worker", None) is not None]
    workers = [c.worker for c in sensors]
    for w in workers:  # its figures come once it has ended (the run does not wait for that)
        w.wait_closed()
    return {"wall": wall, "build": built - t0, "run": ran - built, "close": closed - ran, "cpu": cpu,
            "tick_cpu": t_run - in_ticks, "step_cpu": step_cpu, "hook_cpu": in_ticks,
            "preempted": ru1.ru_nivcsw - ru0.ru_nivcsw,
            "worker_cpu": sum(w.cpu or 0.0 for w in workers),
            "worker_start": sum(w.startup_cpu or 0.0 for w in workers),
            "own": own + sum(sum(w.thread_cpu.values()) for w in workers),
            "phases": {k: sum(w.phases.get(k, 0) for w in workers) for k in ("pose", "render", "noise", "encode", "scan",
                                                                              "images", "scans", "start_renderer",
                                                                              "start_world")},
            "started": ",".join(str(w.started) for w in workers) or "-",
            "own_scans": sum(c.own_scans for c in sensors),
            "errors": [w.error for w in workers if w.error], "sim": result.time, "ok": result.succeeded,
            "pose": (p.x, p.y, p.yaw), "counts": counts}


def probe(rounds: int) -> None:
    """``--probe``: how much the run's thread slows while another process computes on the other
    CPU. The same work (the backend's step with the robot at rest, 20 steps a sample) is timed in
    thread CPU while a forked child idles, spins in Python (registers only), streams through 64 MB
    of memory, or renders, adds the noise and encodes like the render worker; the modes in a new
    random order each round. On an idle machine a slowdown beside the *spinning* child means the
    two CPUs share a physical core (or the host's scheduling ties them): then the render worker's
    CPU slows the run however it is scheduled."""
    import multiprocessing as mp
    import random

    from sim.backend import SimBackend

    mode = mp.get_context("fork").Value("i", 0, lock=False)  # 0 idle, 1 spin, 2 memory, 3 render, 9 end
    ready = mp.get_context("fork").Value("i", 0, lock=False)
    pid = os.fork()  # before this process loads a GL driver: the child loads its own
    if pid == 0:
        code = 0
        try:
            import numpy as np

            from robots.recording import encode_rgbd, scaled_intrinsics
            from sim.sensors import render

            os.environ.setdefault("LP_NUM_THREADS", "0")
            b = SimBackend("hsr", world="apartment", seed=0, echo=None)
            cam = b.robot.head_camera.raw
            K, near, far = scaled_intrinsics(cam.intrinsics, 0.5), cam._mount.near, cam._mount.far
            buf = np.zeros(64 << 20, np.uint8)
            ready.value = 1
            while mode.value != 9:
                m = mode.value
                if m == 0:
                    time.sleep(0.001)
                elif m == 1:
                    x = 0
                    for i in range(20000):
                        x += i * i
                elif m == 2:
                    buf += 1
                else:
                    rgb, depth, _ = render(b.pc, cam.pose(), K, near, far, b.renderer)
                    encode_rgbd(cam._rgb_noise.apply(rgb, np.random.default_rng(0)), depth)
            b.close()
        except BaseException:  # noqa: BLE001 - the parent sees no ready flag and says so
            code = 1
        finally:
            os._exit(code)
    try:
        b = SimBackend("hsr", world="apartment", seed=0, echo=None)
        deadline = time.monotonic() + 60
        while not ready.value and time.monotonic() < deadline:
            time.sleep(0.05)
        if not ready.value:
            raise SystemExit("--probe: the child process did not start")
        for _ in range(20):
            b.step(0.05)
        names = {0: "idle", 1: "spinning in Python", 2: "streaming memory", 3: "rendering (the worker's loop)"}
        got: dict[int, list[float]] = {m: [] for m in names}
        for _ in range(rounds):
            order = list(names)
            random.shuffle(order)
            for m in order:
                mode.value = m
                time.sleep(0.03)
                c = time.thread_time()
                for _ in range(20):
                    b.step(0.05)
                got[m].append((time.thread_time() - c) / 20)
        b.close()
    finally:
        mode.value = 9
        os.waitpid(pid, 0)
    base = statistics.mean(got[0])
    print(f"probe ({rounds} rounds of 20 steps per mode): the backend's step {1e3 * base:.2f} ms of thread CPU with the "
          f"other process idle; beside it " + ", ".join(
              f"{names[m]} {100 * (statistics.mean(got[m]) / base - 1):+.1f} %" for m in (1, 2, 3))
          + f" (load average {os.getloadavg()[0]:.1f}: meaningful on an idle machine only)", flush=True)


def spread(values: list[float]) -> str:
    return (f"min {100 * min(values):+.1f} %, median {100 * statistics.median(values):+.1f} %, "
            f"max {100 * max(values):+.1f} %")


def measure(name: str, mission: Path, seeds: list[int], repeats: int, args: argparse.Namespace, tmp: Path,
            fork_s: float) -> dict[str, Any]:
    pairs: list[tuple[dict[str, Any], dict[str, Any]]] = []
    same = 0
    k = 0
    for seed in seeds:
        for r in range(repeats):
            path = tmp / f"{name}_s{seed}_{r}.mcap"
            order = [None, path] if k % 2 == 0 else [path, None]
            k += 1
            runs = {("rec" if m else "plain"): one(mission, seed, m, args.image_hz, args.image_scale, fork_s, args.pin)
                    for m in order}
            plain, rec = runs["plain"], runs["rec"]
            d = math.dist(plain["pose"][:2], rec["pose"][:2])
            unchanged = d < 1e-9 and plain["ok"] == rec["ok"] and abs(plain["sim"] - rec["sim"]) < 1e-9
            same += unchanged
            pairs.append((plain, rec))
            print(f"{name} seed {seed} #{r + 1} ({'plain first' if order[0] is None else 'recorded first'}): "
                  f"wall {plain['wall']:.2f} -> {rec['wall']:.2f} s ({100 * (rec['wall'] / plain['wall'] - 1):+.1f} %; "
                  f"build {plain['build']:.2f} -> {rec['build']:.2f}, ticks {plain['run']:.2f} -> {rec['run']:.2f}, "
                  f"waiting for the last frames {rec['close']:.2f}); "
                  f"CPU main {plain['cpu']:.2f} -> {rec['cpu']:.2f} s (the recorder's own {rec['own']:.2f} s), "
                  f"render worker {rec['worker_cpu']:.2f} s "
                  f"({rec['worker_start']:.2f} s of it its start, {rec['started']}); {rec['sim']:.2f} s simulated, "
                  f"{rec['counts'].get('/camera/color', 0)} images, {path.stat().st_size / 1e6:.1f} MB; "
                  f"unchanged by recording: {'yes' if unchanged else f'NO ({d:.6f} m apart)'}"
                  + (f"; worker: {'; '.join(rec['errors'])}" if rec["errors"] else ""), flush=True)
            print(f"   the run's thread in the ticks, the recorder's hook left out (the same work in both runs): "
                  f"CPU {plain['tick_cpu']:.2f} -> {rec['tick_cpu']:.2f} s ({100 * (rec['tick_cpu'] / plain['tick_cpu'] - 1):+.1f} %), "
                  f"of it the backend's step {plain['step_cpu']:.2f} -> {rec['step_cpu']:.2f} s; the hook {rec['hook_cpu']:.2f} s; "
                  f"preempted {plain['preempted']} -> {rec['preempted']} times", flush=True)
            ph = rec["phases"]
            if ph["images"]:
                print(f"   render worker per image: pose {1e3 * ph['pose'] / ph['images']:.1f} ms (all captures), "
                      f"render {1e3 * ph['render'] / ph['images']:.1f}, noise {1e3 * ph['noise'] / ph['images']:.1f}, "
                      f"encode {1e3 * ph['encode'] / ph['images']:.1f}; per scan {1e3 * ph['scan'] / max(1, ph['scans']):.1f} ms "
                      f"({ph['scans']} scans cast, {rec['own_scans']} the robot's own); its start: renderer {ph['start_renderer']:.2f} s CPU (before the "
                      f"setup came), world {ph['start_world']:.2f} s", flush=True)
    plain_wall = sum(p["wall"] for p, _ in pairs)
    rec_wall = sum(r["wall"] for _, r in pairs)
    plain_cpu = sum(p["cpu"] for p, _ in pairs)
    rec_cpu = sum(r["cpu"] for _, r in pairs)
    worker = sum(r["worker_cpu"] for _, r in pairs)
    own = sum(r["own"] for _, r in pairs)
    overhead = rec_wall / plain_wall - 1
    cpu_overhead = (rec_cpu + worker) / plain_cpu - 1
    verdict = "meets" if overhead <= TARGET else "MISSES"
    print(f"== {name}: {len(pairs)} pair(s), {pairs[0][0]['sim']:.1f} s simulated each: wall plain {plain_wall:.2f} s, "
          f"recording {rec_wall:.2f} s, overhead {100 * overhead:+.1f} % (target <= {100 * TARGET:.0f} %: {verdict}); "
          f"pairs {spread([r['wall'] / p['wall'] - 1 for p, r in pairs])}", flush=True)
    print(f"   CPU seconds: main plain {plain_cpu:.2f}, recording {rec_cpu:.2f} ({100 * (rec_cpu / plain_cpu - 1):+.1f} %) "
          f"+ render worker {worker:.2f} = {100 * cpu_overhead:+.1f} % total; runs unchanged by recording: "
          f"{same}/{len(pairs)}", flush=True)
    tp, tr = sum(p["tick_cpu"] for p, _ in pairs), sum(r["tick_cpu"] for _, r in pairs)
    sp, sr = sum(p["step_cpu"] for p, _ in pairs), sum(r["step_cpu"] for _, r in pairs)
    hook = sum(r["hook_cpu"] for _, r in pairs)
    print(f"   the run's thread in the ticks without the recorder's hook (identical work): plain {tp:.2f}, recording "
          f"{tr:.2f} s ({100 * (tr / tp - 1):+.1f} %; the backend's step {100 * (sr / sp - 1):+.1f} %); the hook "
          f"{hook:.2f} s = {100 * hook / tp:+.1f} %; preempted {sum(p['preempted'] for p, _ in pairs)} -> "
          f"{sum(r['preempted'] for _, r in pairs)} times", flush=True)
    waits = sum(r["close"] for _, r in pairs)
    print(f"   the recorder's own CPU in the main process (its hook, attach, close, the pipe threads; timed "
          f"directly, free of the run-to-run noise above): {own:.2f} s = {100 * own / plain_cpu:+.1f} % of the plain "
          f"runs' CPU; waiting for the last frames {waits:.2f} s = {100 * waits / plain_wall:+.1f} % of their wall "
          f"(with a core free for the worker, these two are the wall overhead)", flush=True)
    return {"overhead": overhead, "cpu_overhead": cpu_overhead, "same": same, "pairs": len(pairs),
            "own": own / plain_cpu}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="0-1", help="seed range A-B (default 0-1)")
    ap.add_argument("--repeats", type=int, default=1, help="pairs per seed and mission (default 1)")
    ap.add_argument("--missions", default=",".join(MISSIONS),
                    help="comma-separated: smoke, tourN (the tour's first N legs); default smoke,tour2")
    ap.add_argument("--image-hz", type=float, default=5.0, help="camera image rate of the recording (default 5)")
    ap.add_argument("--image-scale", type=float, default=0.5,
                    help="recorded image size relative to the camera's (default 0.5, as `homebot run --mcap`)")
    ap.add_argument("--probe", type=int, default=0, metavar="ROUNDS",
                    help="only measure how much the run's thread slows beside a busy process on the other CPU "
                         "(idle / spinning / streaming memory / rendering), ROUNDS rounds (e.g. 15, about 30 s)")
    ap.add_argument("--pin", action="store_true",
                    help="pin the run's thread to one CPU and the render worker to another (plain runs: the same "
                         "CPU for the run): tells a scheduler's placement from the cores' own interference")
    args = ap.parse_args(argv)
    args.pin = None
    if ap.parse_args(argv).pin:
        cpus = sorted(os.sched_getaffinity(0))
        if len(cpus) < 2:
            raise SystemExit("--pin needs two CPUs")
        args.pin = (cpus[0], cpus[-1])
    if args.repeats < 1:
        raise SystemExit("--repeats must be 1 or more")
    seeds = parse_seeds(args.seeds)
    from sim.render_worker import prefork, preload

    preload()
    if args.probe > 0:
        probe(args.probe)
        return 0  # the imports prefork does first: `homebot run` needs them for its backend anyway
    t0 = time.perf_counter()
    forked = prefork()  # what `homebot run --mcap` does once, before its backend
    fork_s = time.perf_counter() - t0
    print(f"render workers: {'forked from a zygote (its fork took ' + f'{1e3 * fork_s:.1f} ms, added to every recorded run)' if forked else 'spawned (no zygote: a GL driver is loaded or no fork)'}",
          flush=True)
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in [m.strip() for m in args.missions.split(",") if m.strip()]:
            results[name] = measure(name, mission_file(name, Path(tmp)), seeds, args.repeats, args, Path(tmp), fork_s)
    print(f"recording cost at {args.image_hz:g} Hz images (scale {args.image_scale:g}): " + "; ".join(
        f"{n} {100 * r['overhead']:+.1f} % wall, {100 * r['cpu_overhead']:+.1f} % CPU" for n, r in results.items())
        + f" (target <= {100 * TARGET:.0f} % wall on each)")
    return 0 if all(r["same"] == r["pairs"] for r in results.values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
