"""Robot-side channels of a recording (:mod:`engine.recording`), read through the HAL only.

What the robot *believes*: ``/tf`` (map -> odom from the localiser's estimate, odom ->
base_footprint from odometry, base_footprint -> every link from the joint encoders and the URDF),
``/map`` (the grid the robot localises in), ``/scan``, ``/camera/color`` and ``/camera/depth``
(JPEG and 16-bit PNG, at the recorder's image rate) with ``/camera/calibration`` beside them,
``/robot_description`` (the URDF, so Foxglove draws the robot on its ``/tf``), ``/perception/objects`` and
``/perception/people`` (labelled 3-D boxes from the typed perception outputs on the blackboard),
``/planned_path`` (the running navigate skill's path) and ``/speech``. The simulator's truth is
not here: sim.recording adds it on its own channel. Registered as ``homebot.recorders`` entry ``robot``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

TF_HZ = 10.0
"""Transforms, scans and the path: 10 Hz is what rviz/Foxglove need to draw motion smoothly."""
MAP_PERIOD = 5.0
"""Seconds between repeats of the map, so a live viewer that joins late still gets it."""


_FM: Any = None


def fm() -> Any:
    """``foxglove.messages``, imported once: the per-message functions below run hundreds of
    times a run, and a ``from ... import`` in each costs more than the attribute reads."""
    global _FM
    if _FM is None:
        import foxglove.messages

        _FM = foxglove.messages
    return _FM


def collectors(backend: Any) -> list[Any]:
    """The robot's collector, or none for a backend without a robot (dry)."""
    robot = getattr(backend, "robot", None)
    return [] if robot is None else [RobotCollector(robot)]


def image_camera(robot: Any) -> Any:
    """The camera a recording shows: the head camera, else the robot's main camera, else None."""
    return robot.head_camera if robot.has("head_camera") else (robot.camera if robot.has("camera") else None)


def scaled_intrinsics(K: Any, scale: float) -> Any:
    """The pinhole model of the same camera rendered at ``scale`` times its size (same field of view)."""
    if scale >= 1.0:
        return K
    import dataclasses

    w, h = max(1, round(K.width * scale)), max(1, round(K.height * scale))
    sx, sy = w / K.width, h / K.height
    return dataclasses.replace(K, fx=K.fx * sx, fy=K.fy * sy, cx=K.cx * sx, cy=K.cy * sy, width=w, height=h)


PNG_DEPTH = None
"""cv2.imencode parameters of the depth PNG (set on first use): zlib level 1 without PNG's row
filters. Lossless either way; on a 320x240 depth image with its holes this is both the fastest
(1.3 ms against 2.7 ms with libpng's adaptive filters) and the smallest (31 kB against 37 kB)."""


