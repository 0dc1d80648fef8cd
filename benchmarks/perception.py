#!/usr/bin/env python3
"""Perception accuracy and speed on rendered, noisy RGB-D frames of seeded homes, judged by the oracle.

For every world seed of ``--seeds`` the robot is put (the oracle's kidnap, then an initial pose
for its localiser, which settles on its lidar) at each placement location's approach pose and at
a second viewpoint beside it, turns its head (HSR) or wrist camera (MSR-1) to the surface and
captures one frame with the sensor noise of the sim on. The frames are shared by every metric
section:

* geometry (this file): per-object cloud and pose from the boxes of the oracle's segmentation
  (the detector's own boxes are the detection section's business, so a missed detection does not
  count as a pose error here): object position error in ``map`` (localisation included) and in
  the camera frame (perception alone), yaw error of elongated objects, and the handle position
  error of the lever door, the drawer handles and the refrigerator handle;
* speed: the per-object cloud and pose (crop, plane removal, clustering, centroid + PCA), and
  Open3D doing the same steps on the same crops in the same run (``segment_plane`` 200
  iterations, ``cluster_dbscan``, ``compute_mean_and_covariance``), median ms per object;
* further sections, e.g. detection mAP and people: a module ``benchmarks/_perception_<name>.py``
  with ``def section(frames, args) -> list[dict]`` is picked up (see :data:`SECTIONS`); each row
  is ``{"metric", "value", "target", "ok", ...}``.

    homebot bench perception [--seeds 100-111] [--robot hsr|msr1] [--jsonl] [--views 2] [--no-open3d]
                             [--people-seeds 460-519] [--people-path camera|robot|both]
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robots.hal import Pose2D, RGBDImage  # noqa: E402
from skills.perception.cloud import camera_pose, cloud_in_map, transform  # noqa: E402
from skills.perception.library import ObjectClass, load_library  # noqa: E402
from skills.perception.objects import object_cloud, object_pose  # noqa: E402
from skills.perception.planes import PlaneTracker  # noqa: E402
from skills.perception.pose import yaw_error  # noqa: E402

TARGETS = {"position_median_cm": 1.5, "yaw_median_deg": 10.0, "handle_median_cm": 1.0, "object_ms": 10.0}


@dataclass
class Frame:
    """One capture and what the oracle knew when it was taken (shared by every section)."""

    seed: int
    robot: str
    location: str
    view: int
    image: RGBDImage  # as the robot got it (noisy, posed from its estimate)
    segmentation: np.ndarray  # the oracle's body ids per pixel (same render)
    names: dict[int, str]
    T_cam: np.ndarray  # camera pose the robot believes (FK on the base estimate)
    T_cam_true: np.ndarray  # the camera's true pose
    truth: dict[str, np.ndarray]  # object name -> true 4x4 pose (its box centre)
    handles: dict[str, np.ndarray] = field(default_factory=dict)  # handle name -> true grasp point
    localisation_error_m: float = 0.0
    backend: Any = None  # only while the frame is being made


SECTIONS: list[str] = ["geometry", "handles", "speed"]
"""Sections run in order: names of functions in this module, or ``module:function`` of another."""


def parse_seeds(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-", 1)
            out.extend(range(int(a), int(b) + 1))
        elif part:
            out.append(int(part))
    return out


def _look(backend: Any, target: np.ndarray, robot_name: str) -> None:
    """Point the camera at ``target``: the HSR's head, or the MSR-1's arm in its neutral pose."""
    robot = backend.robot
    if robot.has("head"):
        h = robot.head.look_at([float(v) for v in target])
    else:
        h = robot.arm.move_to_neutral()
    for _ in range(80):
        backend.step(0.05)
        if h.done:
            break
    for _ in range(4):
        backend.step(0.05)


def handle_views(spec: Any) -> list[tuple[str, tuple[float, float, float], np.ndarray]]:
    """Where to stand and look to see the handles: the drawer cabinet's fronts, the refrigerator's
    door, and the lever of every hinged door from the side it opens away from (hallway side)."""
    out = []
    for f in spec.geometry.furniture:
        if f.kind == "drawer_cabinet" and f.approach is not None:
            x, y, yaw = f.pose
            out.append((f"handle:{f.name}", f.approach, np.array([x, y, f.size[2] * 0.55])))
        if f.kind == "refrigerator" and f.approach is not None:
            x, y, yaw = f.pose
            out.append((f"handle:{f.name}", f.approach, np.array([x, y, 1.0])))
    for d in spec.geometry.floorplan.doorways:
        if d.door is None or not d.door.lever:
            continue
        cx, cy = d.center
        # the lever sits near the free edge of the leaf: stand in front of it, 0.8 m back
        rooms = spec.geometry.floorplan.rooms
        other = next(r for r in d.between if r != d.door.opens_into)
        if other not in rooms:
            continue
        r = rooms[other]
        mx, my = (r.min[0] + r.max[0]) / 2, (r.min[1] + r.max[1]) / 2
        free = 0.5 * d.width - 0.15
        if d.door.hinge in ("south", "north"):  # a wall along y
            ly = cy + (free if d.door.hinge == "south" else -free)
            sx = cx - 0.8 if mx < cx else cx + 0.8
            out.append((f"handle:{d.name}", (sx, ly, 0.0 if sx < cx else 180.0), np.array([cx, ly, 1.0])))
        else:
            lx = cx + (free if d.door.hinge == "west" else -free)
            sy = cy - 0.8 if my < cy else cy + 0.8
            out.append((f"handle:{d.name}", (lx, sy, 90.0 if sy < cy else -90.0), np.array([lx, cy, 1.0])))
    return out


def true_handles(b: Any) -> dict[str, np.ndarray]:
    """The centres of the handle bars in ``map`` from the links' true poses (the layout's geometry)."""
    from sim.sensors import pose_matrix

    def link(body: int, j: int) -> np.ndarray:
        ls = b.pc.getLinkState(body, j, computeForwardKinematics=True)
        return pose_matrix(ls[4], ls[5])

    out: dict[str, np.ndarray] = {}
    furniture = {f.name: f for f in b.spec.geometry.furniture}
    for key, d in b.world.drawers.items():
        f = furniture[key.split("/")[0]]
        h = (f.size[2] - 0.06 - 0.02) / f.drawers - 0.01
        out[key] = (link(d.body, d.joint) @ np.array([0.035, 0.0, 0.6 * h, 1.0]))[:3]
    for name, d in b.world.fridge_doors.items():
        f = furniture[name]
        side = 1.0 if f.door_hinge == "left" else -1.0
        out[name] = (link(d.body, d.joint) @ np.array([0.05 + 0.035, side * (f.size[1] - 0.06), f.size[2] * 0.55, 1.0]))[:3]
    for name, d in b.world.doors.items():
        if d.lever is None:
            continue
        T = link(d.body, d.lever)
        for side in (1.0, -1.0):
            out[f"{name}/lever{'+' if side > 0 else '-'}"] = (T @ np.array([-0.06, side * 0.055, 0.0, 1.0]))[:3]
    return out


def make_frames(seeds: list[int], robot: str, views: int, people: bool = True, log: Callable[[str], None] = print,
                handles: bool = True, objects: bool = True, world: str = "apartment") -> list[Frame]:
    """Render the frames: per seed, per placement location with objects, ``views`` viewpoints, in ``world``
    (a name, a file or generated:SEED; the detector is trained on the apartment only)."""
    from sim.backend import SimBackend

    from sim.worlds.loader import load_world

    frames: list[Frame] = []
    for seed in seeds:
        spec = load_world(world, seed=seed)
        by_loc: dict[str, list] = {}
        for o in spec.objects:
            if o.on:
                by_loc.setdefault(o.on, []).append(o)
        lib = spec.library
        plan: list[tuple[str, tuple[float, float, float], np.ndarray]] = []  # (location, approach, look-at target)
        for loc, objs in by_loc.items() if objects else ():
            f = next((f for f in spec.geometry.furniture if f.name == loc), None)
            if f is None or f.approach is None or f.kind == "refrigerator":
                continue  # inside a closed refrigerator nothing is seen
            plan.append((loc, f.approach, np.mean([[o.x, o.y, o.z + lib[o.name].size[2] / 2] for o in objs], axis=0)))
        if handles:
            plan.extend(handle_views(spec))
        for loc, (ax, ay, ayaw), target in plan:
            for v in range(views):
                side = 0.0 if v == 0 else (0.12 if v % 2 else -0.12) * math.ceil(v / 2)
                yaw = math.radians(ayaw)
                px, py = ax - side * math.sin(yaw), ay + side * math.cos(yaw)
                face = math.degrees(math.atan2(target[1] - py, target[0] - px))
                # a robot that arrived there: its localiser initialised where it stands (as after
                # a drive), not a kidnap it must recover from
                try:
                    b = SimBackend(robot, world=spec, seed=seed, people=people, echo=None, start=(px, py, face))
                except Exception as exc:  # a viewpoint inside a person or a chair: skip it
                    log(f"seed {seed} {loc} view {v}: {exc}")
                    continue
                try:
                    _look(b, target, robot)
                    for _ in range(40):  # until the localiser has taken its at-rest updates
                        st = b.robot.base.localisation
                        if st.state == "tracking" and st.consistency >= 0.8 and b.ticks >= 20:
                            break
                        b.step(0.05)
                    img = b.oracle.segmentation()
                    T = camera_pose(b.robot, img)
                    tp = b.oracle.robot_pose()
                    est = b.robot.base.pose
                    T_true = tp.matrix() @ np.linalg.inv(est.matrix()) @ img.pose
                    truth = {name: b.oracle.object_pose(name) for name in b.world.objects}
                    err = math.hypot(est.x - tp.x, est.y - tp.y)
                    frames.append(Frame(seed, robot, loc, v, img, img.segmentation, b.oracle.names, T, T_true, truth,
                                        handles=true_handles(b) if loc.startswith("handle:") else {}, localisation_error_m=err))
                finally:
                    b.close()
        log(f"seed {seed}: {sum(1 for fr in frames if fr.seed == seed)} frames")
    return frames


def object_boxes(frame: Frame, min_pixels: int = 150, border: int = 2) -> list[tuple[str, tuple[int, int, int, int], int]]:
    """(name, box, pixels) of each object the oracle's segmentation shows whole enough to judge."""
    seg = frame.segmentation
    h, w = seg.shape
    out = []
    objects = set(frame.truth)
    for bid in np.unique(seg):
        name = frame.names.get(int(bid))
        if name not in objects:
            continue
        vs, us = np.nonzero(seg == bid)
        if len(vs) < min_pixels:
            continue
        box = (int(us.min()), int(vs.min()), int(us.max()), int(vs.max()))
        if box[0] < border or box[1] < border or box[2] >= w - border or box[3] >= h - border:
            continue  # cut by the image border: no method can place it
        out.append((name, box, len(vs)))
    return out


