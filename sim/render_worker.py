"""Camera images and laser scans for a recording, made in a worker process off the sim's thread.

Rendering a 640x480 RGB-D frame, putting it through the camera's noise model and encoding it as
JPEG and 16-bit PNG costs 50-100 ms of CPU, a lidar ray cast about 6 ms; done on the main thread
at 5 Hz (images) and 10 Hz (scans) they more than doubled a mission's wall time.
:class:`RenderWorker` instead keeps a second PyBullet DIRECT client of the *same* world in a
child process (built from the same world spec and robot URDF in the same order, so body ids
match). At a capture instant the main process only reads a state snapshot (every body's base
pose and joint positions, the sensors' true poses and their noise streams' states: a fraction of
a millisecond) and queues it; the worker poses its copy of the world, renders or casts, applies
the same noise models from those stream states, encodes, and sends the bytes back. So the
recording shows what the sensors would have read at that simulated time, noise included, and
nothing in the simulation is read in a way that changes it (no render or ray cast in the main
client, no draw from its noise streams): a run is the same recorded or not.

A sender thread writes the snapshots to the pipe and a receiver thread takes the answers off it
(neither side blocks the run); :meth:`RenderWorker.ready` hands finished captures to the
recorder on the run's thread, :meth:`RenderWorker.close` waits for the last ones.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import queue
import threading
import time
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Frame:
    """One capture instant's results (simulated time ``t``): the camera's encoded images (optical
    frame id, JPEG colour, 16-bit PNG depth in mm) and/or the lidar's ranges (laser frame id)."""

    t: float
    image: tuple[str, bytes, bytes] | None = None
    scan: tuple[str, np.ndarray] | None = None


def snapshot(pc: Any) -> list[tuple[Any, Any, list[float]]]:
    """Every body's base pose and joint positions: all the worker needs to pose its copy."""
    out = []
    for bid in range(pc.getNumBodies()):
        pos, orn = pc.getBasePositionAndOrientation(bid)
        n = pc.getNumJoints(bid)
        q = [s[0] for s in pc.getJointStates(bid, range(n))] if n else []
        out.append((pos, orn, q))
    return out


def pose_copy(pc: Any, bodies: list[tuple[Any, Any, list[float]]]) -> None:
    """Put a copy of the world into the state of a :func:`snapshot` (body ids match)."""
    for bid, (pos, orn, q) in enumerate(bodies):
        pc.resetBasePositionAndOrientation(bid, pos, orn)
        for j, v in enumerate(q):
            pc.resetJointState(bid, j, v)


def build_copy(world: Any, people: bool, urdf: str, egl: bool) -> tuple[Any, int]:
    """A new PyBullet DIRECT client holding a copy of a sim backend's world, built in the calling
    thread (its GL context works there): the renderer first, then the world, then the robot, as
    :class:`sim.backend.SimBackend` builds them, so body ids match. Returns (client, renderer)."""
    import pybullet as pb
    from pybullet_utils.bullet_client import BulletClient

    from sim.sensors import load_renderer
    from sim.world import SimWorld, quiet_stdout

    with quiet_stdout():
        pc = BulletClient(connection_mode=pb.DIRECT)
        renderer, _ = load_renderer(pc, prefer_egl=egl)
        built = SimWorld.build(world, pc, with_people=people)
        built.close()  # its URDF files are loaded: the temporary folder can go
        pc.loadURDF(urdf, (0, 0, 0), useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_MERGE_FIXED_LINKS)
    return pc, renderer


def _serve(requests: Any, results: Any) -> None:
    """The worker process: answers every request; a failure is reported, never a traceback."""
    try:
        _loop(requests.recv(), requests, results)
    except (EOFError, BrokenPipeError, KeyboardInterrupt):
        pass
    except Exception as exc:  # noqa: BLE001 - reported to the recorder, which captures in process
        with contextlib.suppress(Exception):
            results.send(("error", f"{type(exc).__name__}: {exc}"))


