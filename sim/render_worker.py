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

Start-up: a fresh interpreter (``spawn``) spends about a second of CPU importing numpy, scipy,
OpenCV, pydantic and pybullet before it builds its world, as long as a whole smoke mission. So a
recording announced before the backend is built (:func:`prefork`, called by
``engine.recording.prepare`` through ``sim.recording.prepare``) forks a *zygote*: a copy of this
process taken while it has imported everything and loaded no OpenGL driver yet (a GL driver's
threads and context do not survive a fork). Each worker is then forked from the zygote and only
builds its world (a few tenths of a second). Without a zygote (a GL driver already loaded, no
``fork``), workers are spawned as before.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import queue
import signal
import socket
import struct
import threading
import time
import weakref
from dataclasses import dataclass
from multiprocessing.connection import Connection
from multiprocessing.reduction import ForkingPickler
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Frame:
    """One capture instant's results (simulated time ``t``): the camera's encoded images (optical
    frame id, JPEG colour, 16-bit PNG depth in mm) and/or the lidar's ranges (laser frame id)."""

    t: float
    image: tuple[str, bytes, bytes] | None = None
    scan: tuple[str, np.ndarray] | None = None


_LAYOUT: weakref.WeakKeyDictionary[Any, tuple[int, list[list[int]]]] = weakref.WeakKeyDictionary()
"""Per client object: (its number of bodies, each body's joint indices). A body's joints never
change; a body added or removed changes the count, and the layout is read again."""


def snapshot(pc: Any) -> list[tuple[Any, Any, list[float]]]:
    """Every body's base pose and joint positions: all the worker needs to pose its copy.
    Called at every capture, so straight to pybullet's functions (no BulletClient indirection)."""
    import pybullet as pb

    cid = getattr(pc, "_client", None)
    if cid is None:  # not a BulletClient: its own methods
        return [(*pc.getBasePositionAndOrientation(bid),
                 [s[0] for s in pc.getJointStates(bid, range(pc.getNumJoints(bid)))] if pc.getNumJoints(bid) else [])
                for bid in range(pc.getNumBodies())]
    n = pb.getNumBodies(physicsClientId=cid)
    known = _LAYOUT.get(pc)
    if known is None or known[0] != n:
        known = _LAYOUT[pc] = (n, [list(range(pb.getNumJoints(bid, physicsClientId=cid))) for bid in range(n)])
    layout = known[1]
    base, joints = pb.getBasePositionAndOrientation, pb.getJointStates
    out = []
    for bid, idx in enumerate(layout):
        pos, orn = base(bid, physicsClientId=cid)
        out.append((pos, orn, [s[0] for s in joints(bid, idx, physicsClientId=cid)] if idx else []))
    return out


def pose_copy(pc: Any, bodies: list[tuple[Any, Any, list[float]]]) -> None:
    """Put a copy of the world into the state of a :func:`snapshot` (body ids match)."""
    for bid, (pos, orn, q) in enumerate(bodies):
        pc.resetBasePositionAndOrientation(bid, pos, orn)
        for j, v in enumerate(q):
            pc.resetJointState(bid, j, v)


def frame_ref(robot: Any, name: str) -> tuple[int, np.ndarray | None] | None:
    """Where a robot frame (a sensor's mount) sits: (its link's index, the fixed offset from that
    link when the frame was merged into it, else None), as :meth:`sim.robot.Body.frame_pose`
    reads it; None when it is not on a link (the worker is then sent the pose)."""
    try:
        if name in robot.link_ids:
            return int(robot.link_ids[name]), None
        parent, T = robot.description.fixed_transform(name)
        return int(robot.link_ids[parent]), np.asarray(T, dtype=float)
    except (AttributeError, KeyError, TypeError, ValueError):
        return None


def sensor_pose(pc: Any, body: int, ref: tuple[int, np.ndarray | None]) -> np.ndarray:
    """A sensor's true 4x4 pose in a posed copy of the world, from its :func:`frame_ref`: the
    same forward kinematics from the same base pose and joint positions as in the simulation
    (so the same floats), computed in the worker instead of the run's process."""
    from sim.parts.body import pose_matrix

    link, offset = ref
    s = pc.getLinkState(body, link, computeForwardKinematics=True)
    T = pose_matrix(s[4], s[5])
    return T if offset is None else T @ offset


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


