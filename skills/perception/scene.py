"""What one robot's perception keeps between skills: its plane tracks, its object memory, its detectors.

A robot keeps one :class:`Scene` for its whole life (looked up by the robot object), so the
planes of the frame stream are tracked from one ``detect_objects`` to the next and
``find_object`` reads what an earlier ``detect_objects`` saw. :meth:`Scene.perceive` is the
whole 3.1 step for one capture: the detector's boxes, the plane tracker updated on the frame,
each box's cloud and pose, the memory updated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from robots.hal import RGBDImage
from skills.perception.cloud import camera_pose, cloud_in_map
from skills.perception.library import ObjectClass, load_library
from skills.perception.memory import ObjectMemory
from skills.perception.models import Detection, ObjectPose
from skills.perception.objects import object_cloud, object_pose
from skills.perception.planes import PlaneTracker

_SCENES: dict[int, tuple[Any, "Scene"]] = {}


@dataclass
class Frame:
    image: RGBDImage
    T_cam: np.ndarray
    detections: list[Detection]
    objects: list[ObjectPose]


@dataclass
class Scene:
    library: dict[str, ObjectClass] = field(default_factory=dict)
    tracker: PlaneTracker = field(default_factory=PlaneTracker)
    memory: ObjectMemory = field(default_factory=ObjectMemory)
    detectors: dict[str, Any] = field(default_factory=dict)
    last: Frame | None = None
    robot: Any = None

    def detector(self, name: str, where: str | None = None) -> Any:
        """The robot's detector back end ``name``, loaded once; a back end that needs to know the
        robot gets it from ``load_detector``."""
        if name not in self.detectors:
            from skills.perception.detectors import load_detector

            self.detectors[name] = load_detector(name, where=where, robot=self.robot)
        return self.detectors[name]

    def perceive(self, robot: Any, detector: Any, refine: str = "icp", min_score: float = 0.3,
                 location: str | None = None, camera: Any = None) -> Frame:
        """Capture, detect, track planes, locate every detection; memory updated with what was seen."""
        cam = camera if camera is not None else robot.camera
        image = cam.capture()
        T = camera_pose(robot, image)
        dets = [d for d in detector.detect(image) if d.score >= min_score]
        pts, _ = cloud_in_map(image, T, stride=4, max_depth=4.0)
        self.tracker.update(pts, image.stamp)
        poses: list[ObjectPose] = []
        for d in dets:
            oc = object_cloud(image, d.box, T, tracker=self.tracker)
            if oc is None:
                continue
            cls = self.library.get(d.label)
            poses.append(object_pose(d.label, oc, T, cls, refine=refine, detection=d, stamp=image.stamp))  # type: ignore[arg-type]
        K = image.intrinsics
        axis = T[:3, 2]
        half = 0.8 * min(math.atan2(K.width / 2, K.fx), math.atan2(K.height / 2, K.fy))
        self.memory.update(poses, image.stamp, location, viewed=(T[:3, 3], axis, half))
        self.last = Frame(image, T, dets, poses)
        return self.last


def scene_for(robot: Any, world_path: str | Path | None = None) -> Scene:
    """The robot's scene (made on first use; the object library from the world's folder)."""
    key = id(robot)
    hit = _SCENES.get(key)
    if hit is not None and hit[0] is robot:
        return hit[1]
    scene = Scene(library=load_library(world_path), robot=robot)
    _SCENES[key] = (robot, scene)
    while len(_SCENES) > 8:
        _SCENES.pop(next(iter(_SCENES)))
    return scene