def encode_rgbd(rgb: np.ndarray, depth: np.ndarray) -> tuple[bytes, bytes]:
    """JPEG (quality 80) of the colour image and PNG of the depth in 16-bit millimetres, as ROS's
    compressedDepth does (0 where there is no return)."""
    import cv2

    global PNG_DEPTH
    if PNG_DEPTH is None:
        PNG_DEPTH = [cv2.IMWRITE_PNG_COMPRESSION, 1, cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_NONE] \
            if hasattr(cv2, "IMWRITE_PNG_FILTER") else [cv2.IMWRITE_PNG_COMPRESSION, 1]
    ok, jpg = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, 80])
    mm = np.multiply(depth, np.float32(1000.0), dtype=np.float32)  # one float32 buffer, edited in place
    np.nan_to_num(mm, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
    np.clip(mm, 0, 65535, out=mm)
    ok2, png = cv2.imencode(".png", mm.astype(np.uint16), PNG_DEPTH)
    return (jpg.tobytes() if ok else b""), (png.tobytes() if ok2 else b"")


def calibration(rec: Any, t: float, frame_id: str, K: Any) -> Any:
    """The camera's pinhole model as foxglove.CameraCalibration (ROS's CameraInfo): Foxglove's
    Image panel projects 3-D markers with it and the 3-D panel draws the camera's frustum."""
    CameraCalibration = fm().CameraCalibration
    k = [float(K.fx), 0.0, float(K.cx), 0.0, float(K.fy), float(K.cy), 0.0, 0.0, 1.0]
    return CameraCalibration(timestamp=rec.timestamp(t), frame_id=frame_id, width=int(K.width), height=int(K.height),
                             distortion_model="plumb_bob", D=[0.0] * 5, K=k,
                             R=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                             P=[k[0], 0.0, k[2], 0.0, 0.0, k[4], k[5], 0.0, 0.0, 0.0, 1.0, 0.0])


def log_images(rec: Any, t: float, frame_id: str, K: Any, jpeg: bytes, png: bytes) -> None:
    """One capture at simulated time ``t``: ``/camera/color`` (JPEG), ``/camera/depth`` (PNG, mm)
    and ``/camera/calibration`` beside them, all stamped ``t``."""
    CompressedImage = fm().CompressedImage
    if jpeg:
        rec.log("/camera/color", "CompressedImage",
                CompressedImage(timestamp=rec.timestamp(t), frame_id=frame_id, data=jpeg, format="jpeg"), t)
        rec.last_jpeg = jpeg  # the web view's camera panel shows the latest frame
    if png:
        rec.log("/camera/depth", "CompressedImage",
                CompressedImage(timestamp=rec.timestamp(t), frame_id=frame_id, data=png, format="png"), t)
    rec.log("/camera/calibration", "CameraCalibration", calibration(rec, t, frame_id, K), t)


def log_scan(rec: Any, t: float, frame_id: str, angle_min: float, angle_max: float, ranges: np.ndarray) -> None:
    """A laser scan on ``/scan`` at simulated time ``t`` (0 where a beam had no return)."""
    m = fm()
    LaserScan, Pose, Vector3 = m.LaserScan, m.Pose, m.Vector3
    r = np.where(np.isfinite(ranges), ranges, 0.0).astype(float).tolist()
    rec.log("/scan", "LaserScan", LaserScan(
        timestamp=rec.timestamp(t), frame_id=frame_id,
        pose=Pose(position=Vector3(x=0.0, y=0.0, z=0.0), orientation=_q(0, 0, 0, 1)),
        start_angle=float(angle_min), end_angle=float(angle_max), ranges=r), t)


DESCRIPTION_SCHEMA = {"type": "object", "title": "std_msgs/String", "properties": {"data": {"type": "string"}}}
"""``/robot_description`` as ROS latches it: a std_msgs/String whose ``data`` is the URDF text."""


def log_robot_description(rec: Any, description: Any) -> None:
    """The robot's URDF on ``/robot_description`` (once, at the first tick): Foxglove's 3-D panel
    loads a URDF from such a topic (custom layer "URDF", source "Topic") and poses its links from
    ``/tf``. The generated URDFs are primitives only, so nothing else has to be shipped."""
    try:
        text = description.urdf().read_text()
    except (AttributeError, OSError):
        return
    rec.log_json("/robot_description", DESCRIPTION_SCHEMA, {"data": text})


def _q(x: float, y: float, z: float, w: float) -> Any:
    return fm().Quaternion(x=float(x), y=float(y), z=float(z), w=float(w))


def _yaw_quat(yaw: float) -> Any:
    return _q(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def _frame(rec: Any, parent: str, child: str, p: Any, q: Any, stamp: Any = None) -> Any:
    m = fm()
    FrameTransform, Vector3 = m.FrameTransform, m.Vector3
    return FrameTransform(timestamp=rec.timestamp() if stamp is None else stamp, parent_frame_id=parent,
                          child_frame_id=child, translation=Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                          rotation=_q(*q))


class _JointTf:
    """One joint's parent -> child transform as plain floats, so ``/tf`` at 10 Hz costs tens of
    microseconds per joint instead of numpy's per-call overhead on 3- and 4-vectors.

    ``at(v)``: the origin's translation (plus ``v`` along the axis, in the parent frame, for a
    prismatic joint) and the origin's rotation times the rotation by ``v`` about the axis (revolute)."""

    __slots__ = ("axis", "child", "fixed", "kind", "name", "p", "parent", "paxis", "q")

    @classmethod
    def of(cls, joint: Any, origin: np.ndarray) -> _JointTf:
        from scipy.spatial.transform import Rotation

        self = cls()
        self.name, self.parent, self.child = joint.name, joint.parent, joint.child
        self.kind = joint.type
        self.p = tuple(float(v) for v in origin[:3, 3])
        self.q = tuple(float(v) for v in Rotation.from_matrix(origin[:3, :3]).as_quat())
        axis = np.asarray(joint.axis if joint.axis is not None else (0, 0, 1), dtype=float)
        self.axis = tuple(float(v) for v in axis / np.linalg.norm(axis))
        self.paxis = tuple(float(v) for v in origin[:3, :3] @ axis)  # prismatic: the axis in the parent frame
        self.fixed = None
        if self.kind not in ("revolute", "continuous", "prismatic"):
            from foxglove.messages import Vector3

            self.fixed = (Vector3(x=self.p[0], y=self.p[1], z=self.p[2]), _q(*self.q))
        return self

    def at(self, v: float) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        if self.kind == "prismatic":
            (px, py, pz), (ax, ay, az) = self.p, self.paxis
            return (px + ax * v, py + ay * v, pz + az * v), self.q
        s, c = math.sin(v / 2), math.cos(v / 2)
        bx, by, bz = self.axis[0] * s, self.axis[1] * s, self.axis[2] * s
        ax, ay, az, aw = self.q  # Hamilton product origin * axis-angle
        return self.p, (aw * bx + ax * c + ay * bz - az * by, aw * by - ax * bz + ay * c + az * bx,
                        aw * bz + ax * by - ay * bx + az * c, aw * c - ax * bx - ay * by - az * bz)


class _Restored:
    """Reads a sensor without changing the run: a recording must not draw from the simulator's
    noise streams (the next scan or image the robot takes would differ) nor fill a per-tick cache
    at a tick where the robot itself would not have read. Duck-typed: parts without them are untouched."""

    def __init__(self, part: Any) -> None:
        self.parts = [p for p in (part, getattr(part, "raw", None)) if p is not None]

    def __enter__(self) -> None:
        self.saved = []
        for p in self.parts:
            d = getattr(p, "__dict__", {})
            rng = d.get("_rng")
            state = rng.bit_generator.state if hasattr(rng, "bit_generator") else None
            self.saved.append((p, rng, state, "_last" in d, d.get("_last")))

    def __exit__(self, *exc: object) -> None:
        for p, rng, state, had_last, last in self.saved:
            if state is not None:
                rng.bit_generator.state = state
            if had_last:
                p._last = last


class RobotCollector:
    """Samples the robot through the HAL after ticks, each channel at its own rate."""

    def __init__(self, robot: Any) -> None:
        self.robot = robot
        self.desc = robot.description
        self._next_tf = 0.0
        self._next_image = 0.0
        self._next_map = 0.0
        self._said = 0
        self._heard = 0
        self._path_id: int | None = None
        planar = set(self.desc.planar_joint_names)
        self.joints = [j for j in self.desc.data.joints if j.name not in planar]
        self.origins = {j.name: self.desc.joint_origin(j.name) for j in self.joints}
        self._static: list[_JointTf] | None = None
        self._described = False
        self.images = self.scans = True
        """False when another collector records the camera / the lidar (the sim's render worker)."""

    def yield_channels(self, groups: set[str]) -> None:
        """Another collector provides these channel groups (``images``, ``scan``): leave them to it."""
        self.images = self.images and "images" not in groups
        self.scans = self.scans and "scan" not in groups

    # -- per tick -------------------------------------------------------------------------
    def collect(self, rec: Any, t: float, info: Any) -> None:
        if not self._described:
            self._described = True
            log_robot_description(rec, self.desc)
        if t + 1e-9 >= self._next_tf:
            self._next_tf = t + 1.0 / TF_HZ
            self._tf(rec)
            if self.scans:
                self._scan(rec)
            self._path(rec)
        if self.images and rec.image_hz > 0 and t + 1e-9 >= self._next_image:
            self._next_image = t + 1.0 / rec.image_hz
            self._images(rec)
        if t + 1e-9 >= self._next_map:
            self._next_map = t + MAP_PERIOD
            self._map(rec)
        self._speech(rec)

    def _joint_values(self) -> dict[str, float]:
        """The encoders: ``arm.joint_state`` (one read of every moving joint, head included),
        else ``arm.joint_positions`` and the head's pan and tilt; mimic joints follow."""
        r = self.robot
        q: dict[str, float] = {}
        if r.has("arm"):
            try:
                js = r.arm.joint_state
                q.update(zip(js.names, (float(v) for v in js.positions), strict=True))
            except (AttributeError, NotImplementedError, TypeError, ValueError):
                q.update(r.arm.joint_positions)
        head = self.desc.head
        if r.has("head") and head is not None and not (head.pan_joint in q and head.tilt_joint in q):
            q[head.pan_joint] = float(r.head.pan)
            q[head.tilt_joint] = float(r.head.tilt)
        q.update(self.desc.mimic_targets(q))
        return q

    def _tf(self, rec: Any) -> None:
        m = fm()
        FrameTransform, FrameTransforms, Vector3 = m.FrameTransform, m.FrameTransforms, m.Vector3
        base = self.robot.base
        est = base.pose  # the localiser's estimate (its status would also weigh every particle)
        odo = base.odometry
        # map -> odom = estimate * odometry^-1 (what amcl publishes)
        dyaw = est.yaw - odo.yaw
        c, s = math.cos(dyaw), math.sin(dyaw)
        ox, oy = est.x - (c * odo.x - s * odo.y), est.y - (s * odo.x + c * odo.y)
        stamp = rec.timestamp()
        out = [_frame(rec, "map", "odom", (ox, oy, 0.0), (0.0, 0.0, math.sin(dyaw / 2), math.cos(dyaw / 2)), stamp),
               _frame(rec, "odom", "base_footprint", (odo.x, odo.y, 0.0),
                      (0.0, 0.0, math.sin(odo.yaw / 2), math.cos(odo.yaw / 2)), stamp)]
        if self._static is None:
            self._static = [_JointTf.of(j, self.origins[j.name]) for j in self.joints]
        q = self._joint_values()
        for j in self._static:
            if j.fixed is not None:  # the same translation and rotation every time
                p, r = j.fixed
            else:
                p, r = j.at(float(q.get(j.name, 0.0)))
                p = Vector3(x=p[0], y=p[1], z=p[2])
                r = _q(*r)
            out.append(FrameTransform(timestamp=stamp, parent_frame_id=j.parent, child_frame_id=j.child,
                                      translation=p, rotation=r))
        rec.log("/tf", "FrameTransforms", FrameTransforms(transforms=out))

    def _scan(self, rec: Any) -> None:
        if not self.robot.has("lidar"):
            return
        with _Restored(self.robot.lidar):
            s = self.robot.lidar.scan()
        log_scan(rec, rec.t, s.frame_id or self.robot.lidar.frame_id, s.angle_min, s.angle_max, s.ranges)

    def _images(self, rec: Any) -> None:
        cam = image_camera(self.robot)
        if cam is None:
            return
        with _Restored(cam):
            img = cam.capture()
        K = scaled_intrinsics(cam.intrinsics, getattr(rec, "image_scale", 1.0))
        rgb, depth = img.rgb, img.depth
        if (K.width, K.height) != (rgb.shape[1], rgb.shape[0]):
            import cv2

            rgb = cv2.resize(rgb, (K.width, K.height), interpolation=cv2.INTER_AREA)
            depth = cv2.resize(depth, (K.width, K.height), interpolation=cv2.INTER_NEAREST)
        jpeg, png = encode_rgbd(rgb, depth)
        log_images(rec, rec.t, img.frame_id or cam.frame_id, K, jpeg, png)

    def _map(self, rec: Any) -> None:
        grid = getattr(getattr(self.robot, "localiser", None), "grid", None)
        if grid is None:
            return
        from foxglove.messages import (
            Grid,
            PackedElementField,
            PackedElementFieldNumericType,
            Pose,
            Vector2,
            Vector3,
        )

        ox, oy, oyaw = grid.origin
        cols = grid.data.shape[1]
        rec.log("/map", "Grid", Grid(
            timestamp=rec.timestamp(), frame_id="map",
            pose=Pose(position=Vector3(x=float(ox), y=float(oy), z=0.0), orientation=_yaw_quat(float(oyaw))),
            column_count=int(cols), cell_size=Vector2(x=float(grid.resolution), y=float(grid.resolution)),
            row_stride=int(cols), cell_stride=1,
            fields=[PackedElementField(name="occupancy", offset=0, type=PackedElementFieldNumericType.Int8)],
            data=np.ascontiguousarray(grid.data, dtype=np.int8).tobytes()))
        rec.map_grid = grid

    def _path(self, rec: Any) -> None:
        nav = _running_navigator(rec.root)
        path = getattr(nav, "path", None) if nav is not None else None
        if path is None or id(path) == self._path_id:
            return
        self._path_id = id(path)
        from foxglove.messages import Pose, PosesInFrame, Vector3

        poses = [Pose(position=Vector3(x=float(p[0]), y=float(p[1]), z=0.0), orientation=_yaw_quat(0.0))
                 for p in np.asarray(path.waypoints)]
        rec.log("/planned_path", "PosesInFrame", PosesInFrame(timestamp=rec.timestamp(), frame_id="map", poses=poses))
        rec.last_path = [[float(p[0]), float(p[1])] for p in np.asarray(path.waypoints)]

    def _speech(self, rec: Any) -> None:
        sp = self.robot.speech if self.robot.has("speech") else None
        said = getattr(sp, "log", None)
        heard = getattr(sp, "heard_log", None)
        if isinstance(said, list):
            for when, text in said[self._said:]:
                rec.speech("out", text, when)
            self._said = len(said)
        if isinstance(heard, list):
            for when, text in heard[self._heard:]:
                rec.speech("in", text, when)
            self._heard = len(heard)

    # -- blackboard -----------------------------------------------------------------------
    def on_blackboard(self, rec: Any, t: float, scope: str, key: str, value: Any) -> None:
        """Typed perception outputs (objects, people) become labelled boxes in ``map``."""
        items = value if isinstance(value, list) else [value]
        people = [v for v in items if type(v).__name__ == "Person"]
        objects = [v for v in items if type(v).__name__ == "ObjectPose"]
        if people:
            rec.log("/perception/people", "SceneUpdate", _boxes(rec, people, f"{scope}/{key}", person=True))
        if objects:
            rec.log("/perception/objects", "SceneUpdate", _boxes(rec, objects, f"{scope}/{key}", person=False))


def _running_navigator(node: Any) -> Any:
    """The navigator of a running navigation skill under ``node`` (duck-typed: ``skill._nav``)."""
    if node is None or getattr(node, "status", None) != "running":
        return None
    nav = getattr(getattr(node, "skill", None), "_nav", None)
    if nav is not None:
        return nav
    for c in getattr(node, "children", ()) or ():
        found = _running_navigator(c)
        if found is not None:
            return found
    return None


def _boxes(rec: Any, items: list[Any], key: str, person: bool) -> Any:
    from foxglove.messages import (
        Color,
        CubePrimitive,
        Duration,
        Pose,
        SceneEntity,
        SceneUpdate,
        TextPrimitive,
        Vector3,
    )

    entities = []
    for i, v in enumerate(items):
        x, y, z = (float(c) for c in v.position)
        if person:
            size, label, colour, z = (0.5, 0.5, 1.7), (v.name or "person"), Color(r=0.2, g=0.6, b=1.0, a=0.5), 0.85
        else:
            ext = [max(float(e), 0.02) for e in (v.extent or (0.05, 0.05, 0.05))]
            size, label, colour = tuple(ext), v.label, Color(r=1.0, g=0.5, b=0.1, a=0.6)
        yaw = float(getattr(v, "yaw", 0.0) or 0.0)
        pose = Pose(position=Vector3(x=x, y=y, z=z), orientation=_yaw_quat(yaw))
        top = Pose(position=Vector3(x=x, y=y, z=z + size[2] / 2 + 0.1), orientation=_yaw_quat(0.0))
        entities.append(SceneEntity(
            timestamp=rec.timestamp(), frame_id="map", id=f"{key}/{i}", lifetime=Duration(sec=30, nsec=0),
            cubes=[CubePrimitive(pose=pose, size=Vector3(x=size[0], y=size[1], z=size[2]), color=colour)],
            texts=[TextPrimitive(pose=top, billboard=True, font_size=14.0, scale_invariant=True,
                                 color=Color(r=1.0, g=1.0, b=1.0, a=1.0), text=label)]))
    return SceneUpdate(entities=entities)