def _loop(setup: dict[str, Any], requests: Any, results: Any) -> None:
    """Build the world once, then per request: pose it, render or cast, add the noise, encode, answer."""
    from robots.recording import encode_rgbd
    from sim.sensors import ray_ranges, render
    from sim.world import quiet_stdout

    pc, renderer = build_copy(setup["world"], setup["people"], setup["urdf"], setup["egl"])
    results.send(("ready", (pc.getNumBodies(), time.process_time())))
    K, near, far, depth_range = setup["K"], setup["near"], setup["far"], setup["depth_range"]
    depth_noise, rgb_noise, lidar = setup["depth_noise"], setup["rgb_noise"], setup["lidar"]
    rng = np.random.default_rng(0)
    try:
        while True:
            msg = requests.recv()
            if msg is None:
                break
            t, bodies, cam, scan = msg
            pose_copy(pc, bodies)
            image = ranges = None
            if cam is not None:
                frame_id, T, state = cam
                rgb, depth, _ = render(pc, T, K, near, far, renderer)
                if state is not None:  # the camera's own noise stream, as it stood at the capture
                    rng.bit_generator.state = state
                if depth_noise is not None:
                    depth = depth_noise.apply(depth, rgb, setup["fx"], depth_range, rng)
                if rgb_noise is not None:
                    rgb = rgb_noise.apply(rgb, rng)
                image = (frame_id, *encode_rgbd(rgb, depth))
            if scan is not None and lidar is not None:
                frame_id, T, state = scan
                r = ray_ranges(pc, T, lidar["dirs"], lidar["range_min"], lidar["reach"])
                if lidar["noise"] is not None:
                    if state is not None:
                        rng.bit_generator.state = state
                    r = lidar["noise"].apply(r, rng, lidar["range_min"])
                ranges = (frame_id, np.asarray(r, np.float32))
            results.send(("frame", Frame(t, image, ranges)))
    finally:
        with contextlib.suppress(Exception), quiet_stdout():
            pc.disconnect()
    results.send(("closed", time.process_time()))


def _stream_state(sensor: Any) -> Any:
    """The state of a sensor's noise stream (read, never advanced), or None."""
    rng = getattr(sensor, "_rng", None)
    return rng.bit_generator.state if rng is not None else None


