"""The render worker forked from the zygote (``homebot run --mcap``'s path: ``prepare`` before the
backend, in a process with no GL driver yet) renders what the robot's camera sees and casts what
its lidar reads, noise included, like the spawned one; the zygote and its workers end with the
process. Run in a fresh interpreter: this test process has loaded a GL driver long ago."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("pybullet")
pytest.importorskip("cv2")

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = r"""
import json, os
import numpy as np, cv2
from sim import render_worker as W
import sys
before = W.gl_loaded()
ok = W.prefork()
preloaded = [m for m in W.WORKER_MODULES if m not in sys.modules]  # imported before the fork
from robots.recording import encode_rgbd
from sim.backend import SimBackend
b = SimBackend("hsr", world="apartment", seed=3, echo=None)
cam, lidar = b.robot.head_camera, b.robot.lidar
b.robot.head.move_to(0.6, -0.3)
b.robot.base.command_velocity(0.2, 0.0, 0.5)
for _ in range(20):
    b.step(0.05)
worker = W.RenderWorker(b, cam, 1.0, lidar)
worker.request(b.time, image=True, scan=True)
(frame,) = worker.close()
img, scan = cam.raw.capture(), lidar.raw.scan()
b.close()
d_worker = cv2.imdecode(np.frombuffer(frame.image[2], np.uint8), cv2.IMREAD_UNCHANGED).astype(int)
d_here = cv2.imdecode(np.frombuffer(encode_rgbd(img.rgb, img.depth)[1], np.uint8), cv2.IMREAD_UNCHANGED).astype(int)
rgb = cv2.cvtColor(cv2.imdecode(np.frombuffer(frame.image[1], np.uint8), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
print(json.dumps({"gl_before": before, "prefork": ok, "not_preloaded": preloaded, "gl_after": W.gl_loaded(), "started": worker.started,
                  "error": worker.error, "startup_cpu": worker.startup_cpu, "seen": float((d_here > 0).mean()),
                  "depth_same": float((np.abs(d_worker - d_here) <= 1).mean()),
                  "rgb_diff": float(np.abs(rgb.astype(int) - img.rgb.astype(int)).mean()),
                  "scan_same": bool(np.array_equal(frame.scan[1], scan.ranges)),
                  "pids": [W._ZYGOTE.pid, worker.proc.pid]}))
"""


def _gone(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return True
    return state in ("Z", "X")  # exited (a zombie waiting for a reaper is gone for us)


@pytest.mark.skipif(not hasattr(os, "fork") or sys.platform != "linux", reason="the zygote needs fork and /proc")
def test_forked_worker_sees_what_the_sensors_see_and_ends_with_the_process() -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", SCRIPT], check=False, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    r = json.loads(out.stdout.strip().splitlines()[-1])
    assert r["gl_before"] is False and r["prefork"] is True and r["gl_after"] is True
    assert r["not_preloaded"] == []  # the zygote holds the worker's imports: no worker pays them
    assert r["started"] == "fork (warm)" and r["error"] is None and r["startup_cpu"] > 0
    assert r["seen"] > 0.5  # the camera sees the room
    assert r["depth_same"] > 0.999  # same render, same noise draws (a rounding at most)
    assert r["rgb_diff"] < 3.0  # JPEG at quality 80
    assert r["scan_same"]  # the same ray cast and range noise
    deadline = time.monotonic() + 10.0
    while not all(_gone(p) for p in r["pids"]) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert all(_gone(p) for p in r["pids"]), "the zygote or its worker outlived the process"