def renderer_client(egl: bool) -> tuple[Any, int, str]:
    """A new PyBullet DIRECT client with the camera renderer loaded (EGL preferred) and, for EGL,
    a first 16x16 frame drawn the way :func:`sim.sensors.render` draws (the driver compiles that
    pass's shaders then): the part of a copy's start that does not need the world, done by a
    forked worker while the run's backend is still being built. Returns (client, renderer flag,
    renderer name).

    The first frame takes :func:`sim.sensors.render`'s single projective-texture pass: drawn the
    plugin's default way it also fills the 4096x4096 shadow map, 0.2-0.3 CPU-s on llvmpipe for a
    frame nobody sees (measured: 0.27 s against 0.005 s). Loading the plugin itself (EGL and
    llvmpipe's start, about 0.4 CPU-s) is what remains; it does not survive a fork (a worker forked
    from a process whose EGL is loaded reads back black frames), so each worker pays it."""
    import pybullet as pb
    from pybullet_utils.bullet_client import BulletClient

    from sim.sensors import _without_shadow_pass, load_renderer
    from sim.world import quiet_stdout

    with quiet_stdout():
        pc = BulletClient(connection_mode=pb.DIRECT)
        renderer, name = load_renderer(pc, prefer_egl=egl)
        if name == "egl":
            view = pb.computeViewMatrix((0, 0, 1), (1, 0, 1), (0, 0, 1))
            proj = pb.computeProjectionMatrixFOV(60, 1.0, 0.1, 10)
            pc.getCameraImage(16, 16, view, proj, renderer=renderer,
                              flags=pb.ER_NO_SEGMENTATION_MASK | pb.ER_USE_PROJECTIVE_TEXTURE,
                              **_without_shadow_pass(view, proj))
    return pc, renderer, name


def build_into(pc: Any, world: Any, people: bool, urdf: str) -> None:
    """Load a sim backend's world and robot into ``pc`` (its renderer already loaded), in
    :class:`sim.backend.SimBackend`'s order, so body ids match."""
    import pybullet as pb

    from sim.world import SimWorld, quiet_stdout

    with quiet_stdout():
        built = SimWorld.build(world, pc, with_people=people)
        built.close()
        pc.loadURDF(urdf, (0, 0, 0), useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_MERGE_FIXED_LINKS)


def _serve(requests: Any, results: Any, warm: tuple[Any, int, str] | None = None) -> None:
    """The worker process: answers every request; a failure is reported, never a traceback.
    ``warm``: a :func:`renderer_client` made before the setup arrived (a forked worker)."""
    # Ctrl-C reaches the whole process group: the run halts and closes its recording, which
    # still wants the frames in flight; the worker ends when its request pipe does.
    with contextlib.suppress(ValueError, OSError):
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        setup = requests.recv()
        if setup is not None:  # None: a warm worker nobody needed
            _loop(setup, requests, results, warm)
    except (EOFError, BrokenPipeError, KeyboardInterrupt):
        pass
    except Exception as exc:  # noqa: BLE001 - reported to the recorder, which captures in process
        with contextlib.suppress(Exception):
            results.send(("error", f"{type(exc).__name__}: {exc}"))


