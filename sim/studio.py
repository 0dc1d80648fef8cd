"""The turntable studio and the room views that homebot's detector dataset is made of.

After the paper's data pipeline (section 3.1.1): every model of the object library stands alone
on a turntable in an empty studio and is photographed from all around (turntable angle), from
several heights (camera elevation) and distances, under jittered light; each view is cut out with
the renderer's segmentation (this is building a data set, not the robot's perception, so ground
truth is fair here). Backgrounds are the world's rooms without any object in them, seen from the
robot's head height: from the approach pose of each location looking at its surfaces (where
objects will stand) and from random places in the rooms.

Both render with the same camera model and renderer as the robot (EGL when it loads), so a cut-out
pasted at the depth it was shot from has the pixels the robot would see.
"""

from __future__ import annotations

import contextlib
import math
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as pb
from pybullet_utils.bullet_client import BulletClient

from robots.hal import CameraIntrinsics
from sim.objects import object_links
from sim.sensors import load_renderer, render
from sim.urdfgen import write_urdf
from sim.world import SimWorld, quiet_stdout
from sim.worlds.loader import World

HEAD_CAMERA = CameraIntrinsics.from_fov(640, 480, 1.047)
"""The HSR's head RGB-D camera (ASUS Xtion, 1.047 rad horizontal field of view)."""


