"""The ``oracle`` detector: boxes from the renderer's segmentation, for tests of later stages only.

It is ground truth, so it lives in ``sim`` (no module under ``skills/`` may touch the oracle) and
is chosen only by name: ``load_detector("oracle", robot=r)``, as every skill loads its detector
(the factory finds the robot's simulator through sim's own registry), or ``backend=b``. Stages
after the detector (per-object clouds, poses, counting) can then be tested without the learned
model's errors. Boxes are the tight bounding boxes of each object's visible pixels in the
segmentation of the picture the camera really took (its true pose, not the pose the robot
believes); objects with fewer than ``min_pixels`` visible pixels are left out, as a real detector
would miss them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from engine.errors import HomebotError
from robots.hal import RGBDImage
from skills.perception.models import Detection


class OracleDetector:
    """Ground-truth boxes: from ``image.segmentation`` when the capture has one, else the
    segmentation of the picture the camera really took, re-rendered at its *true* pose.

    A capture's ``pose`` is where the robot believes its camera was (the localiser's estimate x
    the joints), so rendering there would shift every box by the localisation error; the true
    pose is the camera link's in the physics when the capture is of this tick, else the capture's
    pose moved by the current estimate-to-truth correction of the base.
    """

    name = "oracle"

    def __init__(self, backend: Any, min_pixels: int = 30, camera: str | None = None) -> None:
        if backend is None or not hasattr(backend, "oracle"):
            raise HomebotError("detector 'oracle' needs the simulation backend",
                               hint="only a robot of the sim backend (or load_detector('oracle', robot=backend.robot)) has one")
        self._b = backend
        self.min_pixels = int(min_pixels)
        self.camera = camera

    def _labels(self) -> dict[int, str]:
        """Body id -> library model name (the label a learned detector would give)."""
        spec = self._b.spec
        models = {o.name: next((k for k, v in spec.library.items() if v is o.model), o.name) for o in spec.objects}
        return {bid: models.get(name, name) for name, bid in self._b.world.objects.items()}

    def _camera(self, image: RGBDImage) -> Any:
        robot = self._b.robot
        if self.camera:
            return robot.cameras[self.camera]
        return next((c for c in robot.cameras.values() if c.frame_id == image.frame_id), robot.camera)

    def true_pose(self, image: RGBDImage) -> np.ndarray:
        """The camera's true pose when ``image`` was taken (see the class docstring)."""
        robot = self._b.robot
        cam = self._camera(image)
        if abs(image.stamp - robot.clock()) < 1e-9:
            raw = getattr(cam, "raw", cam)  # sim.parts.frames.BelievedCamera wraps the physics' camera
            return raw.pose()
        correction = robot.base.true_pose().matrix() @ np.linalg.inv(robot.base.pose.matrix())
        return correction @ image.pose

    def _segmentation(self, image: RGBDImage) -> np.ndarray:
        if image.segmentation is not None:
            return image.segmentation
        from sim.sensors import render

        robot = self._b.robot
        mount = getattr(self._camera(image), "_mount")  # noqa: B009 - same package: the mount's clipping planes
        _, _, seg = render(self._b.pc, self.true_pose(image), image.intrinsics, mount.near, mount.far, robot.renderer, True)
        return seg

    def detect(self, image: RGBDImage) -> list[Detection]:
        seg = self._segmentation(image)
        ids = seg & ((1 << 24) - 1)  # PyBullet packs the link index above bit 24
        ids = np.where(seg < 0, -1, ids)
        out: list[Detection] = []
        for bid, label in self._labels().items():
            ys, xs = np.nonzero(ids == bid)
            if len(xs) < self.min_pixels:
                continue
            out.append(Detection(label=label, score=1.0, box=(float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1)),
                                 camera=self.camera or "head_rgbd", stamp=image.stamp, detector=self.name))
        out.sort(key=lambda d: -(d.box[2] - d.box[0]) * (d.box[3] - d.box[1]))
        return out


def create(robot: Any = None, backend: Any = None, **options: Any) -> OracleDetector:
    """Factory registered as detector ``oracle``: the simulated ``robot`` (as ``load_detector``
    hands it over; its backend is looked up in sim) or a running ``SimBackend`` as ``backend=``."""
    if backend is None and robot is not None:
        from sim.oracle_skills import _BACKENDS

        backend = _BACKENDS.get(id(robot))
    return OracleDetector(backend, **options)
