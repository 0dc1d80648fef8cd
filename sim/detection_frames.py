"""Evaluation frames for object detection: the robot's head-camera view of each location, with truth.

For a world seed (placement jitter the training set never saw), every location that carries
objects is looked at from its approach pose, at the HSR head's height, towards the surface the
objects stand on (into a sink's basin from closer and higher: :data:`LOOK_INTO`), with a seeded
jitter of position, height and aim. The truth boxes come from the
renderer's segmentation (this is scoring, so the oracle is fair): the tight box of each object's
visible pixels. An object with fewer than ``min_pixels`` visible pixels is *difficult* (PASCAL
VOC's term): a detection of it is neither a hit nor a false alarm, and missing it costs nothing,
since no detector can be asked to find a 4 x 5 pixel sliver behind a shelf post. The camera's
noise model (sim/noise.py: RGB noise, structured-light depth) is on unless ``noise=False``.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pybullet as pb
from pybullet_utils.bullet_client import BulletClient

from robots.hal import CameraIntrinsics, RGBDImage
from sim.noise import DepthNoise, RgbNoise
from sim.sensors import load_renderer, render
from sim.studio import HEAD_CAMERA, look_at
from sim.world import SimWorld, quiet_stdout
from sim.worlds.loader import load_world


LOOK_INTO = {"sink"}
"""Furniture whose objects lie in an open-topped recess: from the approach pose at ordinary head height
the sink's rim hides the whole floor of its 18 cm deep basin (the cutlery there had 0 visible pixels
in every such frame), so these are looked at as the robot must to see anything there: stepped up to
the front, the head at its highest (1.28-1.38 m), looking down into it."""


@dataclass
class TruthBox:
    label: str
    box: tuple[float, float, float, float]
    pixels: int
    difficult: bool


@dataclass
class EvalFrame:
    image: RGBDImage
    truth: list[TruthBox]
    seed: int
    location: str


def eval_frames(world_name: str, seeds: list[int], frames_per_location: int = 2, min_pixels: int = 120,
                K: CameraIntrinsics = HEAD_CAMERA, people: bool = True, egl: bool = True,
                noise: bool = True) -> Iterator[EvalFrame]:
    """Frames of every object-carrying location for each world seed (``frames_per_location`` each)."""
    for seed in seeds:
        world = load_world(world_name, seed=seed)
        rng = np.random.default_rng(10_000 + seed)
        with quiet_stdout():
            pc = BulletClient(connection_mode=pb.DIRECT)
            renderer, _ = load_renderer(pc, prefer_egl=egl)
            sim = SimWorld.build(world, pc, with_people=people)
        try:
            label_of = {sim.objects[o.name]: next(k for k, v in world.library.items() if v is o.model) for o in world.objects}
            by_location: dict[str, list] = {}
            for o in world.objects:
                if o.on:
                    by_location.setdefault(o.on, []).append(o)
            for loc, objs in sorted(by_location.items()):
                f = next((f for f in world.geometry.furniture if f.name == loc), None)
                if f is None or f.approach is None:
                    continue
                for _ in range(frames_per_location):
                    T = _view(f.approach, objs, rng, lean_in=f.kind in LOOK_INTO)
                    rgb, depth, seg = render(pc, T, K, 0.1, 10.0, renderer, True)
                    if noise:
                        depth = DepthNoise().apply(depth, rgb, K.fx, (0.2, 5.0), rng)
                        rgb = RgbNoise().apply(rgb, rng)
                    yield EvalFrame(RGBDImage(rgb, depth, K, T, 0.0, "head_rgbd_sensor_link"),
                                    _truth(seg, label_of, min_pixels), seed, loc)
        finally:
            sim.close()
            with contextlib.suppress(Exception), quiet_stdout():
                pc.disconnect()


def _view(approach, objs, rng: np.random.Generator, lean_in: bool = False) -> np.ndarray:  # type: ignore[no-untyped-def]
    ax, ay, ayaw = approach
    yaw = math.radians(ayaw)
    if lean_in:  # stepped 15-25 cm past the approach pose (the base still clear of the front), head at its highest
        back, height = rng.uniform(-0.25, -0.15), rng.uniform(1.28, 1.38)
    else:
        back, height = rng.uniform(0.0, 0.4), rng.uniform(0.95, 1.25)
    eye = np.array([ax - back * math.cos(yaw) + rng.normal(0, 0.05), ay - back * math.sin(yaw) + rng.normal(0, 0.05),
                    height])
    centre = np.mean([[o.x, o.y, o.z] for o in objs], axis=0)
    target = centre + np.array([*rng.normal(0, 0.08, 2), 0.05])
    return look_at(eye, target)


def _truth(seg: np.ndarray, label_of: dict[int, str], min_pixels: int) -> list[TruthBox]:
    ids = np.where(seg < 0, -1, seg & ((1 << 24) - 1))
    out = []
    for bid, label in label_of.items():
        ys, xs = np.nonzero(ids == bid)
        if len(xs) < 12:
            continue
        out.append(TruthBox(label, (float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1)), len(xs),
                            len(xs) < min_pixels))
    return out
