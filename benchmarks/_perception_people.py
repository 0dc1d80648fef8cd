"""Section ``people`` of ``homebot bench perception``: posture, gesture, position and looks of people.

Its own frames (the object frames seldom hold a person): for each of ``--people-seeds`` (default
``--seeds``) a scene of one to three random people (standing, sitting on the couch or a chair,
lying on the bed; random gesture, clothing, height, gender, age group, glasses), each seen from
1.7 to 3.3 m in front, sensor noise on (sim/people_scenes.py). Two paths (``--people-path``):

* ``camera``: the HSR's head camera placed at the viewpoint, posed exactly (perception alone);
* ``robot``: the same scenes and viewpoints through the robot: the HSR stands there (its localiser
  initialised where it stands and settled on its lidar), turns its head to the person and runs
  what ``detect_people`` runs (``skills.perception.people_skills.look``: its own noisy capture,
  posed from its believed pose, and its lidar scan for leg clusters). The robot's own camera
  height and the localiser's error are in these figures.

Accuracy counts a person not found as wrong; a viewpoint where the robot cannot stand (its base
would start inside furniture) is skipped and counted.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
from _learned_metrics import TARGETS, _word, parse_seeds, people_section


def _rows(r: dict, path: str) -> list[dict]:
    pm = r["position_median_m"]
    out = [
        {"metric": f"{path}: people found ({r['frames']} people{', ' + str(r['skipped']) + ' viewpoints skipped' if r.get('skipped') else ''})",
         "value": round(r["found"], 3)},
        {"metric": f"{path}: person pose accuracy", "value": round(r["pose"], 3), "target": f">= {TARGETS['pose']}",
         "ok": r["pose"] >= TARGETS["pose"]},
        {"metric": f"{path}: person gesture accuracy", "value": round(r["gesture"], 3), "target": f">= {TARGETS['gesture']}",
         "ok": r["gesture"] >= TARGETS["gesture"]},
        {"metric": f"{path}: person position error (m, median)", "value": round(pm, 3), "p90": round(r["position_p90_m"], 3),
         "target": f"<= {TARGETS['position_m']}", "ok": pm <= TARGETS["position_m"]},
        {"metric": f"{path}: shirt colour / clothing / gender / age group / glasses accuracy",
         "value": " / ".join(f"{r[k]:.2f}" for k in ("colour", "clothing", "gender", "age", "glasses"))},
        {"metric": f"{path}: height error (m, median)", "value": round(r["height_median_error_m"], 3)},
        {"metric": f"{path}: people perception time per frame (ms, median)", "value": round(r["ms"], 0)},
    ]
    if "localisation_median_m" in r:
        out.append({"metric": f"{path}: localisation error at the viewpoints (m, median)", "value": round(r["localisation_median_m"], 3)})
    return out


def section(frames, args: argparse.Namespace) -> list[dict]:  # type: ignore[no-untyped-def]
    seeds = parse_seeds(getattr(args, "people_seeds", None) or args.seeds)
    path = getattr(args, "people_path", "camera")
    out: list[dict] = []
    if path in ("camera", "both"):
        out += _rows(people_section(seeds), "camera placed")
    if path in ("robot", "both"):
        out += _rows(robot_people_section(seeds, getattr(args, "robot", "hsr")), f"through the {getattr(args, 'robot', 'hsr')}")
    return out


def _robot_frames(seeds: list[int], robot: str, skipped: list[str]) -> Iterator[tuple[Any, Any, float]]:
    """(scene frame, the robot's view of it as people, localisation error) per person."""
    from sim.backend import SimBackend
    from sim.people_scenes import people_frames
    from skills.perception.people import PeopleDetector
    from skills.perception.people_skills import look

    det = PeopleDetector()
    # one seed's scene frames are made before any robot is staged: a second physics client (and
    # its renderer) alive while the scene renders changed what the scene's camera saw
    scenes = (fr for seed in seeds for fr in list(people_frames("apartment", [seed])))
    for fr in scenes:
        truth = next(p for p in fr.truth if p.name == fr.target)
        eye = fr.image.pose[:3, 3]
        x, y = truth.pose[0], truth.pose[1]
        yaw = math.degrees(math.atan2(y - eye[1], x - eye[0]))
        try:
            b = SimBackend(robot, world=fr.world, seed=fr.seed, people=True, echo=None, start=(float(eye[0]), float(eye[1]), yaw))
        except Exception as exc:  # noqa: BLE001 - the base would start inside furniture or a person
            skipped.append(f"seed {fr.seed} {truth.name}: {exc}")
            continue
        try:
            if truth.posture == "lying":
                target = [x, y, 0.7]
            else:
                target = [x, y, 0.55 * truth.height + (0.225 if truth.posture == "sitting" else 0.0)]
            if b.robot.has("head"):
                h = b.robot.head.look_at([float(v) for v in target])
                for _ in range(80):
                    b.step(0.05)
                    if h.done:
                        break
            for _ in range(40):  # until the localiser has taken its at-rest updates
                st = b.robot.base.localisation
                if st.state == "tracking" and st.consistency >= 0.8 and b.ticks >= 20:
                    break
                b.step(0.05)
            t0 = time.perf_counter()
            found = look(b.robot, det)
            ms = 1000 * (time.perf_counter() - t0)
            tp, est = b.oracle.robot_pose(), b.robot.base.pose
            yield fr, found, ms, math.hypot(est.x - tp.x, est.y - tp.y)
        finally:
            b.close()


def robot_people_section(seeds: list[int], robot: str = "hsr") -> dict:
    """The people section's figures with every frame seen through the robot (see the module's docstring)."""
    rows, loc = [], []
    skipped: list[str] = []
    for fr, found, ms, err in _robot_frames(seeds, robot, skipped):
        truth = next(p for p in fr.truth if p.name == fr.target)
        loc.append(err)
        best = min(found, key=lambda p: math.dist(p.position[:2], truth.pose[:2]), default=None)
        if best is not None and math.dist(best.position[:2], truth.pose[:2]) > 0.5:
            best = None
        row: dict = {"seed": fr.seed, "name": truth.name, "posture": truth.posture, "gesture": truth.gesture, "ms": ms,
                     "found": best is not None}
        if best is not None:
            row.update(error=math.dist(best.position[:2], truth.pose[:2]), pose_ok=best.pose == truth.posture,
                       gesture_ok=best.gesture == truth.gesture, colour_ok=best.shirt_colour == _word(truth.clothing.colour),
                       clothing_ok=best.clothing == truth.clothing.type.replace("-", " "), gender_ok=best.gender == truth.gender,
                       age_ok=best.age_group == truth.age_group,
                       glasses_ok=None if best.glasses is None else best.glasses == truth.glasses,
                       height_error=abs((best.height or 0) - truth.height))
        rows.append(row)
    ok = [r for r in rows if r["found"]]
    n = len(rows)
    nan = float("nan")

    def rate(key: str) -> float:
        vals = [r[key] for r in ok if r.get(key) is not None]
        return sum(vals) / len(vals) if vals else nan

    return {"frames": n, "skipped": len(skipped), "skipped_why": skipped, "found": len(ok) / n if n else nan,
            "pose": sum(r.get("pose_ok", False) for r in rows) / n if n else nan,
            "gesture": sum(r.get("gesture_ok", False) for r in rows) / n if n else nan,
            "position_median_m": statistics.median(r["error"] for r in ok) if ok else nan,
            "position_p90_m": float(np.percentile([r["error"] for r in ok], 90)) if ok else nan,
            "colour": rate("colour_ok"), "clothing": rate("clothing_ok"), "gender": rate("gender_ok"), "age": rate("age_ok"),
            "glasses": rate("glasses_ok"),
            "height_median_error_m": statistics.median(r["height_error"] for r in ok) if ok else nan,
            "ms": statistics.median(r["ms"] for r in rows) if rows else nan,
            "localisation_median_m": statistics.median(loc) if loc else nan, "rows": rows}