def _localisation_at(fr: Frame, p: np.ndarray) -> float:
    """How far the believed camera pose moves a true point ``p``: a perfect camera-frame measurement
    put into ``map`` through the localiser's estimate lands this far from the truth."""
    q = fr.T_cam @ np.linalg.inv(fr.T_cam_true) @ np.append(p, 1.0)
    return float(np.linalg.norm(q[:3] - p))


def _pct(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else math.nan


def geometry(frames: list[Frame], args: argparse.Namespace) -> list[dict]:
    """Object position and yaw errors of the per-object pipeline, against the oracle."""
    lib: dict[str, ObjectClass] = load_library(ROOT / "sim" / "worlds" / "apartment.yaml")
    pos_map, pos_cam, yaws, pos_pca = [], [], [], []
    loc_at: list[float] = []  # where the believed camera puts the true point: the map error a perfect perception would make
    views_of: dict[tuple[int, str], list] = {}  # (seed, location) -> (view, object, pose, truth) of each view
    per_obj: list[dict] = []
    n_obj = n_fail = 0
    for fr in frames:
        tracker = PlaneTracker()
        pts, _ = cloud_in_map(fr.image, fr.T_cam, stride=4, max_depth=4.0)
        tracker.update(pts, fr.image.stamp)
        for name, box, npx in object_boxes(fr):
            cls = lib.get(name)
            n_obj += 1
            oc = object_cloud(fr.image, box, fr.T_cam, tracker=tracker)
            if oc is None:
                n_fail += 1
                continue
            op = object_pose(name, oc, fr.T_cam, cls, refine=args.refine)
            views_of.setdefault((fr.seed, fr.location), []).append((fr.view, name, op, fr.truth[name][:3, 3]))
            pp = object_pose(name, oc, fr.T_cam, cls, refine="pca")
            T = fr.truth[name]
            truth = T[:3, 3]
            est = np.array(op.position)
            e_map = float(np.linalg.norm(est - truth))
            # perception alone: the estimate in the believed camera frame against the truth in the true one
            cam_est = np.linalg.inv(fr.T_cam) @ np.append(est, 1.0)
            cam_true = np.linalg.inv(fr.T_cam_true) @ np.append(truth, 1.0)
            e_cam = float(np.linalg.norm(cam_est[:3] - cam_true[:3]))
            pos_map.append(e_map)
            loc_at.append(_localisation_at(fr, truth))
            pos_cam.append(e_cam)
            pos_pca.append(float(np.linalg.norm(np.array(pp.position) - truth)))
            row = {"seed": fr.seed, "location": fr.location, "view": fr.view, "object": name, "pixels": npx,
                   "points": op.n_points, "err_map_cm": round(100 * e_map, 2), "err_cam_cm": round(100 * e_cam, 2)}
            if cls is not None and cls.elongated:
                tyaw = math.atan2(T[1, 0], T[0, 0])
                if cls.size[1] > cls.size[0]:
                    tyaw += math.pi / 2
                ye = math.degrees(yaw_error(op.yaw, tyaw))
                yaws.append(ye)
                row["yaw_err_deg"] = round(ye, 1)
            per_obj.append(row)
    if args.jsonl_objects:
        for r in per_obj:
            print(json.dumps({"section": "geometry", "kind": "object", **r}))
    # the object memory fuses the views of an object that stayed (skills/perception/memory.py):
    # each location's views in turn, from their own standpoints (own localisation errors)
    from skills.perception.memory import ObjectMemory

    fused = []
    for group in views_of.values():
        mem = ObjectMemory()
        truth_of = {}
        for view in sorted({v for v, *_ in group}):
            mem.update([op for v, _, op, _ in group if v == view], float(view))
            truth_of.update({name: t for v, name, _, t in group if v == view})
        fused += [float(np.linalg.norm(np.array(e.pose.position) - truth_of[e.pose.label]))
                  for e in mem.entries if e.fused >= 2 and e.pose.label in truth_of]
    loc = [fr.localisation_error_m for fr in frames]
    rows = [
        {"metric": "frames", "value": len(frames), "target": 200, "ok": len(frames) >= 200},
        {"metric": "objects judged", "value": n_obj, "failed": n_fail},
        {"metric": "localisation error median (cm)", "value": round(100 * statistics.median(loc), 2) if loc else None},
        {"metric": "  its share at the objects: the believed camera's error moved to each object (cm), the map-frame floor of a perfect perception",
         "value": round(100 * statistics.median(loc_at), 2) if loc_at else None, "p90": round(100 * _pct(loc_at, 90), 2) if loc_at else None},
        {"metric": f"object position error median, map (cm), {args.refine}", "value": round(100 * statistics.median(pos_map), 2) if pos_map else None,
         "p90": round(100 * _pct(pos_map, 90), 2), "target": TARGETS["position_median_cm"],
         "ok": bool(pos_map) and 100 * statistics.median(pos_map) <= TARGETS["position_median_cm"]},
        {"metric": f"object position error median, camera frame (cm), {args.refine}", "value": round(100 * statistics.median(pos_cam), 2) if pos_cam else None,
         "p90": round(100 * _pct(pos_cam, 90), 2), "target": TARGETS["position_median_cm"],
         "ok": bool(pos_cam) and 100 * statistics.median(pos_cam) <= TARGETS["position_median_cm"]},
        {"metric": f"object position error median, map (cm), {args.refine}, the views fused in memory (n={len(fused)})",
         "value": round(100 * statistics.median(fused), 2) if fused else None, "p90": round(100 * _pct(fused, 90), 2) if fused else None,
         "target": TARGETS["position_median_cm"], "ok": bool(fused) and 100 * statistics.median(fused) <= TARGETS["position_median_cm"]},
        {"metric": "object position error median, map (cm), centroid only (3.1.3)", "value": round(100 * statistics.median(pos_pca), 2) if pos_pca else None,
         "p90": round(100 * _pct(pos_pca, 90), 2)},
        {"metric": "yaw error of elongated objects median (deg)", "value": round(statistics.median(yaws), 1) if yaws else None,
         "p90": round(_pct(yaws, 90), 1), "n": len(yaws), "target": TARGETS["yaw_median_deg"],
         "ok": bool(yaws) and statistics.median(yaws) <= TARGETS["yaw_median_deg"]},
    ]
    return rows


def handles(frames: list[Frame], args: argparse.Namespace) -> list[dict]:
    """Handle grasp points of the primary vertical surface in view, against the bars' true centres."""
    from skills.perception.furniture import find_handles

    e_map, e_cam, ms = [], [], []
    loc_at: list[float] = []
    seen = found = 0
    kinds: dict[str, int] = {}
    by_kind: dict[str, list[float]] = {}
    for fr in frames:
        if not fr.handles:
            continue
        t0 = time.perf_counter()
        pts, _ = cloud_in_map(fr.image, fr.T_cam, stride=3, max_depth=2.5)
        hs = find_handles(pts, fr.T_cam[:3, 3], stamp=fr.image.stamp)
        ms.append((time.perf_counter() - t0) * 1e3)
        K = fr.image.intrinsics
        inv_true = np.linalg.inv(fr.T_cam_true)
        inv_est = np.linalg.inv(fr.T_cam)
        for key, p in fr.handles.items():
            pc = inv_true @ np.append(p, 1.0)  # visible: in front of the camera, inside the image, unoccluded
            if pc[2] <= 0.1:
                continue
            u, v = K.fx * pc[0] / pc[2] + K.cx, K.fy * pc[1] / pc[2] + K.cy
            if not (10 <= u < K.width - 10 and 10 <= v < K.height - 10):
                continue
            z = fr.image.depth[int(v), int(u)]
            if not np.isfinite(z) or z < pc[2] - 0.03:
                continue  # behind something (the other side of a door)
            seen += 1
            best = None
            for h in hs:
                hc = inv_est @ np.append(h.position, 1.0)
                dc = float(np.linalg.norm(hc[:3] - pc[:3]))
                if best is None or dc < best[0]:
                    best = (dc, float(np.linalg.norm(np.array(h.position) - p)), h.kind)
            what = "lever" if "lever" in key else ("drawer" if "drawer" in key else "fridge")
            if best is not None and best[0] < 0.05:
                found += 1
                e_cam.append(best[0])
                e_map.append(best[1])
                loc_at.append(_localisation_at(fr, p))
                kinds[f"{what} as {best[2]}"] = kinds.get(f"{what} as {best[2]}", 0) + 1
                by_kind.setdefault(what, []).append(best[0])
            else:
                by_kind.setdefault(what, []).append(math.inf)
    med = lambda v: round(100 * statistics.median(v), 2) if v else None  # noqa: E731
    return [
        {"metric": "handle frames", "value": sum(1 for f in frames if f.handles)},
        {"metric": "visible handles found within 5 cm", "value": f"{found}/{seen}", "kinds": kinds},
        {"metric": "handle position error median, map (cm)", "value": med(e_map), "p90": round(100 * _pct(e_map, 90), 2) if e_map else None,
         "target": TARGETS["handle_median_cm"], "ok": bool(e_map) and 100 * statistics.median(e_map) <= TARGETS["handle_median_cm"]},
        {"metric": "handle position error median, camera frame (cm)", "value": med(e_cam), "p90": round(100 * _pct(e_cam, 90), 2) if e_cam else None,
         "target": TARGETS["handle_median_cm"], "ok": bool(e_cam) and 100 * statistics.median(e_cam) <= TARGETS["handle_median_cm"]},
        {"metric": "handle search per frame (ms)", "value": round(statistics.median(ms), 1) if ms else None},
        {"metric": "  the localiser's share at the handles (cm): the map-frame floor of a perfect perception",
         "value": med(loc_at), "p90": round(100 * _pct(loc_at, 90), 2) if loc_at else None},
    ] + [{"metric": f"  {k}: found / camera-frame error median (cm)",
          "value": f"{sum(np.isfinite(v))}/{len(v)} / {round(100 * statistics.median([x for x in v if np.isfinite(x)]), 2) if any(np.isfinite(v)) else None}"}
         for k, v in sorted(by_kind.items())]


def _o3d_object(o3d: Any, image: RGBDImage, box: tuple[int, int, int, int], T: np.ndarray, eps: float) -> np.ndarray | None:
    """Open3D doing the same steps: crop -> points -> segment_plane -> cluster_dbscan -> mean + covariance."""
    from skills.perception.cloud import backproject

    u0, v0, u1, v1 = box
    p, _ = backproject(image.depth, image.intrinsics, (u0 - 3, v0 - 3, u1 + 4, v1 + 4), 1, 4.0)
    if len(p) < 30:
        return None
    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(transform(p, T)))
    _, inl = pc.segment_plane(0.01, 3, 200)
    q = pc.select_by_index(inl, invert=True)
    lab = np.asarray(q.cluster_dbscan(eps, 10))
    if not (lab >= 0).any():
        return None
    big = np.bincount(lab[lab >= 0]).argmax()
    obj = q.select_by_index(np.nonzero(lab == big)[0])
    c, _ = obj.compute_mean_and_covariance()
    return np.asarray(c)


