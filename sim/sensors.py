"""Simulated sensors from the robots' own mounts: RGB-D cameras, the 2-D lidar, wrist F/T.

Cameras render with PyBullet's EGL plugin when it loads (headless OpenGL; about 12-15 ms for
640x480 RGB-D of the apartment on Mesa's software driver here, without shadows) and with the
built-in TinyRenderer otherwise (about 100 ms); the choice is logged once per process. The
plugin's GL context works only in the thread that built the world; a render from another thread
is drawn in that thread's copy of the world (:class:`_Egl`; the REPL builds its backend in one
thread and ticks it in another: its frames were black). Depth is linearised from the z-buffer to metres
along the optical axis (``far*near/(far-(far-near)*d)``); pixels beyond the camera's far plane
are ``nan``. Segmentation masks are never part of a capture: only :class:`Oracle` hands them out,
so perception code cannot use ground truth by accident.

The lidar casts its beams in one ``rayTestBatch`` from the laser link's pose.

Every reading then goes through the sensor's noise model (``sim/noise.py``: the lidar's range
noise, the structured-light depth error and missing pixels, RGB noise, the F/T sensor's noise
and drift), seeded per sensor from the world seed; with ideal sensors the models are None and
the readings are the simulator's exact values.
"""

from __future__ import annotations

import contextlib
import logging
import math
import pkgutil
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np
import pybullet as pb

from robots.hal import CameraIntrinsics, LaserScan, RGBDImage, Wrench
from sim.noise import DepthNoise, LidarNoise, RgbNoise, WrenchNoise, WrenchNoiseState
from sim.parts.body import Body, pose_matrix
from sim.quiet import c_output_silenced

__all__ = ["SimCamera", "SimForceTorque", "SimLidar", "linear_depth", "load_renderer", "pose_matrix", "ray_ranges",
           "render"]

log = logging.getLogger("homebot.sim")
_LOGGED = False


@dataclass
class _Egl:
    """The EGL plugin of one client and the thread that owns its GL context.

    An EGL context is current in one thread only: the one that loaded the plugin (and, with it,
    every body's shapes: the plugin must be loaded before the world is). Rendered from any other
    thread, PyBullet's calls drew nothing and read back the last frame (black at first) or
    crashed; the REPL builds its sim backend in one thread and ticks it in another. So a render
    from another thread goes to that thread's *copy* of the world (built once by the ``copy``
    the backend registered, :func:`set_copy`, posed from the client's state before each frame:
    a snapshot of well under a millisecond) and renders there with its own context."""

    plugin: int
    owner: threading.Thread
    copy: Callable[[], Any] | None = None
    copies: dict[threading.Thread, Any] = field(default_factory=dict)
    """By thread object, not ident: an ended thread's ident is reused, its context is not."""


_EGL: dict[int, _Egl] = {}
"""Per PyBullet client id (replaced whenever a client is given a renderer: ids are reused)."""


def _client_id(pc) -> int:  # type: ignore[no-untyped-def]
    return int(getattr(pc, "_client", id(pc)))


def load_renderer(pc, prefer_egl: bool = True) -> tuple[int, str]:  # type: ignore[no-untyped-def]
    """Load the EGL plugin into this client if possible: (renderer flag, its name). Call it in the
    thread that builds the world, before the world is built."""
    global _LOGGED
    renderer, name = pb.ER_TINY_RENDERER, "tiny"
    _EGL.pop(_client_id(pc), None)
    if prefer_egl:
        egl = pkgutil.get_loader("eglRenderer")
        if egl is not None:
            with c_output_silenced():  # the plugin prints "EGL device choice ..." from C
                plugin = pc.loadPlugin(egl.get_filename(), "_eglRendererPlugin")
            if plugin >= 0:
                renderer, name = pb.ER_BULLET_HARDWARE_OPENGL, "egl"
                _EGL[_client_id(pc)] = _Egl(plugin, threading.current_thread())
    if not _LOGGED:
        log.info("camera renderer: %s", "EGL plugin (hardware OpenGL path)" if name == "egl" else "TinyRenderer (software)")
        _LOGGED = True
    return renderer, name


def set_copy(pc, copy: Callable[[], Any]) -> None:  # type: ignore[no-untyped-def]
    """Register how to build a copy of this client's world (same bodies in the same order, EGL
    loaded first, in the calling thread): what a render from another thread draws in."""
    state = _EGL.get(_client_id(pc))
    if state is not None:
        state.copy = copy


def release_copies(pc) -> None:  # type: ignore[no-untyped-def]
    """Disconnect the other threads' copies of this client's world (the backend's close)."""
    state = _EGL.pop(_client_id(pc), None)
    for c in (state.copies.values() if state is not None else ()):
        with contextlib.suppress(Exception), c_output_silenced():
            c.disconnect()