def _loop(setup: dict[str, Any], requests: Any, results: Any, warm: tuple[Any, int, str] | None = None) -> None:
    """Build the world once, then per request: pose it, render or cast, add the noise, encode, answer."""
    from robots.recording import encode_rgbd
    from sim.sensors import ray_ranges, render
    from sim.world import quiet_stdout

    before = time.process_time()  # a forked worker: loading its renderer (while the backend was built)
    if warm is not None and (warm[2] == "egl") == bool(setup["egl"]):
        pc, renderer, name = warm
        build_into(pc, setup["world"], setup["people"], setup["urdf"])
    else:
        if warm is not None:
            with contextlib.suppress(Exception), quiet_stdout():
                warm[0].disconnect()
        pc, renderer = build_copy(setup["world"], setup["people"], setup["urdf"], setup["egl"])
        name = "egl" if setup["egl"] else "tiny"
    results.send(("ready", (pc.getNumBodies(), time.process_time(), name)))
    K, near, far, depth_range = setup["K"], setup["near"], setup["far"], setup["depth_range"]
    depth_noise, rgb_noise, lidar = setup["depth_noise"], setup["rgb_noise"], setup["lidar"]
    rng = np.random.default_rng(0)
    cost = dict.fromkeys(("pose", "render", "noise", "encode", "scan"), 0.0)
    cost.update(images=0, scans=0, start_renderer=before, start_world=time.process_time() - before)
    clock = time.process_time

    def spent(phase: str, since: float) -> float:
        now = clock()
        cost[phase] += now - since
        return now

    try:
        while True:
            msg = _next_request(requests)
            if msg is None:
                break
            t, bodies, cam, scan = msg
            c = clock()
            pose_copy(pc, bodies)
            c = spent("pose", c)
            image = ranges = None
            if cam is not None:
                frame_id, T, state = cam
                if T is None:  # posed here, from the copy's joints (the run's process skips it)
                    T = sensor_pose(pc, setup["body"], setup["camera_ref"])
                rgb, depth, _ = render(pc, T, K, near, far, renderer)
                c = spent("render", c)
                if state is not None:  # the camera's own noise stream, as it stood at the capture
                    rng.bit_generator.state = state
                if depth_noise is not None:
                    depth = depth_noise.apply(depth, rgb, setup["fx"], depth_range, rng)
                if rgb_noise is not None:
                    rgb = rgb_noise.apply(rgb, rng)
                c = spent("noise", c)
                image = (frame_id, *encode_rgbd(rgb, depth))
                c = spent("encode", c)
                cost["images"] += 1
            if scan is not None and lidar is not None:
                frame_id, T, state = scan
                if T is None:
                    T = sensor_pose(pc, setup["body"], setup["lidar_ref"])
                r = ray_ranges(pc, T, lidar["dirs"], lidar["range_min"], lidar["reach"])
                if lidar["noise"] is not None:
                    if state is not None:
                        rng.bit_generator.state = state
                    r = lidar["noise"].apply(r, rng, lidar["range_min"])
                ranges = (frame_id, np.asarray(r, np.float32))
                c = spent("scan", c)
                cost["scans"] += 1
            results.send(("frame", Frame(t, image, ranges)))
    finally:
        with contextlib.suppress(Exception), quiet_stdout():
            pc.disconnect()
    results.send(("closed", (time.process_time(), cost)))


IDLE_POLL = (0.001, 0.02)
"""Seconds an idle worker sleeps between looks at its request pipe (see :func:`_next_request`):
the first sleep after a request, growing by half each time up to the second."""


def _next_request(requests: Any) -> Any:
    """The next request, waited for on a timer, never by sleeping in a read of the pipe.

    A process asleep in a pipe read is woken by the writer's ``write``, and Linux treats a pipe
    wake-up as synchronous: the woken task is placed on, and may preempt, the *writer's* CPU, on
    the assumption that the writer is about to wait for the answer. The run never waits, so its
    thread was descheduled in the middle of a capture request (cProfile on tour2: 212 requests,
    1.0 s of wall time inside ``write``, about 5 ms each, against ~20 us for a write that wakes
    nobody) and then shared its CPU with the worker while the other core idled, its caches refilled
    after every switch. Woken by its own timer instead, the worker wakes on the core it last ran on
    and the run's writes wake nobody. The cost: up to 20 ms of latency per frame (the frames are
    logged at their own capture times; the recorder's close may wait that much longer) and, once
    idle, 50 short wake-ups a second."""
    wait, longest = IDLE_POLL
    while not requests.poll(0):
        time.sleep(wait)
        wait = min(wait * 1.5, longest)
    return requests.recv()


@dataclass(frozen=True)
class _Pickled:
    """A message already pickled (the setup), written to the pipe as it is."""

    data: bytes


