"""``homebot eval``: run seeded GPSR episodes end to end and judge each from the world's truth.

Each episode: parse the command over the world's vocabulary, stage the world for it as a referee
would (:mod:`sim.referee`), build the simulated robot in it, run the command's task queue (every
task through ``missions/tasks/<kind>.yaml``) to its end or a simulated time limit, and judge it
from ground truth. One JSON line per episode is written and flushed as the episode ends, so a
killed run keeps every finished line. Episodes run in worker processes (``--workers K``), or as
Ray tasks with ``--cluster auto|ADDRESS`` (``pip install -e '.[cluster]'``): ``auto`` joins the
cluster this machine belongs to, or starts a local Ray instance when there is none.
"""

from __future__ import annotations

import argparse
import json
import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

SUMMARY = "run seeded GPSR episodes end to end and judge each from the world's truth"
DESCRIPTION = SUMMARY + ". One JSON line per episode (flushed as it ends), a summary per task kind."
EXAMPLES = """
examples:
  homebot generate --world apartment -n 10 --seed 1 > cmds.txt
  homebot eval --commands cmds.txt --world apartment --episodes 10 --workers 2 --out results.jsonl
  homebot eval --commands cmds.txt --robot msr1 --episodes 4 --seed 3 --time-limit 300
  homebot eval gpsr --world apartment --episodes 3       # three commands drawn for the world per episode
  homebot eval bring_me --episodes 2 --seed 1            # a competition mission, scored per item
  homebot eval --commands cmds.txt --world generated:7   # a generated home (homebot world generate)
  homebot eval --commands cmds.txt --cluster auto        # on Ray: this machine's cluster, else a local one
  homebot eval --commands cmds.txt --record-failures failed/   # failed/episode_SEED.mcap per failed episode"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EXAMPLES
    parser.add_argument("mission", nargs="?", metavar="MISSION",
                        help="a competition mission instead of --commands: gpsr (three commands drawn for the world per "
                             "episode), egpsr, storing_groceries, clean_the_table, receptionist, carry_my_luggage, bring_me, "
                             "tidy_up_here; each episode is staged and scored by its rulebook's sheet")
    parser.add_argument("--commands", metavar="FILE", help="one command a line; episode i runs line i (cycled)")
    parser.add_argument("--world", default="apartment", metavar="NAME",
                        help="world name, .yaml file or generated:SEED (a generated home); default apartment")
    parser.add_argument("--robot", default="hsr", choices=("hsr", "msr1"), help="robot (default hsr)")
    parser.add_argument("--episodes", type=int, default=None, metavar="N", help="episodes (default: one per command)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the first episode; episode i uses S+i")
    parser.add_argument("--workers", type=int, default=1, metavar="K", help="worker processes (default 1)")
    parser.add_argument("--cluster", metavar="auto|ADDRESS",
                        help="run the episodes as Ray tasks: auto (this machine's cluster, else a local instance) or a "
                             "cluster address such as ray://head:10001 (pip install -e '.[cluster]')")
    parser.add_argument("--out", default="results.jsonl", metavar="FILE", help="JSON Lines results (default results.jsonl)")
    parser.add_argument("--record-failures", metavar="DIR",
                        help="keep each failed episode's trace (DIR/episode_SEED.jsonl) and recording (DIR/episode_SEED.mcap: "
                             "transforms, map, scans, camera, detections, path, states; open it in Foxglove, or `homebot trace` it)")
    parser.add_argument("--time-limit", type=float, default=600.0, metavar="S",
                        help="simulated seconds an episode may take (default 600)")


def _failure(records: list[Any], last_active: dict[str, str], said: list[str]) -> dict | None:
    """The first task that failed, the deepest state it was in last, and why (its note, or what
    the robot said last: the machines report a failure aloud)."""
    for r in records:
        if not r.succeeded:
            reason = r.note or (said[-1] if said else r.outcome)
            return {"task": r.task.brief(), "state": last_active.get(r.task.id), "reason": reason}
    return None


def episode(job: dict) -> dict:
    """One episode, in whatever process runs it: returns its JSON line (a dict)."""
    import tempfile

    if job.get("mission"):
        from sim.competitions import episode as mission_episode

        return mission_episode(job)

    from engine.language.understand import front_end
    from sim.referee import Unstageable, stage
    from sim.worlds import world_path

    t0 = time.time()
    sentence, seed, robot = job["sentence"], job["seed"], job["robot"]
    line: dict[str, Any] = {"sentence": sentence, "seed": seed, "robot": robot, "tasks": [], "outcome": None,
                            "success": False, "score": 0.0, "checks": [], "sim_s": 0.0, "wall_s": 0.0, "failure": None}
    wpath = world_path(job["world"]).resolve()
    u = front_end(wpath).understand(sentence)
    if not u.ok:
        line.update(outcome="not_understood", failure={"task": None, "state": None, "reason": u.error}, wall_s=round(time.time() - t0, 2))
        return line
    tasks = u.tasks()
    line["tasks"] = [t.brief() for t in tasks]
    try:
        st = stage(wpath, tasks, seed)
    except Unstageable as exc:
        line.update(outcome="unstageable", failure={"task": None, "state": None, "reason": str(exc)}, wall_s=round(time.time() - t0, 2))
        return line
    with tempfile.TemporaryDirectory() as tmp:
        staged = st.write(Path(tmp))
        try:
            line.update(_run(job, staged, st, tasks))
        except Exception as exc:  # noqa: BLE001 - one episode's crash is that episode's failure line
            line.update(outcome="error", failure={"task": None, "state": None, "reason": f"{type(exc).__name__}: {exc}"})
    line["wall_s"] = round(time.time() - t0, 2)
    return line


def _run(job: dict, staged: Path, st: Any, tasks: list[Any]) -> dict:
    from engine.blackboard import Blackboard
    from engine.dsl.build import default_tasks_dir, task_factory
    from engine.runner import Runner
    from engine.task_queue import TaskQueue
    from engine.trace import Tracer
    from sim.backend import SimBackend
    from sim.referee import Truth, judge, move_person

    to_open = {str(t.args.get("door") or f"{t.args.get('to')} door") for t in tasks if t.kind == "open_door"}
    doors = [d["name"] for d in st.data["floorplan"].get("doorways", []) if d.get("door") and d.get("name")
             and d["name"] not in to_open and not (to_open and "None door" in to_open)]
    # the GPSR arena's doors stand open (from the start, so the first scan sees them) except the one
    # the command says to open (a door to close stands open)
    from robots.localisation.maps import world_map_path

    if job.get("record"):  # --record-failures: fork the render workers' zygote before any GL context
        from sim.recording import prepare

        prepare()
    # the robot's map is the unstaged world's (what the team mapped at set-up; staging moves things only)
    backend = SimBackend(robot=job["robot"], world=staged, seed=job["seed"], echo=None, open_doors=doors,
                         map=world_map_path(st.source))
    # a door the command says to close stands open, held only by its hinge friction (wedged, no
    # robot could shut it and the episode could never succeed)
    for t in tasks:
        if t.kind == "close_door":
            name = str(t.args.get("door") or f"{t.args.get('to')} door")
            if name in backend.world.doors:
                backend.set_door(name, True, wedged=False)
    for name, person in st.people.items():  # a person lying on the referee's mat lies on the floor, not at a seat's height
        pbp = backend.world.people.get(name)
        if pbp is not None and str(person.get("seat", "")).startswith("referee mat"):
            from sim.people import base_height

            pbp.seat = 0.01
            (x, y, _z), orn = backend.pc.getBasePositionAndOrientation(pbp.body)
            backend.pc.resetBasePositionAndOrientation(pbp.body, (x, y, base_height(pbp.spec, 0.01)), orn)
    backend.agents.operator.update(st.operator)  # the referee answers as the operator ("where is Jamie?")
    try:
        truth = Truth(backend, st.data)
        queue = TaskQueue(task_factory(default_tasks_dir()), tasks, policy="abort-rest", name="command")
        snapshots: dict[int, dict] = {}
        seen = [0]

        last_active: dict[str, str] = {}
        moved: set[int] = set()

        def snap(info: Any) -> None:
            for path in (info.active if info is not None else []):
                parts = path.split("/")
                if len(parts) > 1:
                    last_active[parts[1]] = path
            records = queue.records
            n = len(records)
            for k, (at, who, pose) in enumerate(st.moves):  # a person met before walks on (the referee moves them)
                if at <= n and k not in moved and all(r.succeeded for r in records[:at]):  # not when the rest is skipped
                    moved.add(k)
                    move_person(backend, who, pose)
            while seen[0] < n:
                snapshots[seen[0]] = {"robot": truth.robot(),
                                      "objects": {o: truth.obj(o) for o in backend.world.objects},
                                      "people": {p: truth.person(p) for p in backend.world.people},
                                      "said": truth.said()}
                seen[0] += 1

        bb = Blackboard()
        for key in ("it", "them", "people", "answer", "count", "heard"):
            bb.set(key, None)
        trace_file = Path(job["record"]) / f"episode_{job['seed']}.jsonl" if job.get("record") else None
        if trace_file is not None:
            trace_file.parent.mkdir(parents=True, exist_ok=True)
        tracer = Tracer(trace_file) if trace_file is not None else None
        runner = Runner(queue, backend=backend, tracer=tracer, blackboard=bb, max_time=job["time_limit"], hooks=[snap])
        mcap = trace_file.with_suffix(".mcap") if trace_file is not None else None
        if mcap is not None:  # every episode is recorded; a success's file is deleted below
            from engine.recording import record_run

            result = record_run(runner, mcap, backend)
        else:
            result = runner.run()
        snap(None)
        outcomes = [r.outcome for r in queue.records]
        checks = judge(truth, tasks, snapshots, outcomes)
        ok = bool(checks) and all(c["ok"] for c in checks) and result.outcome == "succeeded"
        out = {"outcome": result.outcome if result.reason == "finished" else f"{result.outcome} ({result.reason})",
               "success": ok, "score": round(sum(c["ok"] for c in checks) / max(len(checks), 1), 3), "checks": checks,
               "sim_s": round(backend.time, 2),
               "failure": None if ok else (_failure(list(queue.records), last_active, truth.said()) or
                                           {"task": None, "state": None, "reason": next((c["what"] for c in checks if not c["ok"]), result.reason)})}
        if tracer is not None:
            tracer.close()
            if ok:  # only failures are kept
                trace_file.unlink(missing_ok=True)  # type: ignore[union-attr]
                if mcap is not None:
                    mcap.unlink(missing_ok=True)
        return out
    finally:
        backend.close()


def _jobs(args: argparse.Namespace) -> list[dict]:
    from engine.errors import HomebotError

    if args.commands:
        p = Path(args.commands)
        if not p.is_file():
            raise HomebotError(f"no commands file {args.commands!r}", hint="make one: homebot generate -n 10 > cmds.txt")
        lines = [ln.strip() for ln in p.read_text(encoding="utf-8", errors="replace").splitlines() if ln.strip() and not ln.startswith("#")]
        if not lines:
            raise HomebotError(f"{args.commands}: no commands in the file", hint="one command a line")
    elif args.mission:
        from engine.registry import unknown_name_hint
        from sim.competitions import MISSION_NAMES

        if args.mission not in MISSION_NAMES:
            raise HomebotError(f"no competition mission {args.mission!r}",
                               hint=unknown_name_hint(args.mission, set(MISSION_NAMES), "missions"))
        return [{"mission": args.mission, "sentence": args.mission, "seed": args.seed + i, "robot": args.robot, "world": args.world,
                 "time_limit": args.time_limit, "record": args.record_failures} for i in range(args.episodes or 1)]
    else:
        raise HomebotError("give --commands FILE or a competition mission",
                           hint="homebot eval --commands cmds.txt, or homebot eval gpsr --episodes 3")
    n = args.episodes if args.episodes is not None else len(lines)
    return [{"sentence": lines[i % len(lines)], "seed": args.seed + i, "robot": args.robot, "world": args.world,
             "time_limit": args.time_limit, "record": args.record_failures} for i in range(n)]


def summary(lines: list[dict]) -> tuple[dict[str, list[int]], Counter]:
    """Per task kind: [episodes with it, successes]; and the most common failure reasons."""
    per: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    reasons: Counter = Counter()
    for ln in lines:
        kinds = {t.split("(")[0] for t in ln["tasks"]} or {ln["outcome"]}
        for k in kinds:
            per[k][0] += 1
            per[k][1] += int(ln["success"])
        if not ln["success"] and ln["failure"]:
            reasons[(ln["failure"].get("task") or "").split("(")[0] + ": " + str(ln["failure"].get("reason"))[:70]] += 1
    return dict(per), reasons


def _ray(address: str) -> Any:
    """The ``ray`` module, connected to ``address`` (``auto``: the machine's cluster, else a new local one)."""
    from engine.errors import HomebotError

    try:
        import ray
    except ImportError:
        raise HomebotError("--cluster needs Ray, which is not installed", hint="pip install -e '.[cluster]'") from None
    if ray.is_initialized():
        return ray
    try:
        ray.init(address=address, log_to_driver=False)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        if address != "auto":
            raise HomebotError(f"cannot reach the Ray cluster at {address!r}: {exc}",
                               hint="ray status on the head node; or --cluster auto for a local instance") from None
        import os

        root = str(Path(__file__).resolve().parents[1])  # workers import homebot as this process does
        path = os.pathsep.join(x for x in (root, os.environ.get("PYTHONPATH")) if x)
        ray.init(include_dashboard=False, log_to_driver=False, runtime_env={"env_vars": {"PYTHONPATH": path}})
    return ray


def on_ray(jobs: list[dict], address: str) -> Any:
    """The episodes' lines as Ray tasks finish (one CPU each), in the order they finish."""
    ray = _ray(address)
    remote = ray.remote(num_cpus=1, max_retries=0)(episode)
    pending = [remote.remote(job) for job in jobs]
    while pending:
        ready, pending = ray.wait(pending, num_returns=1)
        yield ray.get(ready[0])


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.progress import Progress
    from rich.table import Table

    from engine.errors import HomebotError

    if args.workers < 1 or (args.episodes is not None and args.episodes < 0):
        raise HomebotError("--workers takes a number >= 1 and --episodes >= 0", hint="e.g. --workers 2 --episodes 10")
    jobs = _jobs(args)
    if args.record_failures:  # the recordings need the foxglove SDK: say so before any episode runs
        from engine.recording.recorder import _foxglove

        _foxglove()
    console = Console(stderr=True)
    done: list[dict] = []
    with open(args.out, "a", encoding="utf-8") as out, Progress(console=console) as progress:
        bar = progress.add_task("episodes", total=len(jobs))

        def emit(line: dict) -> None:
            out.write(json.dumps(line) + "\n")
            out.flush()
            done.append(line)
            progress.advance(bar)

        if args.cluster:
            for line in on_ray(jobs, args.cluster):
                emit(line)
        elif args.workers == 1:
            for job in jobs:
                emit(episode(job))
        else:
            import multiprocessing as mp

            with mp.get_context("spawn").Pool(args.workers) as pool:
                for line in pool.imap_unordered(episode, jobs):
                    emit(line)
    per, reasons = summary(done)
    table = Table(title=f"{len(done)} episodes, robot {args.robot}, world {args.world}")
    for col in ("task kind" if not args.mission else "mission", "episodes", "succeeded", "rate", "mean score"):
        table.add_column(col)

    def mean_score(kind: str | None) -> str:
        got = [ln["score"] for ln in done if kind is None or kind in {t.split("(")[0] for t in ln["tasks"]}]
        return f"{100 * sum(got) / len(got):.0f} % of max" if got else "-"

    for k, (n, s) in sorted(per.items()):
        table.add_row(k, str(n), str(s), f"{100 * s / n:.0f} %", mean_score(k))
    ok = sum(ln["success"] for ln in done)
    table.add_row("all", str(len(done)), str(ok), f"{100 * ok / max(len(done), 1):.0f} %", mean_score(None))
    console.print(table)
    for reason, n in reasons.most_common(5):
        console.print(f"  {n} x {reason}", markup=False)
    console.print(f"results appended to {args.out}", markup=False)
    return 0