def speed(frames: list[Frame], args: argparse.Namespace) -> list[dict]:
    """Per-object cloud + pose time, ours beside Open3D on the same crops."""
    lib = load_library(ROOT / "sim" / "worlds" / "apartment.yaml")
    ours_pca, ours_icp, ours_tracked, o3d_ms = [], [], [], []
    # CPU time of this thread beside the wall clock: on a shared machine the wall clock counts the
    # time other processes held the core (and Open3D's own helper threads are not in its figure)
    cpu_pca: list[float] = []
    cpu_icp: list[float] = []
    cpu_tracked: list[float] = []
    cpu_o3d: list[float] = []
    o3d = None
    o3d_note = ""
    if not args.no_open3d:
        try:
            import open3d as o3d  # type: ignore[no-redef]

            o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
            o3d_note = f"open3d {o3d.__version__}"
        except (ImportError, OSError) as exc:
            o3d_note = f"open3d unavailable ({exc})"
    for fr in frames[:: max(1, len(frames) // 60)]:
        tracker = PlaneTracker()
        pts, _ = cloud_in_map(fr.image, fr.T_cam, stride=4, max_depth=4.0)
        tracker.update(pts)
        for name, box, _ in object_boxes(fr):
            cls = lib.get(name)
            for store, cpu, kw in ((ours_pca, cpu_pca, {"tracker": None, "refine": "pca"}),
                                   (ours_tracked, cpu_tracked, {"tracker": tracker, "refine": "pca"}),
                                   (ours_icp, cpu_icp, {"tracker": tracker, "refine": "icp"})):
                t0, c0 = time.perf_counter(), time.thread_time()
                oc = object_cloud(fr.image, box, fr.T_cam, tracker=kw["tracker"])
                if oc is not None:
                    object_pose(name, oc, fr.T_cam, cls, refine=kw["refine"])  # type: ignore[arg-type]
                store.append((time.perf_counter() - t0) * 1e3)
                cpu.append((time.thread_time() - c0) * 1e3)
            if o3d is not None:
                t0, c0 = time.perf_counter(), time.thread_time()
                _o3d_object(o3d, fr.image, box, fr.T_cam, 0.01)
                o3d_ms.append((time.perf_counter() - t0) * 1e3)
                cpu_o3d.append((time.thread_time() - c0) * 1e3)

    def med(v: list[float]) -> float | None:
        return round(statistics.median(v), 2) if v else None

    rows = [
        {"metric": "per-object cloud + pose (ms), ours: crop, support plane, kNN clusters (organised grid), PCA", "value": med(ours_pca),
         "p90": round(_pct(ours_pca, 90), 2), "n": len(ours_pca), "target": TARGETS["object_ms"],
         "ok": bool(ours_pca) and statistics.median(ours_pca) <= TARGETS["object_ms"]},
        {"metric": "per-object cloud + pose (ms), ours: tracked planes + PCA", "value": med(ours_tracked), "p90": round(_pct(ours_tracked, 90), 2)},
        {"metric": "per-object cloud + pose (ms), ours: tracked planes + model ICP", "value": med(ours_icp), "p90": round(_pct(ours_icp, 90), 2)},
        {"metric": "per-object cloud + pose (ms), Open3D: segment_plane + cluster_dbscan + mean/cov", "value": med(o3d_ms),
         "p90": round(_pct(o3d_ms, 90), 2) if o3d_ms else None, "note": o3d_note},
        {"metric": "  the same, CPU time of the thread (ms): ours PCA / tracked + PCA / tracked + model ICP (the detect_objects default)",
         "value": " / ".join(str(med(v)) for v in (cpu_pca, cpu_tracked, cpu_icp)), "p90": round(_pct(cpu_icp, 90), 2) if cpu_icp else None,
         "target": TARGETS["object_ms"], "ok": bool(cpu_icp) and statistics.median(cpu_icp) <= TARGETS["object_ms"]},
        {"metric": "  the same, CPU time of the thread (ms): Open3D (its helper threads not counted)", "value": med(cpu_o3d)},
    ]
    return rows


def _resolve(name: str) -> Callable[[list[Frame], argparse.Namespace], list[dict]]:
    if ":" in name:
        mod, fn = name.split(":", 1)
        return getattr(importlib.import_module(mod), fn)
    return globals()[name]


def sections() -> list[str]:
    """This file's sections, then every ``benchmarks/_perception_*.py`` module's ``section``."""
    extra = [f"_perception_{p.stem[len('_perception_'):]}:section" for p in sorted(Path(__file__).parent.glob("_perception_*.py"))]
    return SECTIONS + extra


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="100-111", help="world seeds, e.g. 100-111 or 3,5,7 (default 100-111: 12 seeds, >= 200 frames)")
    ap.add_argument("--robot", default="hsr", choices=("hsr", "msr1"))
    ap.add_argument("--views", type=int, default=2, help="viewpoints per placement location (default 2)")
    ap.add_argument("--refine", default="icp", choices=("icp", "pca"), help="pose step judged: model ICP (default) or centroid + PCA")
    ap.add_argument("--no-people", action="store_true", help="leave the people out of the home")
    ap.add_argument("--views-of", default="all", choices=("all", "objects", "handles"),
                    help="which viewpoints to render: the placement locations, the handles, or both (default)")
    ap.add_argument("--no-open3d", action="store_true", help="skip the Open3D comparison")
    ap.add_argument("--people-seeds", default=None, help="scene seeds of the people section (default: --seeds), e.g. 460-519")
    ap.add_argument("--people-path", default="camera", choices=("camera", "robot", "both"),
                    help="people section: the head camera placed at each viewpoint (default), the robot standing "
                         "there and running detect_people's capture, or both")
    ap.add_argument("--sections", default=None, help="comma-separated sections to run (default: all)")
    ap.add_argument("--jsonl", action="store_true", help="one JSON object per metric row")
    from benchmarks._worlds import add_world_option

    add_world_option(ap)
    ap.add_argument("--jsonl-objects", action="store_true", help="also one JSON object per judged object")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(Path(__file__).parent))
    say = (lambda s: print(s, file=sys.stderr)) if args.jsonl else print
    t0 = time.perf_counter()
    wanted = set(args.sections.split(",")) if args.sections else None
    frames: list[Frame] = []
    if wanted is None or wanted - {"people"}:  # the people section makes its own frames
        frames = make_frames(parse_seeds(args.seeds), args.robot, args.views, people=not args.no_people, log=say,
                             handles=args.views_of != "objects", objects=args.views_of != "handles", world=args.world)
        say(f"{len(frames)} frames in {time.perf_counter() - t0:.0f} s")
    for sec in sections():
        short = sec.split(":")[0].removeprefix("_perception_")
        if wanted is not None and short not in wanted:
            continue
        rows = _resolve(sec)(frames, args)
        if short == "handles" and args.jsonl:
            rows = [{**r, "kinds": r["kinds"]} if "kinds" in r else r for r in rows]
        if args.jsonl:
            for r in rows:
                print(json.dumps({"section": short, **r}))
            continue
        from rich.console import Console
        from rich.table import Table

        t = Table(title=f"perception: {short} ({args.robot}, {args.world}, seeds {args.seeds})")
        for col in ("metric", "value", "p90", "target", "ok"):
            t.add_column(col, justify="left" if col == "metric" else "right")
        for r in rows:
            ok = r.get("ok")
            t.add_row(str(r["metric"]) + (f"  [{r['note']}]" if r.get("note") else ""), str(r.get("value")), str(r.get("p90", "")),
                      str(r.get("target", "")), "" if ok is None else ("yes" if ok else "NO"))
        Console(width=160).print(t)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