def _pipe_room(fd: int) -> int:
    """Free bytes in the pipe ``fd`` writes to (its size less what is unread); 0 if unknown."""
    try:
        import fcntl
        import termios

        unread = struct.unpack("i", fcntl.ioctl(fd, termios.FIONREAD, b"\0\0\0\0"))[0]
        return int(fcntl.fcntl(fd, fcntl.F_GETPIPE_SZ)) - int(unread)
    except (OSError, AttributeError, ImportError, ValueError):
        return 0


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
                 "depth_noise": raw._depth_noise, "rgb_noise": raw._rgb_noise, "lidar": lid,
                 "body": int(backend.robot.body), "camera_ref": frame_ref(backend.robot, mount.link),
                 "lidar_ref": frame_ref(backend.robot, self.lidar._mount.link) if self.lidar is not None else None}
        self._posed_there = (setup["camera_ref"] is not None, setup["lidar_ref"] is not None)
        """Whether the worker poses the camera / the lidar itself (else :meth:`request` sends it)."""
        self.bodies = backend.pc.getNumBodies()
        self.renderer_name = backend.renderer_name
        self.egl = bool(setup["egl"])
        self.proc: Any = None
        self.started: str | None = None
        """How the worker process was started: ``fork`` (from the zygote) or ``spawn``."""
        self.cpu: float | None = None
        self.thread_cpu: dict[str, float] = {}
        """CPU seconds of the sender thread (``tx``) and of the reaper (``rx``: the worker's last
        answers after :meth:`close`), once they have ended. Frames are read on the run's thread."""
        self.phases: dict[str, float] = {}
        """Once closed: the worker's CPU seconds per phase (pose, render, noise, encode, scan) and
        its counts of images and scans."""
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
        # pickled here, on the run's thread: the sender thread spent 90-120 ms of CPU on it while
        # the run ticked (13 ms here; the world spec is thousands of small objects)
        self._out.put(_Pickled(ForkingPickler.dumps(setup)))
        self._started = threading.Event()
        """Set once the sender thread has started the worker (or failed to)."""
        self._res_ready = threading.Event()
        """Set once the worker's result pipe exists (the sender thread starts the worker)."""
        self._ended = False
        """The worker's answers have ended (its last message, an error, or the pipe closed)."""
        self._send_lock = threading.Lock()
        """Held while a message is written to the request pipe (by the sender or :meth:`_send_now`)."""
        self._direct = False
        """Whether :meth:`request` may write to the pipe itself (the setup has been sent)."""
        # starting a Python process takes a second or more on a loaded machine: the run goes on
        # meanwhile, its snapshots waiting in the queue
        self._sender = threading.Thread(target=self._timed, args=(self._send, "tx"), name="homebot-render-tx", daemon=True)
        self._sender.start()

    def _start(self) -> None:
        forked = take_warm(self.egl)  # prepared before the backend: its renderer is loaded already
        if forked is not None:
            self.started = "fork (warm)"
        else:
            z = zygote()
            if z is not None:  # forked from the zygote: no interpreter start, no imports
                with contextlib.suppress(OSError):
                    forked = z.fork_worker(self.egl)
                    self.started = "fork"
        if forked is not None:
            self.proc, self._req, self._res = forked
            self._res_ready.set()
            return
        self.started = "spawn"
        ctx = mp.get_context("spawn")  # never fork a process that holds a GL context and threads
        req_r, self._req = ctx.Pipe(duplex=False)
        self._res, res_w = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_serve, args=(req_r, res_w), name="homebot-render", daemon=True)
        try:
            proc.start()  # refused in a daemonic process (a multiprocessing.Pool's worker)
        finally:
            req_r.close()
            res_w.close()
        self.proc = proc
        self._res_ready.set()

    def _timed(self, body: Any, name: str) -> None:
        """Run a pipe thread's body; its CPU seconds (this process's share of the worker's cost:
        pickling the snapshots, unpickling the frames) go to :attr:`thread_cpu`."""
        try:
            body()
        finally:
            self.thread_cpu[name] = time.thread_time()

    def _alive(self) -> bool:
        return self._sender.is_alive() if self.proc is None else self.proc.is_alive()

    def _pump(self, timeout: float = 0.0) -> bool:
        """Take the worker's answers waiting on the result pipe (waiting up to ``timeout`` s for
        the first), on the calling thread: the run's, each tick (:meth:`ready`) and in
        :meth:`close`, then the reaper's. No receiver thread: reading a frame costs the run a few
        tens of microseconds, a thread's wake-up and the interpreter lock's hand-over cost more.
        False once the worker's stream has ended."""
        if self._ended:
            return False
        if not self._res_ready.is_set():
            return True
        res = self._res
        try:
            wait = timeout
            while res.poll(wait):
                wait = 0.0
                kind, value = res.recv()
                if not self._handle(kind, value):
                    self._ended = True
                    return False
        except (EOFError, OSError):
            with self._done:
                if self.pending and self.error is None:
                    self.error = "the render worker stopped"
                self.pending = 0
            self._ended = True
            return False
        return True

    def _handle(self, kind: str, value: Any) -> bool:
        """One answer from the worker; False when it is the last one."""
        if kind == "ready":
            bodies, self.startup_cpu, name = value
            if bodies != self.bodies:
                self.error = f"the render worker's world has {bodies} bodies, the simulation {self.bodies}"
            elif name != self.renderer_name:
                self.error = f"the render worker draws with {name}, the simulation with {self.renderer_name}"
        elif kind == "error":
            with self._done:
                self.error = f"the render worker failed: {value}"
                self.pending = 0
            return False
        elif kind == "frame":
            self._frames.put(value)
            with self._done:
                self.pending -= 1
        elif kind == "closed":
            cpu, self.phases = value
            self.cpu = float(cpu)
            return False
        return True

    def request(self, t: float, image: bool = True, scan: bool = False) -> None:
        """Capture now (simulated time ``t``): snapshot the world, the camera's and/or the lidar's
        true pose and noise stream, and queue it for the worker.

        Never blocks: a sender thread writes to the pipe (the worker may still be building its
        world, or busy; the snapshots wait in memory, a few kB each)."""
        if self._closed or self.error is not None or not (image or (scan and self.lidar is not None)):
            return
        cam = las = None
        cam_there, lidar_there = self._posed_there
        if image:
            cam = (self.frame_id, None if cam_there else self.camera.pose(), _stream_state(self.camera))
        if scan and self.lidar is not None:
            las = (self.lidar.frame_id, None if lidar_there else self.robot.frame_pose(self.lidar._mount.link),
                   _stream_state(self.lidar))
        with self._done:
            self.pending += 1
        msg = (t, snapshot(self.pc), cam, las)
        if not self._send_now(msg):
            self._out.put(msg)

    def _send_now(self, msg: Any) -> bool:
        """Write a request to the pipe on this thread if that cannot block: the worker has its
        setup, nothing waits in the sender's queue, and the pipe has room for it. Saves the
        sender thread's wake-up per capture (its CPU and the hand-over of the interpreter lock);
        else (False) the sender thread writes it. Two requests may reach the worker out of
        order that way; each frame carries its own time."""
        if not self._direct or not self._out.empty() or not self._send_lock.acquire(blocking=False):
            return False
        try:
            if not self._out.empty():
                return False
            data = ForkingPickler.dumps(msg)
            if _pipe_room(self._req.fileno()) < len(data) + 16:  # + the length header
                return False
            self._req.send_bytes(data)
            return True
        except (OSError, ValueError):  # the sender thread meets the same error and reports it
            return False
        finally:
            self._send_lock.release()

    def _send(self) -> None:
        try:
            self._start()
        except Exception as exc:  # noqa: BLE001 - no worker: the collector captures in process
            with self._done:
                self.error = f"the render worker did not start: {exc}"
                self.pending = 0
                self._done.notify_all()
            return
        finally:
            self._started.set()
        with contextlib.suppress(Exception):  # room for a second or two of captures (Linux)
            import fcntl

            fcntl.fcntl(self._req.fileno(), fcntl.F_SETPIPE_SZ, 1 << 20)
        while True:
            msg = self._out.get()
            try:
                with self._send_lock:
                    if isinstance(msg, _Pickled):
                        self._req.send_bytes(msg.data)
                    else:
                        self._req.send(msg)
            except (BrokenPipeError, OSError):
                with self._done:
                    self.error = self.error or "the render worker stopped"
                    self._done.notify_all()
                return
            if msg is None:
                return
            self._direct = _pipe_room(self._req.fileno()) > 0  # the setup is out: requests may go direct

    def ready(self) -> list[Frame]:
        """The frames finished since the last call (in the order they came)."""
        if not self._closed:
            self._pump()
        return self._drain()

    def _drain(self) -> list[Frame]:
        out = []
        while True:
            try:
                out.append(self._frames.get_nowait())
            except queue.Empty:
                return out

    def close(self, timeout: float = 120.0, wait_exit: bool = False) -> list[Frame]:
        """Wait for the frames still being rendered, tell the worker to stop; the frames not yet
        handed out.

        The worker's own ending (disconnecting its copy of the world, EGL's teardown, then its
        CPU figures) is not waited for: nothing of the recording depends on it, and a run would
        spend it idle. A background thread takes the figures (:attr:`cpu`, :attr:`phases`) when
        they come and makes sure the process ends (:meth:`wait_closed` waits for that;
        ``wait_exit=True`` does it here)."""
        out: list[Frame] = []
        if not self._closed:
            self._closed = True
            deadline = time.monotonic() + timeout
            while self.pending > 0 and self.error is None and time.monotonic() < deadline:
                if not self._res_ready.is_set():  # the worker is still being started
                    if self._started.wait(timeout=0.5) and not self._res_ready.is_set():
                        break  # it could not be (the error says why)
                    continue
                if not self._pump(0.5):
                    break
                if self.pending > 0 and not self._alive():
                    self._pump()  # what it sent before it went
                    if self.pending > 0 and self.error is None:
                        self.error = "the render worker stopped"
            out = self._drain()
            self._out.put(None)
            self._sender.join(timeout=30.0)
            if self.proc is None:  # never started: close the pipe ends it would have used
                for end in (getattr(self, "_req", None), getattr(self, "_res", None)):
                    if end is not None:
                        end.close()
            else:
                self._reaper = threading.Thread(target=self._timed, args=(self._reap, "rx"),
                                                name="homebot-render-reap", daemon=True)
                self._reaper.start()
        if wait_exit:
            self.wait_closed()
        return out

    def _reap(self) -> None:
        """After :meth:`close`: the worker's figures, then its end (terminated if it hangs)."""
        deadline = time.monotonic() + 10.0
        while self._pump(0.5) and time.monotonic() < deadline:
            pass
        self.proc.join(timeout=10.0)
        if self.proc.is_alive():
            self.proc.terminate()
            self.proc.join(timeout=5.0)
        with contextlib.suppress(OSError):
            self._req.close()
        with contextlib.suppress(OSError):
            self._res.close()

    def wait_closed(self, timeout: float = 30.0) -> None:
        """After :meth:`close`: wait until the worker has sent its CPU figures and ended."""
        reaper = getattr(self, "_reaper", None)
        if reaper is not None:
            reaper.join(timeout=timeout)