class RenderWorker:
    """A child process that renders and encodes one camera's frames (and casts one lidar's scans)
    for a sim backend.

    Args:
        backend: the :class:`sim.backend.SimBackend` whose world is copied.
        camera: the backend's HAL camera (a ``BelievedCamera``); frames are rendered from its true
            optical pose with its clipping planes and noise models.
        lidar: the backend's HAL lidar to cast scans for (None: images only).
        scale: image size relative to the camera's (same field of view; :attr:`intrinsics` is the
            rendered images' pinhole model). The noise models keep the camera's own focal length,
            so the depth error in metres is the full-size sensor's.
    """

    def __init__(self, backend: Any, camera: Any, scale: float = 1.0, lidar: Any = None) -> None:
        from robots.recording import scaled_intrinsics

        raw = camera.raw
        mount = raw._mount
        self.pc = backend.pc
        self.robot = backend.robot
        self.camera = raw
        self.frame_id = raw.frame_id
        self.intrinsics = scaled_intrinsics(raw.intrinsics, scale)
        self.lidar = getattr(lidar, "raw", lidar)
        lid = None
        if self.lidar is not None:
            m = self.lidar._mount
            lid = {"dirs": self.lidar._dirs, "range_min": float(m.range_min), "reach": float(self.lidar._reach),
                   "noise": self.lidar._noise}
        setup = {"world": backend.spec, "people": bool(backend.world.people), "egl": backend.renderer_name == "egl",
                 "urdf": str(backend.robot.description.urdf()), "K": self.intrinsics, "fx": raw.intrinsics.fx,
                 "near": mount.near,
                 "far": mount.far, "depth_range": tuple(mount.depth_range),
                 "depth_noise": raw._depth_noise, "rgb_noise": raw._rgb_noise, "lidar": lid}
        self.bodies = backend.pc.getNumBodies()
        self.proc: Any = None
        self.cpu: float | None = None
        self.startup_cpu: float | None = None
        """Of which: its start (interpreter, imports, building the world)."""
        """The worker process's CPU seconds, once it has closed (start-up and world build included)."""
        self._frames: queue.SimpleQueue[Frame] = queue.SimpleQueue()
        self.pending = 0
        self.error: str | None = None
        self._lock = threading.Lock()
        self._done = threading.Condition(self._lock)
        self._closed = False
        self._out: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._out.put(setup)
        # starting a Python process takes a second or more on a loaded machine: the run goes on
        # meanwhile, its snapshots waiting in the queue
        self._sender = threading.Thread(target=self._send, name="homebot-render-tx", daemon=True)
        self._sender.start()

    def _start(self) -> None:
        ctx = mp.get_context("spawn")  # never fork a process that holds a GL context and threads
        req_r, self._req = ctx.Pipe(duplex=False)
        self._res, res_w = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_serve, args=(req_r, res_w), name="homebot-render", daemon=True)
        try:
            proc.start()  # refused in a daemonic process (a multiprocessing.Pool's worker)
        finally:
            req_r.close()
            res_w.close()
        self._receiver = threading.Thread(target=self._receive, name="homebot-render-rx", daemon=True)
        self._receiver.start()
        self.proc = proc

    def _alive(self) -> bool:
        return self._sender.is_alive() if self.proc is None else self.proc.is_alive()

    def _receive(self) -> None:
        while True:
            try:
                kind, value = self._res.recv()
            except (EOFError, OSError):
                with self._done:
                    if self.pending and self.error is None:
                        self.error = "the render worker stopped"
                    self.pending = 0
                    self._done.notify_all()
                return
            if kind == "ready":
                bodies, self.startup_cpu = value
                if bodies != self.bodies:
                    self.error = f"the render worker's world has {bodies} bodies, the simulation {self.bodies}"
            elif kind == "error":
                with self._done:
                    self.error = f"the render worker failed: {value}"
                    self.pending = 0
                    self._done.notify_all()
                return
            elif kind == "frame":
                self._frames.put(value)
                with self._done:
                    self.pending -= 1
                    self._done.notify_all()
            elif kind == "closed":
                self.cpu = float(value)
                return

    def request(self, t: float, image: bool = True, scan: bool = False) -> None:
        """Capture now (simulated time ``t``): snapshot the world, the camera's and/or the lidar's
        true pose and noise stream, and queue it for the worker.

        Never blocks: a sender thread writes to the pipe (the worker may still be building its
        world, or busy; the snapshots wait in memory, a few kB each)."""
        if self._closed or self.error is not None or not (image or (scan and self.lidar is not None)):
            return
        cam = las = None
        if image:
            cam = (self.frame_id, self.camera.pose(), _stream_state(self.camera))
        if scan and self.lidar is not None:
            las = (self.lidar.frame_id, self.robot.frame_pose(self.lidar._mount.link), _stream_state(self.lidar))
        with self._done:
            self.pending += 1
        self._out.put((t, snapshot(self.pc), cam, las))

    def _send(self) -> None:
        try:
            self._start()
        except Exception as exc:  # noqa: BLE001 - no worker: the collector captures in process
            with self._done:
                self.error = f"the render worker did not start: {exc}"
                self.pending = 0
                self._done.notify_all()
            return
        while True:
            msg = self._out.get()
            try:
                self._req.send(msg)
            except (BrokenPipeError, OSError):
                with self._done:
                    self.error = self.error or "the render worker stopped"
                    self._done.notify_all()
                return
            if msg is None:
                return

    def ready(self) -> list[Frame]:
        """The frames finished since the last call (in capture order)."""
        out = []
        while True:
            try:
                out.append(self._frames.get_nowait())
            except queue.Empty:
                return out

    def close(self, timeout: float = 120.0) -> list[Frame]:
        """Wait for the frames still being rendered, stop the worker; the frames not yet handed out."""
        if not self._closed:
            self._closed = True
            with self._done:
                waited = 0.0
                while self.pending > 0 and self.error is None and waited < timeout:
                    if not self._done.wait(timeout=1.0):
                        waited += 1.0
                        if not self._alive():
                            self.error = "the render worker stopped"
            self._out.put(None)
            self._sender.join(timeout=30.0)
            if self.proc is None:  # never started: close the pipe ends it would have used
                for end in (getattr(self, "_req", None), getattr(self, "_res", None)):
                    if end is not None:
                        end.close()
            else:
                self._receiver.join(timeout=10.0)
                self.proc.join(timeout=10.0)
                if self.proc.is_alive():
                    self.proc.terminate()
                    self.proc.join(timeout=5.0)
                self._req.close()
                self._res.close()
        return self.ready()
