"""Competition missions run as a referee runs them: set the arena up, run the mission, score it.

Each :class:`Competition` names its mission file (``missions/competitions/``), a *stager* that
rewrites the seeded world's start as the rulebook's set-up says (the groceries on the table, the
misplaced objects, the guests at the door) and returns the mission's inputs (what the referee
announces), *cues* (a person who enters when the robot says something, e.g. the second guest),
and a *scorer* that reads the world's ground truth after the run - through the backend's oracle
and the simulator's people, which is where scoring belongs - and returns the score sheet: one
item per line of the rulebook's sheet, ``{"what", "expected", "observed", "ok", "points", "max"}``.

The sheets follow the rulebooks' shape (points per item: per object stored, per guest's name and
drink, per command); the point values are this project's, the rulebooks' own tables were not in
the reference material. GPSR is three commands drawn for the world (:func:`gpsr_episode`), each
staged and judged as ``homebot eval --commands`` does.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sim.referee import Stage, Truth, _person_spot

MISSIONS_DIR = Path(__file__).resolve().parents[1] / "missions" / "competitions"
CLOSED_KINDS = {"refrigerator", "drawer_cabinet"}


@dataclass
class Setup:
    """What the stager set up: the mission's inputs, the objects it placed (name -> location),
    and cues ``(words the robot says, person, [x, y, yaw_deg])``: that person walks in then."""

    inputs: dict[str, Any] = field(default_factory=dict)
    objects: dict[str, str] = field(default_factory=dict)
    people: dict[str, str] = field(default_factory=dict)  # name -> role (guest, operator, requester)
    cues: list[tuple[str, str, list[float]]] = field(default_factory=list)


@dataclass
class Competition:
    name: str
    title: str
    stage: Callable[[dict, random.Random], Setup]
    score: Callable[[Truth, Setup], list[dict]]

    @property
    def mission(self) -> Path:
        return MISSIONS_DIR / f"{self.name}.yaml"


# ------------------------------------------------------------------------------ world helpers
def _furniture(d: dict, name: str) -> dict | None:
    return next((f for f in d.get("furniture", []) if f["name"] == name), None)


def on_piece(d: dict, xyz: tuple[float, float, float] | None, piece: str, margin: float = 0.08) -> bool:
    """The object at ``xyz`` rests on (or in) the piece: inside its footprint, off the floor."""
    f = _furniture(d, piece)
    if f is None or xyz is None:
        return False
    x, y, yaw = f["pose"][0], f["pose"][1], math.radians(f["pose"][2])
    dx, dy = xyz[0] - x, xyz[1] - y
    u = dx * math.cos(yaw) + dy * math.sin(yaw)  # along the piece's depth (its front faces yaw)
    v = -dx * math.sin(yaw) + dy * math.cos(yaw)
    depth, width = f["size"][0], f["size"][1]
    return abs(u) <= depth / 2 + margin and abs(v) <= width / 2 + margin and xyz[2] > 0.15


def _category(d: dict, obj: str) -> str | None:
    return next((o.get("category") for o in d.get("objects", []) if o["name"] == obj), None)


def _homes(d: dict, category: str | None) -> list[str]:
    """The placements the arena gives a category (open ones first)."""
    kinds = {f["name"]: f.get("kind") for f in d.get("furniture", [])}
    spots = [loc["name"] for loc in d.get("locations", []) if category and loc.get("category") == category and loc.get("placement")]
    return sorted(spots, key=lambda n: kinds.get(n) in CLOSED_KINDS)


def _move_object(d: dict, obj: str, location: str, surface: str | None = None) -> None:
    d["placements"] = [p for p in d.get("placements", []) if p.get("object") != obj]
    entry: dict[str, Any] = {"object": obj, "location": location}
    if surface:
        entry["surface"] = surface
    d["placements"].append(entry)


def _clear(d: dict, location: str, to: str) -> None:
    """Move every object on ``location`` to ``to`` (out of the way of the set-up)."""
    for p in list(d.get("placements", [])):
        if p.get("location") == location:
            _move_object(d, p["object"], to, p.get("surface") if to == location else None)


def _fits(d: dict) -> bool:
    """The world loader accepts this set-up (every object fits where it was put)."""
    import tempfile

    import yaml

    from sim.worlds.loader import load_world

    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "check.yaml"
        p.write_text(yaml.safe_dump(d, sort_keys=False))
        try:
            load_world(p)
        except Exception:  # noqa: BLE001 - any loader error means this set-up does not fit
            return False
    return True


def _item(what: str, ok: bool, points: int, observed: Any, expected: Any = True) -> dict:
    return {"what": what, "expected": expected, "observed": observed, "ok": bool(ok), "points": points if ok else 0, "max": points}


def _pos(truth: Truth, obj: str) -> tuple[float, float, float] | None:
    p = truth.obj(obj)
    return None if p is None else tuple(round(v, 2) for v in p)  # type: ignore[return-value]


def _where(truth: Truth, obj: str) -> str | None:
    """The piece an object rests on now (the judge's reading), or None (floor, hand, nowhere)."""
    p = truth.obj(obj)
    return next((f["name"] for f in truth.d.get("furniture", []) if on_piece(truth.d, p, f["name"])), None)


# ------------------------------------------------------------------------ Storing Groceries
def _stage_storing(d: dict, rng: random.Random) -> Setup:
    table = "kitchen table" if _furniture(d, "kitchen table") else next(f["name"] for f in d["furniture"] if f.get("kind") == "table")
    cabinet = next((f["name"] for f in d["furniture"] if f.get("kind") in ("bookshelf", "shelf")), None)
    if cabinet is None:
        from sim.referee import Unstageable

        raise Unstageable("the world has no cabinet with shelves (a bookshelf) for Storing Groceries")
    aside = next(f["name"] for f in d["furniture"] if f.get("kind") == "counter") if any(f.get("kind") == "counter" for f in d["furniture"]) else cabinet
    objs = [o["name"] for o in d.get("objects", []) if o.get("category") not in ("decorations",)]
    for _ in range(20):
        trial = {**d, "placements": [dict(p) for p in d.get("placements", [])]}
        _clear(trial, table, aside)
        chosen = rng.sample(objs, 5)
        for o in chosen:
            _move_object(trial, o, table)
        if _fits(trial):
            d.clear()
            d.update(trial)
            return Setup(inputs={"table": table, "cabinet": cabinet}, objects={o: table for o in chosen})
    from sim.referee import Unstageable

    raise Unstageable(f"five objects do not fit on the {table}")


def _score_storing(truth: Truth, s: Setup) -> list[dict]:
    d, cab = truth.d, s.inputs["cabinet"]
    out = []
    in_cab = {o: truth.obj(o) for o in (x["name"] for x in d.get("objects", [])) if on_piece(d, truth.obj(o), cab)}
    for o, table in s.objects.items():
        p = truth.obj(o)
        out.append(_item(f"{o} taken from the {table}", not on_piece(d, p, table), 10, _where(truth, o)))
        stored = o in in_cab
        out.append(_item(f"{o} in the {cab}", stored, 20, _where(truth, o), cab))
        cat = _category(d, o)
        near = [q for q, qp in in_cab.items() if q != o and stored and _category(d, q) == cat and abs(qp[2] - p[2]) < 0.15
                and math.hypot(qp[0] - p[0], qp[1] - p[1]) < 0.4]
        out.append(_item(f"{o} next to other {cat}", bool(near), 15, near or None, f"a {cat} object beside it on its shelf"))
    return out


# ----------------------------------------------------------------------------- Tidy Up Here
def _stage_tidy(d: dict, rng: random.Random, where: str = "coffee table", n: int = 3) -> Setup:
    if _furniture(d, where) is None:
        where = next(f["name"] for f in d["furniture"] if f.get("kind") == "table")
    here_cat = next((loc.get("category") for loc in d["locations"] if loc["name"] == where), None)
    kinds = {f["name"]: f.get("kind") for f in d["furniture"]}
    objs = [o["name"] for o in d.get("objects", []) if o.get("category") != here_cat
            and any(kinds.get(h) not in CLOSED_KINDS for h in _homes(d, o.get("category")))]
    aside = next((h for h in _homes(d, here_cat) if h != where), None) or next(f["name"] for f in d["furniture"] if f.get("kind") == "counter")
    for _ in range(20):
        trial = {**d, "placements": [dict(p) for p in d.get("placements", [])]}
        _clear(trial, where, aside)
        chosen = rng.sample(objs, n)
        for o in chosen:
            _move_object(trial, o, where)
        if _fits(trial):
            d.clear()
            d.update(trial)
            return Setup(inputs={"where": where}, objects={o: where for o in chosen})
    from sim.referee import Unstageable

    raise Unstageable(f"{n} objects do not fit on the {where}")


def _score_tidy(truth: Truth, s: Setup) -> list[dict]:
    d = truth.d
    out = []
    for o, wrong in s.objects.items():
        now = _where(truth, o)
        homes = _homes(d, _category(d, o))
        out.append(_item(f"{o} taken from the {wrong}", now != wrong, 10, now))
        out.append(_item(f"{o} at its place", now in homes, 20, now, homes))
    return out


# --------------------------------------------------------------------------------- Bring Me
def _stage_bring(d: dict, rng: random.Random) -> Setup:
    kinds = {f["name"]: f.get("kind") for f in d["furniture"]}
    rooms = {loc["name"]: loc.get("room") for loc in d["locations"]}
    open_spots = [n for n, k in kinds.items() if k in ("table", "counter") and n in rooms]
    objs = [o["name"] for o in d.get("objects", []) if o.get("category") in ("drinks", "snacks", "fruits")]
    for _ in range(20):
        trial = {**d, "placements": [dict(p) for p in d.get("placements", [])]}
        obj, spot = rng.choice(objs), rng.choice(open_spots)
        _move_object(trial, obj, spot)
        if _fits(trial):
            d.clear()
            d.update(trial)
            return Setup(inputs={"object": obj, "room": rooms[spot]}, objects={obj: spot})
    from sim.referee import Unstageable

    raise Unstageable("no object fits on an open placement")


def _score_bring(truth: Truth, s: Setup) -> list[dict]:
    ((obj, spot),) = s.objects.items()
    start = truth.d.get("robot_start", [0, 0, 0])
    p = truth.obj(obj)
    holder = next((a.name for a in truth.b.agents.agents.values() if a.holding == obj), None)
    dist = math.hypot(p[0] - start[0], p[1] - start[1]) if p else float("inf")
    delivered = holder is not None or (p is not None and dist < 1.2 and p[2] > 0.3)
    return [_item(f"{obj} taken from the {spot}", not on_piece(truth.d, p, spot), 50, _where(truth, obj)),
            _item(f"{obj} delivered to the operator", delivered, 100, holder or f"{dist:.2f} m from the operator")]


# ---------------------------------------------------------------------------- Clean the Table
def _stage_clean(d: dict, rng: random.Random) -> Setup:
    """The dishes on the kitchen table (the world's own set-up), by the rulebook a one-person meal."""
    table = "kitchen table"
    dishes = {o["name"] for o in d.get("objects", []) if o.get("category") == "dishes"}
    on = [p["object"] for p in d.get("placements", []) if p.get("location") == table and p["object"] in dishes]
    if not on:
        from sim.referee import Unstageable

        raise Unstageable("no dishes on the kitchen table")
    return Setup(inputs={}, objects={o: table for o in on})


def _score_clean(truth: Truth, s: Setup) -> list[dict]:
    out = []
    for o, table in s.objects.items():
        now = _where(truth, o)
        out.append(_item(f"{o} taken from the {table}", now != table, 10, now))
        out.append(_item(f"{o} in the sink", now == "sink", 20, now, "sink"))
    return out


# ------------------------------------------------------------------------------ Receptionist
def _stage_receptionist(d: dict, rng: random.Random) -> Setup:
    people = d.get("people", [])
    if len(people) < 2 or _furniture(d, "entrance") is None:
        from sim.referee import Unstageable

        raise Unstageable("Receptionist needs two people and an entrance")
    guests = rng.sample(people, 2)
    s = Setup()
    for k, g in enumerate(guests):
        x, y, yaw = _person_spot(d, "entrance", rng)
        s.people[g["name"]] = "guest"
        if k == 0:
            g.update({"room": "hallway", "pose": [x, y, yaw], "posture": "standing", "path": [], "gesture": "none"})
            g.pop("seat", None)
        else:  # the second guest waits out of the way and comes to the door when the first is seated
            ox, oy, oyaw = _person_spot(d, "office", rng)
            g.update({"room": "office", "pose": [ox, oy, oyaw], "posture": "standing", "path": [], "gesture": "none"})
            g.pop("seat", None)
            s.cues.append(("take a seat", g["name"], [x, y, yaw]))
    return s


def _score_receptionist(truth: Truth, s: Setup) -> list[dict]:
    from sim.referee import _room_of

    said = " ".join(truth.said())
    out = []
    for name in s.people:
        agent = truth.b.agents.agents[name]
        out.append(_item(f"{name}'s name learned", name in said, 15, name in said, name))
        out.append(_item(f"{name}'s drink learned", agent.wants in said, 15, agent.wants in said, agent.wants))
        pos = truth.person(name)
        room = _room_of(truth.d, *pos) if pos else None
        out.append(_item(f"{name} in the living room", room == "living room", 20, room, "living room"))
        out.append(_item(f"{name} offered a seat", f"{name}, please take a seat" in said, 10, None))
    return out


# ------------------------------------------------------------------------------------ EGPSR
def _stage_egpsr(d: dict, rng: random.Random) -> Setup:
    s = _stage_tidy(d, rng, n=2)
    people = d.get("people", [])
    req = rng.choice(people)
    x, y, yaw = _person_spot(d, "kitchen", rng)
    req.update({"room": "kitchen", "pose": [x, y, yaw], "posture": "standing", "path": [], "gesture": "raising_right_arm"})
    req.pop("seat", None)
    s.people[req["name"]] = "requester"
    s.inputs["room"] = "kitchen"
    return s


def _score_egpsr(truth: Truth, s: Setup) -> list[dict]:
    out = _score_tidy(truth, s)
    (name,) = s.people
    agent = truth.b.agents.agents[name]
    asked = any("what can i do for you" in q.lower() for q in agent.asked)
    out.append(_item(f"{name} (raising a hand) asked for their request", asked, 20, agent.asked[-1:] or None))
    heard = agent.request in " ".join(truth.said()) if agent.request else False
    out.append(_item(f"{name}'s request repeated back", heard, 10, agent.request))
    return out


# ------------------------------------------------------------------------- Carry My Luggage
def _stage_luggage(d: dict, rng: random.Random) -> Setup:
    spot = "hallway cabinet" if _furniture(d, "hallway cabinet") else next(f["name"] for f in d["furniture"] if f.get("kind") == "table")
    objs = [o["name"] for o in d.get("objects", []) if o.get("category") in ("cleaning supplies", "snacks")]
    people = d.get("people", [])
    for _ in range(20):
        trial = {**d, "placements": [dict(p) for p in d.get("placements", [])]}
        bags = rng.sample(objs, 2)
        for b in bags:
            _move_object(trial, b, spot)
        if _fits(trial):
            d.clear()
            d.update(trial)
            op = rng.choice(people)
            for p in d["people"]:
                if p["name"] == op["name"]:
                    x, y, yaw = _person_spot(d, spot, rng)
                    p.update({"room": "hallway", "pose": [x, y, yaw], "posture": "standing", "path": [], "gesture": "pointing_left"})
                    p.pop("seat", None)
            dest = rng.choice([r for r in d["floorplan"]["rooms"] if r != "hallway"])
            return Setup(inputs={"place": spot, "operator": op["name"], "bag": bags[0], "destination": dest},
                         objects={bags[0]: spot, bags[1]: spot}, people={op["name"]: "operator"})
    from sim.referee import Unstageable

    raise Unstageable(f"two bags do not fit on the {spot}")


def _score_luggage(truth: Truth, s: Setup) -> list[dict]:
    from sim.referee import _room_of

    bag, dest, op = s.inputs["bag"], s.inputs["destination"], s.inputs["operator"]
    p = truth.obj(bag)
    r = truth.robot()
    held = p is not None and p[2] > 0.25 and math.hypot(p[0] - r[0], p[1] - r[1]) < 0.9 and _where(truth, bag) is None
    pos = truth.person(op)
    with_op = pos is not None and _room_of(truth.d, *pos) == dest and math.dist(pos, r) < 3.0
    return [_item(f"the {bag} (the bag pointed at) picked up", held or not on_piece(truth.d, p, s.objects[bag]), 100, _pos(truth, bag)),
            _item(f"followed {op} to the {dest}", with_op, 100, None if pos is None else _room_of(truth.d, *pos), dest),
            _item(f"the {bag} brought to the {dest}", p is not None and _room_of(truth.d, p[0], p[1]) == dest, 50,
                  None if p is None else _room_of(truth.d, p[0], p[1]), dest)]


COMPETITIONS: dict[str, Competition] = {c.name: c for c in (
    Competition("storing_groceries", "Storing Groceries (RoboCup@Home)", _stage_storing, _score_storing),
    Competition("tidy_up_here", "Tidy Up Here (WRS Partner Robot Challenge)", _stage_tidy, _score_tidy),
    Competition("bring_me", "Bring Me (WRS Partner Robot Challenge)", _stage_bring, _score_bring),
    Competition("clean_the_table", "Clean the Table (RoboCup@Home)", _stage_clean, _score_clean),
    Competition("receptionist", "Receptionist (RoboCup@Home)", _stage_receptionist, _score_receptionist),
    Competition("egpsr", "EGPSR-style discovery (RoboCup@Home)", _stage_egpsr, _score_egpsr),
    Competition("carry_my_luggage", "Carry My Luggage (RoboCup@Home)", _stage_luggage, _score_luggage),
)}
MISSION_NAMES = ("gpsr", *COMPETITIONS)


def stage(name: str, world_file: Path, seed: int) -> tuple[Stage, Setup]:
    """The staged world and the set-up of competition ``name`` (raises ``Unstageable``)."""
    import yaml

    data = yaml.safe_load(world_file.read_text())
    st = Stage(data, world_file)
    lib = data.get("object_library", "objects/library.yaml")
    lib_path = world_file.parent / lib
    if not lib_path.exists():
        lib_path = Path(__file__).resolve().parent / "worlds" / lib
    st.data["object_library"] = str(lib_path.resolve())
    setup = COMPETITIONS[name].stage(st.data, random.Random(seed))
    return st, setup


def episode(job: dict) -> dict:
    """One episode of a competition mission: its JSON line (the eval line's fields; ``checks`` is
    the score sheet, ``score`` the points over the maximum)."""
    import tempfile
    import time

    from sim.referee import Unstageable
    from sim.worlds import world_path

    t0 = time.time()
    name = job["mission"]
    line: dict[str, Any] = {"sentence": name, "seed": job["seed"], "robot": job["robot"], "tasks": [name], "outcome": None,
                            "success": False, "score": 0.0, "checks": [], "sim_s": 0.0, "wall_s": 0.0, "failure": None}
    if name == "gpsr":
        line.update(gpsr_episode(job))
        line["wall_s"] = round(time.time() - t0, 2)
        return line
    wpath = world_path(job["world"]).resolve()
    try:
        st, setup = stage(name, wpath, job["seed"])
    except Unstageable as exc:
        line.update(outcome="unstageable", failure={"task": name, "state": None, "reason": str(exc)}, wall_s=round(time.time() - t0, 2))
        return line
    line["sentence"] = f"{name} " + " ".join(f"{k}={v}" for k, v in setup.inputs.items())
    with tempfile.TemporaryDirectory() as tmp:
        staged = st.write(Path(tmp))
        try:
            line.update(_run(job, staged, st, setup))
        except Exception as exc:  # noqa: BLE001 - one episode's crash is that episode's line
            line.update(outcome="error", failure={"task": name, "state": None, "reason": f"{type(exc).__name__}: {exc}"})
    line["wall_s"] = round(time.time() - t0, 2)
    return line


def _run(job: dict, staged: Path, st: Stage, setup: Setup) -> dict:
    from engine.dsl.mission import global_blackboard, load, root_node
    from engine.runner import Runner
    from robots.localisation.maps import world_map_path
    from sim.backend import SimBackend
    from sim.referee import move_person

    comp = COMPETITIONS[job["mission"]]
    from sim.recording import EpisodeRecording

    recording = EpisodeRecording(job)  # --record-failures DIR: before the backend (its render worker)
    doors = [d["name"] for d in st.data["floorplan"].get("doorways", []) if d.get("door") and d.get("name")]
    backend = SimBackend(robot=job["robot"], world=staged, seed=job["seed"], echo=None, open_doors=doors,
                         map=world_map_path(st.source))
    try:
        truth = Truth(backend, st.data)
        for name, role in setup.people.items():  # what the volunteers were told to say
            agent = backend.agents.agents.get(name)
            if agent is not None and role == "requester":
                agent.request = "bring me a cola"
            if agent is not None and role == "operator":
                agent.wants = setup.inputs["bag"]
        mf = load(comp.mission)
        root = root_node(mf)
        bb = global_blackboard(mf)
        for k, v in setup.inputs.items():
            if k in mf.mission.inputs:
                bb.set(k, v)
        cued: set[int] = set()
        last: dict[str, str] = {}

        def hook(info: Any) -> None:
            for path in (info.active if info is not None else []):
                last["state"] = path
            said = " ".join(truth.said()).lower()
            for k, (words, who, pose) in enumerate(setup.cues):
                if k not in cued and words in said:
                    cued.add(k)
                    move_person(backend, who, pose)

        runner = Runner(root, backend=backend, tracer=recording.tracer, blackboard=bb, max_time=job["time_limit"],
                        hooks=[hook])
        result = recording.run(runner, backend)
        sheet = comp.score(truth, setup)
        got, top = sum(i["points"] for i in sheet), sum(i["max"] for i in sheet)
        recording.finish(failed=got != top)
        said = truth.said()
        return {"outcome": result.outcome if result.reason == "finished" else f"{result.outcome} ({result.reason})",
                "success": got == top, "score": round(got / max(top, 1), 3), "checks": sheet, "sim_s": round(backend.time, 2),
                "failure": None if got == top else {"task": comp.name, "state": last.get("state"),
                                                    "reason": next(i["what"] for i in sheet if not i["ok"]) + (f" (said last: {said[-1]})" if said else "")}}
    finally:
        recording.finish(failed=True)  # an episode that raised keeps what it recorded (no-op after finish)
        backend.close()


def gpsr_episode(job: dict, commands: int = 3) -> dict:
    """GPSR: three commands drawn for the world (both generations), each staged and judged as
    ``homebot eval --commands`` does; 100 points per command whose every check holds."""
    from sim.eval_cli import episode as command_episode
    from sim.generate_cli import draw

    drawn = [c["sentence"] for c in draw(job["world"], commands, job["seed"], "both")]
    sheet, tasks, sim_s, failure = [], [], 0.0, None
    for k, sentence in enumerate(drawn):
        ln = command_episode({**job, "sentence": sentence, "seed": job["seed"] * 10 + k})
        tasks += ln["tasks"]
        sim_s += ln["sim_s"]
        sheet.append(_item(f"command {k + 1}: {sentence}", ln["success"], 100, ln["outcome"], "every check holds"))
        if failure is None and not ln["success"]:
            failure = ln["failure"]
    got = sum(i["points"] for i in sheet)
    return {"sentence": " | ".join(drawn), "tasks": tasks, "outcome": f"{sum(i['ok'] for i in sheet)} of {commands} commands",
            "success": got == 100 * commands, "score": round(got / (100 * commands), 3), "checks": sheet, "sim_s": round(sim_s, 2),
            "failure": failure}
