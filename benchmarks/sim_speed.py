"""Speed of the simulated home: smoke-mission real-time factor, RGB-D frame time per renderer, lidar scan.

Measures, on this machine:
* the real-time factor (simulated seconds per wall second) of ``missions/smoke.yaml`` on the sim
  backend, with cameras off and with the robot's main camera rendering 640x480 RGB-D every tick;
* the time of one 640x480 RGB-D frame per renderer (EGL plugin, TinyRenderer);
* the time of one lidar scan (HSR: 721 beams in one rayTestBatch);
* the world's physics steps per second with the robot standing (240 Hz steps).

Targets (issue 5): RTF >= 10 with cameras off; 640x480 RGB-D <= 20 ms.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def smoke_rtf(robot: str, world: str, camera: bool) -> dict:
    from engine.dsl.mission import global_blackboard, load, root_node
    from engine.runner import Runner
    from sim.backend import SimBackend

    backend = SimBackend(robot, world=world, echo=None)
    mf = load(ROOT / "missions" / "smoke.yaml")
    hooks = [lambda info: backend.robot.camera.capture()] if camera else []
    runner = Runner(root_node(mf), backend=backend, blackboard=global_blackboard(mf), max_time=120.0, hooks=hooks)
    t0 = time.perf_counter()
    result = runner.run()
    wall = time.perf_counter() - t0
    backend.close()
    return {"robot": robot, "camera_every_tick": camera, "succeeded": result.succeeded, "sim_s": round(result.time, 2),
            "wall_s": round(wall, 3), "rtf": round(result.time / wall, 1)}


def frame_times(egl: bool, n: int = 30) -> dict:
    from sim.backend import SimBackend

    b = SimBackend("hsr", world="apartment", echo=None, egl=egl)
    cam = b.robot.camera
    cam.capture()  # the first frame builds the renderer's caches
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        cam.capture()
        times.append(time.perf_counter() - t0)
    name = b.renderer_name
    b.close()
    return {"renderer": name, "frame_ms_median": round(1000 * statistics.median(times), 1), "frame_ms_max": round(1000 * max(times), 1)}


def reference_frame_ms(n: int = 20) -> dict:
    """PyBullet alone, plane + R2D2, 640x480 through EGL: the machine's baseline under its load."""
    import pkgutil

    import pybullet as pb
    import pybullet_data
    from pybullet_utils.bullet_client import BulletClient

    from sim.world import quiet_stdout

    with quiet_stdout():
        pc = BulletClient(pb.DIRECT)
        egl = pkgutil.get_loader("eglRenderer")
        ok = egl is not None and pc.loadPlugin(egl.get_filename(), "_eglRendererPlugin") >= 0
        pc.setAdditionalSearchPath(pybullet_data.getDataPath())
        pc.loadURDF("plane.urdf")
        pc.loadURDF("r2d2.urdf", [0, 0, 0.5])
        view = pb.computeViewMatrix([2, 2, 1], [0, 0, 0.5], [0, 0, 1])
        proj = pb.computeProjectionMatrixFOV(45, 4 / 3, 0.1, 10)
        renderer = pb.ER_BULLET_HARDWARE_OPENGL if ok else pb.ER_TINY_RENDERER
        pc.getCameraImage(640, 480, view, proj, renderer=renderer)
        times = []
        for _ in range(n):
            t0 = time.perf_counter()
            pc.getCameraImage(640, 480, view, proj, renderer=renderer, flags=pb.ER_NO_SEGMENTATION_MASK)
            times.append(time.perf_counter() - t0)
        pc.disconnect()
    return {"reference": "plane+r2d2 640x480", "renderer": "egl" if ok else "tiny", "frame_ms_median": round(1000 * statistics.median(times), 1)}


def lidar_and_physics(n: int = 200) -> dict:
    from sim.backend import SimBackend

    b = SimBackend("hsr", world="apartment", echo=None)
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        b.robot.lidar.scan()
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    ticks = 100
    for _ in range(ticks):
        b.step(0.05)
    wall = time.perf_counter() - t0
    b.close()
    return {"lidar_beams": 721, "lidar_ms_median": round(1000 * statistics.median(times), 2),
            "idle_tick_ms": round(1000 * wall / ticks, 2), "idle_rtf": round(ticks * 0.05 / wall, 1),
            "physics_steps_per_s": round(ticks * 12 / wall)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="apartment")
    ap.add_argument("--json", action="store_true", help="one JSON object per line")
    args = ap.parse_args()
    rows = [{"cpus": os.cpu_count(), "load_avg": round(os.getloadavg()[0], 2)}]
    for robot in ("hsr", "msr1"):  # the smoke mission's poses are the apartment's hallway
        rows.append({"world": args.world, **smoke_rtf(robot, args.world, camera=False)})
    rows.append({"world": args.world, **smoke_rtf("hsr", args.world, camera=True)})
    rows.append({"load_avg_after": round(os.getloadavg()[0], 2)})
    rows.append(reference_frame_ms())
    rows.append(frame_times(egl=True))
    rows.append(frame_times(egl=False, n=10))
    rows.append(lidar_and_physics())
    for row in rows:
        print(json.dumps(row) if args.json else "  ".join(f"{k}={v}" for k, v in row.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