# -- the zygote ------------------------------------------------------------------------------
GL_LIBRARIES = ("eglRenderer", "libEGL", "libGL", "swrast_dri", "libLLVM")
"""Shared objects whose presence in this process means an OpenGL driver was loaded (no fork)."""

_ZYGOTE: _Zygote | None = None
_WARM: tuple[_Forked, Connection, Connection] | None = None


def gl_loaded() -> bool:
    """Whether this process has loaded an OpenGL/EGL driver (read from ``/proc/self/maps``)."""
    try:
        maps = open("/proc/self/maps").read()  # noqa: SIM115 - one read of a virtual file
    except OSError:
        return True  # cannot tell: do not fork
    return any(name in maps for name in GL_LIBRARIES)


WORKER_MODULES = ("pybullet", "pybullet_utils.bullet_client", "cv2", "sim.backend", "sim.sensors", "sim.world",
                  "sim.parts.body", "robots.recording")
"""What a worker runs on (and unpickles its setup with). ``homebot run`` forks the zygote before
it builds its backend, i.e. before it has imported pybullet and the sim: without these imports
first every worker paid them itself (0.6-0.9 CPU-s, more than loading its renderer). The run's
process imports them a moment later anyway; none loads a GL driver (that happens when a client
loads the EGL plugin)."""


