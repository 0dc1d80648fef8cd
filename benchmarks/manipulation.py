#!/usr/bin/env python3
"""Manipulation success rates and times: every arm motion, place, door, drawer and refrigerator over seeded scenes.

Each episode builds a seeded scene (``benchmarks/_manipulation_scenes.py``: the object, its pose,
the support's height and the robot's start drawn by the seed), measures the object from the
robot's own depth image around where the world file put it (perception on: nothing comes from
the oracle before the run), runs the skill through the engine, and judges the result from the
world's truth afterwards (oracle): the object is in the gripper and off its support (pick
motions), on the target surface (place), the door open more than 60 degrees, the drawer out more
than 20 cm, the refrigerator door open more than 60 degrees (even seeds the lab's, odd seeds the
apartment kitchen's, its hinge beside a wall), and for the hand-overs with a simulated person's
hand (``sim.people_hands``) the object in the gripper (``take``) or in the person's hand
(``hand_over``).

    homebot bench manipulation [--robot hsr|msr1] [--seeds 100-149] [--only high_horizontal,door] [--perception pipeline|depth] [--jsonl]

Tune on seeds 0-19; report other seeds. Targets: each arm motion, place and hand-over 95 %; door,
drawer and refrigerator 90 %. An episode the robot's hardware cannot do (suction on the MSR-1) is listed as
such and counted as neither.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import numpy as np
from _manipulation_scenes import scene

PICKS = ("high_horizontal", "high_vertical", "medium_straight", "low_horizontal", "low_vertical", "suction")
WHOLE_BODY = ("door", "drawer", "fridge")
HANDS = ("hand_over", "take")
VERBOSE = False
TARGETS = {**{m: 0.95 for m in PICKS}, "place": 0.95, "door": 0.90, "drawer": 0.90, "fridge": 0.90, "home_pick": 0.95,
           "hand_over": 0.95, "take": 0.95}
WORLD: str | None = None
"""--world: episodes ``home_pick`` in that home instead of the one-room scenes."""


def _seeds(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out += list(range(int(a), int(b or a) + 1))
    return out


def run_skill(b, skill: str, params: dict, inputs: dict, max_time: float = 150.0, hooks: tuple = ()):  # type: ignore[no-untyped-def]
    from engine.blackboard import Blackboard
    from engine.clock import SimClock
    from engine.node import SkillNode
    from engine.runner import Runner

    bb = Blackboard()
    for k, v in inputs.items():
        bb.set(k, v)
    logs: list[str] = []
    r = Runner(SkillNode(skill, params), backend=b, clock=SimClock(0.05), blackboard=bb, max_time=max_time,
               log=lambda path, msg: logs.append(msg), hooks=list(hooks))
    res = r.run()
    return res.outcome, r.clock.now(), logs, res.blackboard


PERCEPTION = "pipeline"
"""--perception: ``pipeline`` (detect_objects' pose, the depth stand-in where it gives none) or ``depth``."""
SOURCE: dict[str, str] = {}


def measure(b, name: str):  # type: ignore[no-untyped-def]
    """The object as perception measured it around its world-file spot (``PERCEPTION``); which
    measurement it was is kept in ``SOURCE["last"]`` for the episode's line."""
    from _manipulation_scenes import perceive, perceive_pipeline

    if PERCEPTION == "depth":
        SOURCE["last"] = "depth"
        return perceive(b, name)
    got = perceive_pipeline(b, name)
    if got is None:
        return None
    SOURCE["last"] = got[2]
    return got[0], got[1]


def pick_episode(motion: str, robot: str, seed: int) -> dict:
    from sim.backend import SimBackend

    sc = scene(motion, robot, seed)
    b = SimBackend(robot, world=sc.path, seed=seed, echo=None, people=False)
    try:
        if motion == "suction" and not b.robot.has("suction"):
            out, t, logs, _ = run_skill(b, "pick", {"motion": "suction"}, {"object": _dummy(sc)})
            return {"outcome": out, "success": None, "time": t, "reason": logs[-1] if logs else ""}
        seen = measure(b, sc.object)
        if seen is None:
            return {"outcome": "not_seen", "success": False, "time": 0.0, "reason": "the depth stand-in saw nothing"}
        obj, surf = seen
        z0 = float(b.oracle.object_pose(sc.object)[2, 3])
        out, t, logs, _ = run_skill(b, "pick", {"motion": motion}, {"object": obj, "surface": surf})
        held = _held(b, sc.object)
        lifted = float(b.oracle.object_pose(sc.object)[2, 3]) - z0
        ok = held and (lifted > 0.03 or _off_support(b, sc))
        return _judged(out, t, logs, ok, held=held, lifted=round(lifted, 3))
    finally:
        b.close()


def _judged(out: str, t: float, logs: list[str], ok: bool, **fields: object) -> dict:
    """One episode's line: the skill's outcome, the verdict from the truth, the figures that
    judged it, the skill's last word when it failed (and its whole log with ``--verbose``)."""
    res = {"outcome": out, "success": bool(ok), "time": t, **fields, "reason": "" if ok else (logs[-1] if logs else "")}
    if VERBOSE:
        res["log"] = logs
    return res


def _dummy(sc):  # type: ignore[no-untyped-def]
    from skills.perception.models import ObjectPose

    return ObjectPose(label=sc.object, position=[0.0, 0.0, 0.8], extent=[0.15, 0.1, 0.003])


def _held(b, name: str) -> bool:  # type: ignore[no-untyped-def]
    r = b.robot
    tips = sum(r.frame_pose(n)[:3, 3] for n in r.description.gripper.tip_links) / 2
    d = float(np.linalg.norm(b.oracle.object_pose(name)[:3, 3] - tips))
    if r.has("suction") and r.suction.holding:
        return d < 0.15
    return d < 0.08


def _off_support(b, sc) -> bool:  # type: ignore[no-untyped-def]
    """The object is no longer above its table's top (carried away from it)."""
    if sc.table is None:
        return float(b.oracle.object_pose(sc.object)[2, 3]) > 0.1
    spec = b.spec.pieces[sc.table] if hasattr(b.spec, "pieces") else None
    if spec is None:
        return False
    p = b.oracle.object_pose(sc.object)[:3, 3]
    c, s = math.cos(-spec.yaw), math.sin(-spec.yaw)
    dx, dy = p[0] - spec.x, p[1] - spec.y
    lx, ly = c * dx - s * dy, s * dx + c * dy
    size = spec.size if hasattr(spec, "size") else (0.6, 1.0, 0.75)
    return abs(lx) > size[0] / 2 or abs(ly) > size[1] / 2


def door_episode(kind: str, robot: str, seed: int) -> dict:
    """The lab door from a seeded start in the lab (0.6-1.4 m before it, +-0.4 m sideways, +-30 deg)."""
    from sim.backend import SimBackend

    rng = np.random.default_rng([seed, 11])
    start = (float(rng.uniform(2.6, 3.4)), float(rng.uniform(1.6, 2.4)), float(rng.uniform(-30, 30)))
    b = SimBackend(robot, world="lab", seed=seed, echo=None, people=False, start=start)
    try:
        out, t, logs, _ = run_skill(b, "open_door", {"door": "lab door", "drive_through": True}, {})
        hinge = math.degrees(b.oracle.door_angles("lab door")[0])
        inside = b.oracle.robot_pose().x > 4.3
        ok = hinge > 60.0 and inside
        return _judged(out, t, logs, ok, door_deg=round(hinge, 1), inside=inside)
    finally:
        b.close()


def drawer_episode(kind: str, robot: str, seed: int) -> dict:
    """A cabinet drawer in the lab (seeded: which drawer, the start 0.5-1.2 m before the cabinet,
    +-0.4 m sideways, +-30 deg): open_drawer; success: that drawer out more than 20 cm (truth) and the skill said so.
    The MSR-1's arm does not reach the bottom drawer's handle (0.2 m): it draws drawers 2-3."""
    from sim.backend import SimBackend

    rng = np.random.default_rng([seed, 12])
    k = int(rng.integers(1 if robot == "hsr" else 2, 4))
    start = (float(rng.uniform(5.3, 5.9)), float(rng.uniform(0.7, 1.3)), float(rng.uniform(-30, 30)))
    b = SimBackend(robot, world="lab", seed=seed, echo=None, people=False, start=start)
    try:
        out, t, logs, _ = run_skill(b, "open_drawer", {"drawer": k}, {})
        opening = b.oracle.drawer_opening(f"drawer cabinet/drawer_{k}")
        ok = opening > 0.2 and out == "succeeded"  # out by truth, and the skill knew it
        return _judged(out, t, logs, ok, drawer=k, opening=round(opening, 3))
    finally:
        b.close()


def fridge_episode(kind: str, robot: str, seed: int) -> dict:
    """A refrigerator from a seeded start (0.5-1.1 m before it, +-0.4 m sideways, +-30 deg):
    even seeds the lab's (room on both sides), odd seeds the apartment kitchen's (its hinge 0.18 m
    from the wall: the robot cannot turn about the hinge past ~50 deg and sweeps the door open);
    open_fridge; success: its door open more than 60 degrees (truth) and the skill said so."""
    from sim.backend import SimBackend

    rng = np.random.default_rng([seed, 13])
    if seed % 2 == 0:
        world = "lab"
        start = (float(rng.uniform(5.0, 5.6)), float(rng.uniform(2.6, 3.3)), float(rng.uniform(-30, 30)))
    else:  # the kitchen's approach pose is (0.6, 7.55, 90): the wall at x = 0.05
        world = "apartment"
        start = (float(rng.uniform(0.4, 1.0)), float(rng.uniform(7.05, 7.65)), 90.0 + float(rng.uniform(-30, 30)))
    b = SimBackend(robot, world=world, seed=seed, echo=None, people=False, start=start)
    try:
        out, t, logs, _ = run_skill(b, "open_fridge", {}, {})
        deg = math.degrees(b.oracle.fridge_angle("refrigerator"))
        ok = deg > 60.0 and out == "succeeded"  # open by truth, and the skill knew it
        return _judged(out, t, logs, ok, world=world, door_deg=round(deg, 1))
    finally:
        b.close()


def place_episode(kind: str, robot: str, seed: int) -> dict:
    """Pick the object (whatever motion the rules choose), then place it on the second table."""
    from sim.backend import SimBackend

    sc = scene("place", robot, seed)
    b = SimBackend(robot, world=sc.path, seed=seed, echo=None, people=False)
    try:
        seen = measure(b, sc.object)
        if seen is None:
            return {"outcome": "not_seen", "success": False, "time": 0.0, "reason": "the depth stand-in saw nothing"}
        obj, surf = seen
        out, t1, logs, bb = run_skill(b, "pick", {}, {"object": obj, "surface": surf})
        if out != "succeeded":
            return {"outcome": "pick_" + out, "success": False, "time": t1, "reason": logs[-1] if logs else ""}
        out, t2, logs2, _ = run_skill(b, "place", {"on": sc.place_table}, {"held_grasp": bb.get("held_grasp")})
        spec = b.spec.pieces[sc.place_table]
        p = b.oracle.object_pose(sc.object)
        c, s_ = math.cos(-spec.yaw), math.sin(-spec.yaw)
        dx, dy = p[0, 3] - spec.x, p[1, 3] - spec.y
        lx, ly = c * dx - s_ * dy, s_ * dx + c * dy
        top = max(z for z in [spec.surfaces["top"].center[2]]) if hasattr(spec, "surfaces") else 0.75
        on = abs(lx) < 0.25 and abs(ly) < 0.4 and abs(p[2, 3] - top) < 0.2 and p[2, 3] > top and not _held(b, sc.object) \
            and not b.oracle.in_hand(sc.object)  # a big carton still held over the top is no place
        ok = on and out == "succeeded"  # on the table by truth, and the skill knew it
        res = {"outcome": out, "success": bool(ok), "time": t1 + t2, "reason": "" if ok else (logs2[-1] if logs2 else "not on the table")}
        if VERBOSE:
            res["log"] = logs + logs2
        return res
    finally:
        b.close()


def home_pick_episode(motion: str, robot: str, seed: int) -> dict:
    """In ``WORLD`` (seeded placements): the robot stands at the approach pose of a location with
    objects on its top (seeded choice), measures one of them (seeded) in depth and picks it (motion
    auto); success: in the gripper and lifted or carried off its top, by the oracle."""
    from sim.backend import SimBackend
    from sim.worlds.loader import load_world

    spec = load_world(WORLD or "apartment", seed=seed)
    rng = np.random.default_rng(seed)
    kinds = {f.name: f for f in spec.geometry.furniture}
    cands = [o for o in spec.objects if o.on and o.surface == "top" and kinds[o.on].approach is not None]
    if not cands:
        return {"outcome": "no_object", "success": None, "time": 0.0, "reason": "no object on a top in this home"}
    o = cands[int(rng.integers(len(cands)))]
    ax, ay, ayaw = kinds[o.on].approach
    b = SimBackend(robot, world=spec, seed=seed, echo=None, people=False, start=(ax, ay, ayaw))
    try:
        seen = measure(b, o.name)
        if seen is None:
            return {"outcome": "not_seen", "success": False, "time": 0.0, "object": o.name, "on": o.on,
                    "reason": "the depth stand-in saw nothing"}
        obj, surf = seen
        z0 = float(b.oracle.object_pose(o.name)[2, 3])
        out, t, logs, _ = run_skill(b, "pick", {}, {"object": obj, "surface": surf})
        held = _held(b, o.name)
        lifted = float(b.oracle.object_pose(o.name)[2, 3]) - z0
        # carried: lifted, or held away from above its top (the pick's carry pose is lower than a
        # 0.75 m table: the object comes off the support downwards)
        f = kinds[o.on]
        p = b.oracle.object_pose(o.name)[:3, 3]
        c, s_ = math.cos(math.radians(f.pose[2])), math.sin(math.radians(f.pose[2]))
        dx, dy = p[0] - f.pose[0], p[1] - f.pose[1]
        off = abs(c * dx + s_ * dy) > f.size[0] / 2 or abs(-s_ * dx + c * dy) > f.size[1] / 2
        ok = held and (lifted > 0.03 or off)
        return {"outcome": out, "success": bool(ok), "time": t, "object": o.name, "on": o.on, "held": held,
                "lifted": round(lifted, 3), "reason": "" if ok else (logs[-1] if logs else "")}
    finally:
        b.close()


def _seen_err(logs: list[str], stance: tuple[float, float, float]) -> float | None:
    """How far (m) the skill's last sighting of the person (its log: "a person seen at [x, y]",
    "from 1.3 m, the person is at [x, y]") was from where they truly stand; None if it logged none."""
    import re

    got = [m for line in logs for m in re.findall(r"(?:seen at|person is at) \[([-0-9.]+), ([-0-9.]+)\]", line)]
    if not got:
        return None
    x, y = map(float, got[-1])
    return round(math.hypot(x - stance[0], y - stance[1]), 3)


def hand_episode(kind: str, robot: str, seed: int) -> dict:
    """A person in a seeded room (``_manipulation_scenes.hand_scene``) and a simulated hand
    (``sim.people_hands``). ``take``: the person holds the object out and puts it in the robot's
    open hand (take_from_person); success: the skill said so and the object is in the gripper, off
    the floor (truth). ``hand_over``: the object is staged in the robot's hand; the robot holds it
    out, the person grips and pulls, the wrist feels it (hand_over); success: the skill said so
    and the object is in the person's hand, not the gripper (truth). The robot is told nothing of
    the person: the skill finds them with the people detector (its own camera) and faces them."""
    from _manipulation_scenes import hand_scene

    from sim.backend import SimBackend
    from sim.people_hands import PersonHand, stage_in_hand

    sc = hand_scene(kind, robot, seed)
    b = SimBackend(robot, world=sc.path, seed=seed, echo=None, people=True)
    try:
        hand = PersonHand(b, sc.person)
        if kind == "take":
            hand.give(sc.object)
            out, t, logs, _ = run_skill(b, "take_from_person", {"what": sc.object}, {}, hooks=(hand.hook,))
            for _ in range(10):
                b.step(0.05)
            # in the gripper: near the finger tips, or (a small fruit sinks into a palm-up hand,
            # deeper than the tips) squeezed between both fingers (the contacts' truth) by the palm
            palm = b.robot.frame_pose(b.robot.description.ee_link)[:3, 3]
            cradled = b.oracle.in_hand(sc.object) and float(np.linalg.norm(b.oracle.object_pose(sc.object)[:3, 3] - palm)) < 0.12
            held = _held(b, sc.object) or cradled
            z = float(b.oracle.object_pose(sc.object)[2, 3])
            ok = out == "succeeded" and held and z > 0.3
            return _judged(out, t, logs, ok, object=sc.object, held=held, z=round(z, 3), person=hand.events,
                           seen_err=_seen_err(logs, sc.stance))
        if not stage_in_hand(b, sc.object):
            return {"outcome": "not_staged", "success": False, "time": 0.0, "object": sc.object,
                    "reason": "staging could not put the object in the robot's hand"}
        hand.take()
        out, t, logs, _ = run_skill(b, "hand_over", {}, {}, hooks=(hand.hook,))
        for _ in range(20):
            hand.step(b.time)
            b.step(0.05)
        given = hand.holds(sc.object) and not _held(b, sc.object)
        ok = out == "succeeded" and given
        return _judged(out, t, logs, ok, object=sc.object, in_person_hand=given, person=hand.events,
                       seen_err=_seen_err(logs, sc.stance))
    finally:
        b.close()


EPISODES = {**{m: pick_episode for m in PICKS}, "place": place_episode, "door": door_episode, "drawer": drawer_episode,
            "fridge": fridge_episode, "hand_over": hand_episode, "take": hand_episode, "home_pick": home_pick_episode}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="homebot bench manipulation", description=__doc__.split("\n")[0],
                                 epilog="example: homebot bench manipulation --robot hsr --seeds 100-104 --only high_horizontal")
    ap.add_argument("--robot", choices=["hsr", "msr1"], default="hsr")
    ap.add_argument("--seeds", default="100-149", help="seed range, e.g. 100-149 or 1,5,9 (tune on 0-19, report others)")
    ap.add_argument("--only", default="", help="comma-separated subset of: " + ", ".join(list(PICKS) + ["place"] + list(WHOLE_BODY) + list(HANDS)))
    ap.add_argument("--jsonl", action="store_true", help="one JSON line per episode and per summary row")
    ap.add_argument("--log", action="store_true", help="add each episode's skill log to its JSON line")
    ap.add_argument("--perception", choices=["pipeline", "depth"], default="pipeline",
                    help="the object pose the skill gets: pipeline = detect_objects' (the depth stand-in where it "
                         "gives no pose of that label; each line's seen_by says which), depth = the depth stand-in only")
    ap.add_argument("--world", default=None, metavar="WORLD",
                    help="run home_pick episodes in this home (a name, a .yaml file or generated:SEED): the robot at a "
                         "location's approach pose picks an object there; default: the one-room scenes")
    args = ap.parse_args(argv)
    global VERBOSE, WORLD, PERCEPTION
    VERBOSE = args.log
    PERCEPTION = args.perception
    WORLD = args.world
    try:
        seeds = _seeds(args.seeds)
    except ValueError:
        print(f"error: --seeds {args.seeds!r} is not a range like 100-149", file=sys.stderr)
        return 1
    kinds = [k for k in args.only.split(",") if k] or (["home_pick"] if args.world else [k for k in EPISODES if k != "home_pick"])
    unknown = [k for k in kinds if k not in EPISODES]
    if unknown:
        print(f"error: unknown motion {unknown[0]!r}; known: {', '.join(EPISODES)}", file=sys.stderr)
        return 1
    rows = []
    for kind in kinds:
        results = []
        for seed in seeds:
            t0 = time.monotonic()
            try:
                res = EPISODES[kind](kind, args.robot, seed)
            except Exception as exc:  # noqa: BLE001 - a crash is a failed episode, reported
                res = {"outcome": "error", "success": False, "time": 0.0, "reason": f"{type(exc).__name__}: {exc}"}
            res.update(kind=kind, robot=args.robot, seed=seed, wall=round(time.monotonic() - t0, 1), seen_by=SOURCE.pop("last", None))
            results.append(res)
            if args.jsonl:
                print(json.dumps(res), flush=True)
        counted = [r for r in results if r["success"] is not None]
        rate = sum(r["success"] for r in counted) / len(counted) if counted else None
        times = [r["time"] for r in counted if r["success"]]
        rows.append({"kind": kind, "robot": args.robot, "episodes": len(counted), "not_possible": len(results) - len(counted),
                     "success_rate": rate, "target": TARGETS[kind], "mean_time_s": round(statistics.mean(times), 1) if times else None,
                     "ok": rate is not None and rate >= TARGETS[kind]})
    if args.jsonl:
        for r in rows:
            print(json.dumps({"summary": True, **r}))
        return 0
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"manipulation, {args.robot}, seeds {args.seeds} (perception on, oracle off; judged by the world's truth)")
    for c in ("motion", "episodes", "success", "target", "mean time (s)", "not possible"):
        t.add_column(c)
    for r in rows:
        rate = "-" if r["success_rate"] is None else f"{100 * r['success_rate']:.0f} %"
        t.add_row(r["kind"], str(r["episodes"]), f"[{'green' if r['ok'] else 'red'}]{rate}[/]", f"{100 * r['target']:.0f} %",
                  str(r["mean_time_s"] or "-"), str(r["not_possible"]))
    Console().print(t)
    return 0


if __name__ == "__main__":
    sys.exit(main())