def _render_client(pc):  # type: ignore[no-untyped-def]
    """The client to render ``pc``'s world with in this thread: itself in the thread that owns
    its GL context, else this thread's copy of it, posed as ``pc`` is now."""
    state = _EGL.get(_client_id(pc))
    here = threading.current_thread()
    if state is None or state.owner is here:
        return pc
    copy = state.copies.get(here)
    if copy is None:
        for gone in [t for t in state.copies if not t.is_alive()]:  # their contexts died with them
            with contextlib.suppress(Exception), c_output_silenced():
                state.copies.pop(gone).disconnect()
        if state.copy is None:
            from engine.errors import HomebotError

            raise HomebotError("a camera of this simulation was rendered from a thread other than the one that "
                               "built it, and its GL context works in that thread only",
                               hint="build the simulation in the thread that ticks it")
        copy = state.copies[here] = state.copy()
    from sim.render_worker import pose_copy, snapshot

    pose_copy(copy, snapshot(pc))
    return copy


def render(pc, T: np.ndarray, K: CameraIntrinsics, near: float, far: float, renderer: int, segmentation: bool = False):  # type: ignore[no-untyped-def]
    """Render from optical frame ``T`` (z forward, x right, y down): rgb, metric depth, seg or None.
    From a thread that does not own ``pc``'s GL context, the frame is drawn in this thread's copy
    of the world (:class:`_Egl`)."""
    if renderer == pb.ER_BULLET_HARDWARE_OPENGL:
        pc = _render_client(pc)
    eye = T[:3, 3]
    target = eye + T[:3, 2]
    up = -T[:3, 1]
    view = pb.computeViewMatrix(eye.tolist(), target.tolist(), up.tolist())
    proj = pb.computeProjectionMatrixFOV(math.degrees(K.vertical_fov), K.width / K.height, near, far)
    flags = 0 if segmentation else pb.ER_NO_SEGMENTATION_MASK
    extra = _without_shadow_pass(view, proj) if renderer == pb.ER_BULLET_HARDWARE_OPENGL else {}
    if extra:
        flags |= pb.ER_USE_PROJECTIVE_TEXTURE
    _, _, rgba, zbuf, seg = pc.getCameraImage(K.width, K.height, view, proj, renderer=renderer, flags=flags, **extra)
    rgb = cv2.cvtColor(np.asarray(rgba, np.uint8).reshape(K.height, K.width, 4), cv2.COLOR_RGBA2RGB)
    z = np.asarray(zbuf, np.float32).reshape(K.height, K.width)
    return rgb, linear_depth(z, near, far), (np.asarray(seg, np.int32).reshape(K.height, K.width) if segmentation else None)


def _without_shadow_pass(view, proj) -> dict:  # type: ignore[no-untyped-def]
    """``getCameraImage`` options that make the EGL plugin draw the scene once, not twice.

    The plugin otherwise renders the whole scene into a 4096x4096 shadow map on every frame (no
    API turns that off): about half of a 640x480 frame on llvmpipe. Its projective-texture pass is
    a single lit pass without shadows; our bodies have no textures (only the default white one),
    so projecting "their texture" from the camera itself leaves the colours as they are, shadows
    aside (a textured body would come out wrong: give it the two-pass path back). Depth and
    segmentation are the same either way.
    """
    return {"projectiveTextureView": view, "projectiveTextureProj": proj}


def linear_depth(z: np.ndarray, near: float, far: float) -> np.ndarray:
    """Metres along the optical axis from z-buffer values, ``nan`` at the far plane: in place on
    one float32 array (a 640x480 frame costs a quarter of the naive expression's time)."""
    depth = z * np.float32(near - far)
    depth += np.float32(far)
    np.divide(np.float32(far * near), depth, out=depth)
    depth[z >= np.float32(1.0 - 1e-7)] = np.nan
    return depth