def look_at(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The optical frame (z forward, x right, y down) at ``eye`` looking at ``target``."""
    z = np.asarray(target, float) - np.asarray(eye, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    if np.linalg.norm(x) < 1e-6:
        x = np.array([1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, eye
    return T


@dataclass
class CutOut:
    """One studio view of one model: RGBA crop, where the model's origin (bottom centre) fell in the
    crop, the origin's depth (metres along the optical axis) and the camera's elevation (radians)."""

    label: str
    rgba: np.ndarray
    anchor: tuple[float, float]
    depth: float
    elevation: float


class Studio:
    """An empty PyBullet world holding one object model at a time on a turntable at the origin."""

    def __init__(self, library: dict, K: CameraIntrinsics = HEAD_CAMERA, egl: bool = True) -> None:
        self.library = library
        self.K = K
        with quiet_stdout():
            self.pc = BulletClient(connection_mode=pb.DIRECT)
            self.renderer, self.renderer_name = load_renderer(self.pc, prefer_egl=egl)
        self._tmp = tempfile.TemporaryDirectory(prefix="homebot-studio-")
        self._body = -1

    def close(self) -> None:
        with contextlib.suppress(Exception), quiet_stdout():
            self.pc.disconnect()
        self._tmp.cleanup()

    def _place(self, label: str) -> None:
        if self._body >= 0:
            self.pc.removeBody(self._body)
        path = write_urdf(Path(self._tmp.name), f"studio_{label.replace(' ', '_')}", object_links(self.library[label]))
        with quiet_stdout():
            self._body = self.pc.loadURDF(str(path), (0, 0, 0), useFixedBase=True)

    def views(self, label: str, n: int, rng: np.random.Generator, distance: tuple[float, float] = (0.45, 2.2),
              elevation_deg: tuple[float, float] = (0.0, 75.0), min_pixels: int = 40) -> Iterator[CutOut]:
        """``n`` cut-outs of model ``label``: turntable angle uniform over the full turn, elevation and
        distance uniform in the ranges, light direction and colour jittered."""
        self._place(label)
        K = self.K
        size = self.library[label].size
        centre = np.array([0.0, 0.0, size[2] / 2])
        made = tries = 0
        while made < n and tries < 4 * n:
            tries += 1
            az = rng.uniform(0, 2 * math.pi)
            el = math.radians(rng.uniform(*elevation_deg))
            d = rng.uniform(*distance)
            eye = centre + d * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
            target = centre + rng.normal(0, 0.02, 3)  # not always dead centre: lens distortion-free, but perspective varies
            T = look_at(eye, target)
            # shift the object off the optical axis now and then (perspective at the image edges)
            rgb, depth, seg = self._render(T, rng)
            mask = (seg & ((1 << 24) - 1)) == self._body
            mask &= seg >= 0
            ys, xs = np.nonzero(mask)
            if len(xs) < min_pixels:
                continue
            x0, x1, y0, y1 = xs.min(), xs.max() + 1, ys.min(), ys.max() + 1
            if x0 == 0 or y0 == 0 or x1 == K.width or y1 == K.height:
                continue  # cut by the image border: not a whole view
            rgba = np.dstack([rgb[y0:y1, x0:x1], (mask[y0:y1, x0:x1] * 255).astype(np.uint8)])
            p = np.linalg.inv(T) @ np.array([0.0, 0.0, 0.0, 1.0])  # the model's origin in the camera frame
            u, v = K.fx * p[0] / p[2] + K.cx, K.fy * p[1] / p[2] + K.cy
            made += 1
            yield CutOut(label, rgba, (float(u - x0), float(v - y0)), float(p[2]), el)

    def _render(self, T: np.ndarray, rng: np.random.Generator):  # type: ignore[no-untyped-def]
        return render(self.pc, T, self.K, 0.05, 10.0, self.renderer, True)


@dataclass
class RoomView:
    """A rendered view of an empty room: rgb, depth, camera pose, and the surfaces in view as
    ``(name, centre (3,), yaw, half extents (2,))`` so objects can be put where they would stand."""

    rgb: np.ndarray
    depth: np.ndarray
    pose: np.ndarray
    surfaces: list[tuple[str, np.ndarray, float, tuple[float, float]]]


class RoomCamera:
    """The world without its objects (people stay: a detector must learn they are not objects)."""

    def __init__(self, world: World, K: CameraIntrinsics = HEAD_CAMERA, egl: bool = True, people: bool = True) -> None:
        import copy

        self.K = K
        empty = copy.copy(world)
        empty.objects = []
        with quiet_stdout():
            self.pc = BulletClient(connection_mode=pb.DIRECT)
            self.renderer, self.renderer_name = load_renderer(self.pc, prefer_egl=egl)
            self.world = SimWorld.build(empty, self.pc, with_people=people)
        self.spec = world
        self.surfaces = [(f"{p.name}/{s.name}", np.array(s.center, float), s.yaw, tuple(s.half))
                         for p in world.pieces.values() for s in p.surfaces.values()]

    def close(self) -> None:
        self.world.close()
        with contextlib.suppress(Exception), quiet_stdout():
            self.pc.disconnect()

    def _approach_view(self, rng: np.random.Generator, lean_in: float = 0.2) -> np.ndarray:
        """From a location's approach pose (jittered), at head height, looking at one of its surfaces;
        a ``lean_in`` share of them from closer and higher, looking down into it."""
        furniture = [f for f in self.spec.geometry.furniture if f.approach is not None and f.name in self.spec.pieces]
        f = furniture[rng.integers(len(furniture))]
        piece = self.spec.pieces[f.name]
        surf = list(piece.surfaces.values())
        ax, ay, ayaw = f.approach
        ax, ay = ax + rng.normal(0, 0.15), ay + rng.normal(0, 0.15)
        if rng.random() < lean_in:
            # stepped up to the front with the head at its highest, looking down: how the robot sees
            # into a sink's basin (from the approach pose its rim hides the basin's floor)
            back, height = rng.uniform(-0.3, -0.12), rng.uniform(1.22, 1.4)
        else:
            back, height = rng.uniform(-0.1, 0.6), rng.uniform(0.85, 1.35)  # sometimes from further back
        ax -= back * math.cos(math.radians(ayaw))
        ay -= back * math.sin(math.radians(ayaw))
        eye = np.array([ax, ay, height])
        if surf:
            s = surf[rng.integers(len(surf))]
            target = np.array(s.center, float) + np.array([*rng.normal(0, 0.1, 2), 0.05])
        else:
            target = np.array([piece.x, piece.y, 0.6])
        return look_at(eye, target)

    def _random_view(self, rng: np.random.Generator) -> np.ndarray:
        rooms = list(self.spec.geometry.floorplan.rooms.values())
        r = rooms[rng.integers(len(rooms))]
        eye = np.array([rng.uniform(r.min[0] + 0.3, r.max[0] - 0.3), rng.uniform(r.min[1] + 0.3, r.max[1] - 0.3), rng.uniform(0.8, 1.4)])
        yaw, pitch = rng.uniform(0, 2 * math.pi), math.radians(rng.uniform(-5, 55))
        d = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), -math.sin(pitch)])
        return look_at(eye, eye + d)

    def views(self, n: int, rng: np.random.Generator, approach_share: float = 0.7) -> Iterator[RoomView]:
        """``n`` views, most from approach poses; views with the camera inside or against something
        (a quarter of the image nearer than 0.25 m) are redrawn."""
        made = tries = 0
        while made < n and tries < 10 * n:
            tries += 1
            T = self._approach_view(rng) if rng.random() < approach_share else self._random_view(rng)
            rgb, depth, _ = render(self.pc, T, self.K, 0.1, 10.0, self.renderer)
            if np.mean(np.nan_to_num(depth, nan=10.0) < 0.25) > 0.25:
                continue
            made += 1
            yield RoomView(rgb, depth, T, self.surfaces)