def preload() -> None:
    """Import :data:`WORKER_MODULES` in this process (the zygote's parent), each if it can be."""
    import importlib

    for name in WORKER_MODULES:
        with contextlib.suppress(ImportError):
            importlib.import_module(name)


def prefork(warm: bool = True) -> bool:
    """Fork the render workers' zygote now, if this process can still be forked safely (POSIX,
    no OpenGL driver loaded yet); True when there is one. Cheap (a fork of this process, which
    then sleeps on a socket, after importing what the workers need: :func:`preload`) and
    idempotent; the zygote ends with this process.

    ``warm``: also fork the next recording's worker now, which loads its renderer (EGL's start
    and first frame: most of a worker's start) while the backend is being built; the next
    :class:`RenderWorker` takes it (:func:`take_warm`)."""
    global _ZYGOTE, _WARM
    if _ZYGOTE is None or not _ZYGOTE.alive():
        _ZYGOTE = _WARM = None
        if os.name != "posix" or not hasattr(os, "fork") or not hasattr(socket, "send_fds"):
            return False
        preload()
        if gl_loaded():
            return False
        with contextlib.suppress(OSError):
            _ZYGOTE = _Zygote()
        if _ZYGOTE is None:
            return False
    if warm and (_WARM is None or not _WARM[0].is_alive()):
        _WARM = None
        with contextlib.suppress(OSError):
            _WARM = _ZYGOTE.fork_worker(egl=True)
    return True