class SimCamera:
    """An RGB-D camera on a robot link (the link frame is the optical frame)."""

    def __init__(self, robot: Body, name: str, mount, depth_noise: DepthNoise | None = None,  # type: ignore[no-untyped-def]
                 rgb_noise: RgbNoise | None = None, rng: np.random.Generator | None = None) -> None:
        self._robot = robot
        self._name = name
        self._mount = mount
        self._K = mount.intrinsics
        self._depth_noise, self._rgb_noise = depth_noise, rgb_noise
        self._rng = rng if rng is not None else np.random.default_rng(0)

    def _noisy(self, rgb: np.ndarray, depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The real camera's reading of an ideal render (sim/noise.py): depth first, from the
        clean colours (dark and shiny surfaces), then the colour noise."""
        if self._depth_noise is not None:
            depth = self._depth_noise.apply(depth, rgb, self._K.fx, tuple(self._mount.depth_range), self._rng)
        if self._rgb_noise is not None:
            rgb = self._rgb_noise.apply(rgb, self._rng)
        return rgb, depth

    @property
    def name(self) -> str:
        return self._name

    @property
    def frame_id(self) -> str:
        return self._mount.link

    @property
    def intrinsics(self) -> CameraIntrinsics:
        return self._K

    def pose(self) -> np.ndarray:
        return self._robot.frame_pose(self._mount.link)

    def capture(self) -> RGBDImage:
        T = self.pose()
        rgb, depth, _ = render(self._robot.pc, T, self._K, self._mount.near, self._mount.far, self._robot.renderer)
        rgb, depth = self._noisy(rgb, depth)
        return RGBDImage(rgb, depth, self._K, T, self._robot.clock(), self._mount.link)

    def capture_with_segmentation(self) -> RGBDImage:
        """Ground truth body ids per pixel: used by :class:`Oracle` only."""
        T = self.pose()
        rgb, depth, seg = render(self._robot.pc, T, self._K, self._mount.near, self._mount.far, self._robot.renderer, True)
        return RGBDImage(rgb, depth, self._K, T, self._robot.clock(), self._mount.link, segmentation=seg)


def ray_ranges(pc, T: np.ndarray, dirs: np.ndarray, range_min: float, reach: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Exact ranges of the beams ``dirs`` (in the laser frame) cast from pose ``T``: one
    ``rayTestBatch``; ``inf`` where nothing is hit within ``reach`` (also used by the recording's
    render worker on its copy of the world, sim/render_worker.py)."""
    R, p = T[:3, :3], T[:3, 3]
    d = dirs @ R.T
    hits = pc.rayTestBatch((p + d * range_min).tolist(), (p + d * reach).tolist())
    frac = np.array([h[2] for h in hits])
    ids = np.array([h[0] for h in hits])
    r = range_min + frac * (reach - range_min)
    return np.where((ids >= 0) & (frac < 1.0), r, np.inf)


class SimLidar:
    """The planar laser: one batched ray cast per scan from the mount's pose."""

    def __init__(self, robot: Body, mount, noise: LidarNoise | None = None,  # type: ignore[no-untyped-def]
                 rng: np.random.Generator | None = None) -> None:
        self._robot = robot
        self._mount = mount
        self._noise = noise
        self._rng = rng if rng is not None else np.random.default_rng(0)
        a = np.asarray(mount.angles, dtype=float)
        self._dirs = np.column_stack([np.cos(a), np.sin(a), np.zeros_like(a)])
        self._reach = min(float(mount.range_max), 30.0)  # nothing in a home is further

    @property
    def frame_id(self) -> str:
        return self._mount.link

    def scan(self) -> LaserScan:
        T = self._robot.frame_pose(self._mount.link)
        r = ray_ranges(self._robot.pc, T, self._dirs, self._mount.range_min, self._reach)
        if self._noise is not None:
            r = self._noise.apply(r, self._rng, self._mount.range_min)
        return LaserScan(r.astype(np.float32), float(self._mount.angle_min), float(self._mount.angle_increment),
                         float(self._mount.range_min), float(self._mount.range_max), T, self._robot.clock(), self._mount.link)


class SimForceTorque:
    """Wrist F/T from the reaction force in the sensor joint (``enableJointForceTorqueSensor``),
    expressed in the sensor frame of the description (HSR: ``wrist_ft_sensor_frame``, 7.35 cm
    along the wrist and flipped): F_s = R^T F, tau_s = R^T (tau - p x F)."""

    def __init__(self, robot: Body, spec, noise: WrenchNoise | None = None,  # type: ignore[no-untyped-def]
                 rng: np.random.Generator | None = None) -> None:
        self._robot = robot
        self._noise = WrenchNoiseState(noise, rng if rng is not None else np.random.default_rng(0)) if noise else None
        self._joint = robot.joint_index(spec.joint)
        robot.pc.enableJointForceTorqueSensor(robot.body, self._joint, True)
        self._offset = np.zeros(6)
        child = robot.pc.getJointInfo(robot.body, self._joint)[12].decode()
        T = np.eye(4)
        if spec.frame != child:
            parent, T = robot.description.fixed_transform(spec.frame)
            if parent != child:  # the frame hangs elsewhere: report in the joint frame
                T = np.eye(4)
        self._R, self._p = T[:3, :3], T[:3, 3]

    def _read(self) -> np.ndarray:
        v = np.array(self._robot.pc.getJointState(self._robot.body, self._joint)[2], dtype=float)
        f, tau = v[:3], v[3:]
        out = np.concatenate([self._R.T @ f, self._R.T @ (tau - np.cross(self._p, f))])
        return self._noise.apply(out, self._robot.clock()) if self._noise is not None else out

    def _wrench(self, v: np.ndarray) -> Wrench:
        return Wrench(tuple(v[:3].tolist()), tuple(v[3:].tolist()), self._robot.clock())  # type: ignore[arg-type]

    @property
    def raw(self) -> Wrench:
        return self._wrench(self._read())

    @property
    def wrench(self) -> Wrench:
        return self._wrench(self._read() - self._offset)

    def reset(self) -> None:
        self._offset = self._read()