def take_warm(egl: bool) -> tuple[_Forked, Connection, Connection] | None:
    """The worker :func:`prefork` started, if it is alive and loaded the renderer wanted (EGL or
    not); it is handed out once. One that does not fit is told to go."""
    global _WARM
    forked, _WARM = _WARM, None
    if forked is None:
        return None
    if egl and forked[0].is_alive():
        return forked
    with contextlib.suppress(OSError):
        forked[1].send(None)
    for end in forked[1:]:
        end.close()
    return None


def zygote() -> _Zygote | None:
    """The live zygote, or None (:func:`prefork` was not called, or could not fork)."""
    return _ZYGOTE if _ZYGOTE is not None and _ZYGOTE.alive() else None


class _Zygote:
    """A forked copy of this process that forks render workers on request. The parent sends the
    worker's two pipe ends over a Unix socket (SCM_RIGHTS) and reads back the worker's pid."""

    def __init__(self) -> None:
        ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        pid = os.fork()
        if pid == 0:  # the zygote
            code = 0
            try:
                ours.close()
                _zygote_main(theirs)
            except BaseException:  # noqa: BLE001 - a zygote never reports; the parent spawns instead
                code = 1
            finally:
                os._exit(code)
        theirs.close()
        self.pid = pid
        self.sock = ours
        self._lock = threading.Lock()

    def alive(self) -> bool:
        try:
            done, _ = os.waitpid(self.pid, os.WNOHANG)
        except ChildProcessError:
            return False
        return done == 0

    def fork_worker(self, egl: bool = True) -> tuple[_Forked, Connection, Connection]:
        """A new worker, which loads its renderer (EGL if ``egl`` and available) at once and then
        waits for its setup: (its process, the request pipe to write, the result pipe to read)."""
        req_r, req_w = os.pipe()
        res_r, res_w = os.pipe()
        try:
            with self._lock:
                socket.send_fds(self.sock, [b"e" if egl else b"t"], [req_r, res_w])
                data = b""
                while len(data) < 4:
                    chunk = self.sock.recv(4 - len(data))
                    if not chunk:
                        raise OSError("the render zygote stopped")
                    data += chunk
        except BaseException:
            for fd in (req_w, res_r):
                os.close(fd)
            raise
        finally:
            os.close(req_r)
            os.close(res_w)
        return _Forked(struct.unpack("!i", data)[0]), Connection(req_w, readable=False), Connection(res_r, writable=False)


def _zygote_main(sock: socket.socket) -> None:
    """Fork a worker per request until the parent goes (end of file on the socket)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)  # workers are reaped by the kernel
    while True:
        msg, fds, _flags, _addr = socket.recv_fds(sock, 16, 2)
        if not msg:
            return
        pid = os.fork()
        if pid == 0:  # the worker
            code = 0
            try:
                sock.close()
                signal.signal(signal.SIGCHLD, signal.SIG_DFL)
                signal.signal(signal.SIGINT, signal.SIG_IGN)
                # llvmpipe rasterises in this thread: the worker takes one core at most, never
                # the run's (same pixels; a user's own setting wins)
                os.environ.setdefault("LP_NUM_THREADS", "0")
                warm = None
                with contextlib.suppress(Exception):  # else _loop builds its client from scratch
                    warm = renderer_client(msg[:1] == b"e")
                _serve(Connection(fds[0], writable=False), Connection(fds[1], readable=False), warm)
            except BaseException:  # noqa: BLE001
                code = 1
            finally:
                os._exit(code)
        for fd in fds:
            os.close(fd)
        sock.sendall(struct.pack("!i", pid))


class _Forked:
    """A worker forked by the zygote (its grandchild): what :class:`RenderWorker` needs of a process."""

    def __init__(self, pid: int) -> None:
        self.pid = pid

    def is_alive(self) -> bool:
        try:
            os.kill(self.pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True
        return True

    def join(self, timeout: float | None = None) -> None:
        end = time.monotonic() + (timeout if timeout is not None else 1e9)
        while self.is_alive() and time.monotonic() < end:
            time.sleep(0.01)

    def terminate(self) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.kill(self.pid, signal.SIGTERM)
