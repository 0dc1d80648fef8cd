"""``homebot run MISSION``: validate, then run a mission on a backend, with a live view.

Order matters and is the point of this command: the file (and everything it includes) is
validated *before* the backend is created, so nothing moves until the mission is proven sound.
The live view shows the active state path(s) and the task queue: a ``rich.live`` panel on a
terminal, one plain line per change otherwise (CI logs), JSON Lines with ``--jsonl``.
Exit status 0 only when the mission ends in one of its success outcomes.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from engine.cli import status
from engine.cli.args import non_negative_float, positive_float
from engine.dsl.problems import render_with_context
from engine.errors import HomebotError, NotAvailable, SourceErrors

SUMMARY = "run a mission on a backend (sim by default, or dry)"
DESCRIPTION = """\
Run a mission file: validate it (and everything it includes), build its machines, create the
backend, then tick until the mission ends or --max-time passes (default: 900 s of simulated
time, so a mission that never ends stops with a message; --max-time 0 for no limit). A live view
shows the active state path and the task queue. Exit status 0 only when the mission ends in a
success outcome. --stub SKILL=OUTCOME@SECONDS replaces a skill by a stand-in (any backend), so a
mission's logic runs on --backend dry without a robot: `homebot skills` says which need one."""

DEFAULT_MAX_TIME = 900.0
"""Seconds of simulated time after which ``run`` stops a mission (``--max-time``; 0 = no limit)."""
EPILOG = """\
examples:
  homebot run missions/demo.yaml --backend dry
  homebot run missions/demo.yaml --backend dry --trace demo.jsonl --set who=Ana
  homebot run missions/smoke.yaml --robot msr1 --world apartment --seed 3 --gui
  homebot run missions/smoke.yaml --ideal-sensors      # noise-free sensors
  homebot run missions/tour.yaml --seed 2 --trace tour.jsonl --initial-pose 4.5,2,90
  homebot run missions/demo.yaml --backend dry --jsonl | jq .path
  homebot run missions/smoke.yaml --mcap s.mcap && homebot trace s.mcap
  homebot run missions/smoke.yaml --live --port 8765 --realtime   # watch it in Foxglove
  homebot run missions/examples/patrol.yaml --backend dry --stub navigate=succeeded@5
  homebot run missions/examples/patrol.yaml --backend dry --stubs missions/examples/stubs/patrol.yaml"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EPILOG
    parser.add_argument("mission", metavar="MISSION", help="the mission file")
    parser.add_argument("--backend", default="sim", help="backend: sim (PyBullet, default) or dry (no robot)")
    parser.add_argument("--robot", default="hsr", help="robot: hsr (default) or msr1")
    parser.add_argument("--world", default="apartment", help="world name or file (default: apartment)")
    parser.add_argument("--trace", metavar="FILE", help="write the JSON Lines trace to FILE")
    parser.add_argument("--seed", type=int, default=0, help="random seed of the backend (default 0)")
    parser.add_argument("--gui", action="store_true", help="show the simulator's window")
    parser.add_argument("--record", metavar="DIR", help="let the backend record the run into DIR")
    parser.add_argument("--max-time", type=non_negative_float, default=DEFAULT_MAX_TIME, metavar="S",
                        help=f"stop (halting the mission) after S seconds of simulated time (default "
                             f"{DEFAULT_MAX_TIME:g}; 0 = no limit)")
    parser.add_argument("--stub", action="append", default=[], metavar="SKILL=OUTCOME[@S]",
                        help="replace every state of SKILL by a stand-in ending OUTCOME after S seconds "
                             "(e.g. navigate=succeeded@5; blocked,succeeded@5 for successive entries)")
    parser.add_argument("--stubs", metavar="FILE", help="stubs from a YAML file `stubs: {SKILL: OUTCOME@S, ...}`")
    parser.add_argument("--period", type=positive_float, default=None, metavar="S",
                        help="tick period in simulated seconds (default 0.05 s)")
    parser.add_argument("--realtime", action="store_true", help="pace ticks to the wall clock")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="set a mission input (VALUE is read as YAML: 3, true, kitchen)")
    parser.add_argument("--jsonl", action="store_true", help="print state changes and the result as JSON Lines")
    parser.add_argument("--ideal-sensors", action="store_true",
                        help="sensors without noise: exact lidar ranges, depth, colours, wrench and IMU rates "
                             "(noise is on by default, seeded by --seed)")
    add_recording_arguments(parser)
    parser.add_argument("--initial-pose", type=_initial_pose, default=None, metavar="X,Y,YAW|unknown",
                        help="where the robot's localiser believes it starts (metres, degrees; amcl's initial "
                             "pose; default: the world's robot_start), or 'unknown' for a global localisation")


def add_recording_arguments(parser: argparse.ArgumentParser) -> None:
    """``--mcap FILE``, ``--live [--port P]``, ``--image-hz HZ`` (shared with ``homebot repl``)."""
    from engine.cli.args import non_negative_float as _rate

    parser.add_argument("--mcap", metavar="FILE",
                        help="record the run as MCAP (transforms, map, scans, images, detections, path, "
                             "states, queue, speech, log) to open in Foxglove; `homebot trace FILE` summarises it")
    parser.add_argument("--live", action="store_true",
                        help="serve the same channels live over Foxglove's WebSocket protocol on 127.0.0.1")
    parser.add_argument("--port", type=int, default=8765, metavar="P", help="port of --live (default 8765)")
    parser.add_argument("--image-hz", type=_rate, default=5.0, metavar="HZ",
                        help="rate of camera images in --mcap/--live (default 5; 0: none)")
    parser.add_argument("--image-scale", type=_image_scale, default=0.5, metavar="S",
                        help="size of recorded camera images relative to the camera's (default 0.5: "
                             "320x240 for the HSR's 640x480, same field of view, calibration to match; 1: full size)")


def _image_scale(text: str) -> float:
    from engine.cli.args import positive_float

    v = positive_float(text)
    if v > 1.0:
        raise argparse.ArgumentTypeError(f"{text!r} is larger than 1 (the camera's own size)")
    return v


def prepare_recording(args: argparse.Namespace) -> None:
    """Before the backend is built, when ``--mcap`` or ``--live`` was given: the recorders prepare
    (the sim forks its render worker's zygote while no GL context exists, engine.recording.prepare)."""
    if getattr(args, "mcap", None) or getattr(args, "live", False):
        from engine.recording import prepare

        prepare(backend=getattr(args, "backend", None))


def start_recording(args: argparse.Namespace, runner: Any, backend: Any) -> Any:
    """A recorder attached to ``runner`` when ``--mcap`` or ``--live`` was given, else None."""
    if not (getattr(args, "mcap", None) or getattr(args, "live", False)):
        return None
    from engine.recording import Recorder, attach

    rec = Recorder(args.mcap, args.port if args.live else None, image_hz=args.image_hz,
                   image_scale=getattr(args, "image_scale", 0.5))
    if args.live:
        print(f"live: Foxglove WebSocket on ws://127.0.0.1:{rec.port} (open it in Foxglove: Open connection)",
              file=sys.stderr, flush=True)
    return attach(runner, rec, backend)


def _initial_pose(text: str) -> tuple[float, float, float] | str:
    """``x,y,yaw_deg`` (finite numbers) or ``unknown``; anything else is a one-line usage error."""
    import math

    if text.strip().lower() == "unknown":
        return "unknown"
    parts = text.split(",")
    try:
        values = tuple(float(v) for v in parts)
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"{text!r} is not X,Y,YAW (metres, metres, degrees) or 'unknown'; "
                                         "e.g. --initial-pose 4.5,2,90")
    return values  # type: ignore[return-value]


def _overrides(pairs: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for pair in pairs:
        key, sep, text = pair.partition("=")
        if not sep or not key:
            raise HomebotError(f"--set {pair!r} is not KEY=VALUE", hint="e.g. --set who=Ana")
        out[key] = text  # typed by the input's declaration (engine.dsl.mission.global_blackboard)
    return out


def _stubs(args: argparse.Namespace, root: Any, mf: Any) -> dict[str, Any]:
    """The --stubs file, then each --stub (a later one wins), checked and applied to ``root``."""
    if not args.stub and not args.stubs:
        return {}
    from engine.registry import skills
    from engine.stubs import apply_stubs, check_stubs, load_stubs, parse_stub

    stubs = dict(load_stubs(args.stubs)) if args.stubs else {}
    for text in args.stub:
        stub = parse_stub(text)
        stubs[stub.skill] = stub
    check_stubs(stubs, skills())
    replaced = apply_stubs(root, stubs)
    if not replaced and not mf.is_queue:
        print(f"note: no state of {mf.mission.name!r} runs {', '.join(sorted(stubs))}; the stubs do nothing",
              file=sys.stderr)
    return stubs


def _backend(args: argparse.Namespace) -> Any:
    from engine.registry import backend_factory, names

    try:
        factory = backend_factory(args.backend)
    except NotAvailable as exc:
        if args.backend == "sim" and "sim" not in names("homebot.backends"):
            raise NotAvailable("the `sim` backend is not installed",
                               hint="run with `--backend dry` (no robot), or install the simulator "
                                    "(`pip install -e .` once sim/backend.py exists)") from None
        raise NotAvailable(exc.message, hint=(exc.hint or "") + "; `--backend dry` runs with no robot") from None
    if args.robot not in names("homebot.robots"):  # checked on every backend, dry included
        from engine.registry import unknown_name_hint

        raise NotAvailable(f"unknown robot {args.robot!r}",
                           hint=unknown_name_hint(args.robot, set(names("homebot.robots")), "robots"))
    extra = {"ideal_sensors": True} if getattr(args, "ideal_sensors", False) else {}
    if getattr(args, "initial_pose", None) is not None:
        extra["initial_pose"] = args.initial_pose
    return factory(robot=args.robot, world=args.world, seed=args.seed, gui=args.gui, record=args.record, **extra)


def _pose_trace(tracer: Any, backend: Any) -> list[Any]:
    """A hook that writes the backend's per-tick ``trace_fields()`` (the sim: the robot's
    estimate, and the oracle's pose under its own key) as a ``robot`` event of the trace."""
    fields = getattr(backend, "trace_fields", None)
    if tracer is None or fields is None:
        return []
    return [lambda info: tracer.event("", "robot", **fields())]


def run(args: argparse.Namespace) -> int:
    from engine.clock import SimClock
    from engine.dsl.mission import global_blackboard, load, root_node
    from engine.runner import Runner
    from engine.trace import Tracer

    try:
        mf = load(args.mission)
    except SourceErrors as exc:
        print(render_with_context(exc.problems), file=sys.stderr)
        return status.FAILURE
    for warning in mf.warnings:
        print(warning.render(), file=sys.stderr)
    root = root_node(mf)
    stubs = _stubs(args, root, mf)
    blackboard = global_blackboard(mf, _overrides(args.set))
    period = args.period if args.period is not None else None
    if period is not None and not period > 0:
        raise HomebotError(f"--period must be > 0, got {period}")
    clock = SimClock(period) if period else SimClock()  # --realtime paces ticks; skill time stays simulated
    view = _view(args)
    try:
        tracer = Tracer(args.trace) if args.trace else None
    except OSError as exc:
        raise HomebotError(f"cannot write the trace {args.trace!r}: {exc.strerror}",
                           hint="check that the directory exists and is writable") from None
    try:
        prepare_recording(args)
        backend = _backend(args)  # only now: the mission is proven sound
    except BaseException:
        if tracer is not None:
            tracer.close()
        raise
    recorder = None
    try:
        runner = Runner(root, backend=backend, clock=clock, tracer=tracer, blackboard=blackboard,
                        max_time=args.max_time or None, realtime=args.realtime,
                        meta={"mission": mf.mission.name, "seed": args.seed, "backend": args.backend,
                              **({"stubs": {k: v.describe() for k, v in stubs.items()}} if stubs else {})},
                        hooks=[view.tick, *_pose_trace(tracer, backend)], log=view.log)
        recorder = start_recording(args, runner, backend)
        with view:
            try:
                result = runner.run()
            except KeyboardInterrupt:
                # Ctrl-C: halt the tree so every running skill cleans up (stops the base, opens
                # the gripper) before the backend closes; main() turns this into exit status 130.
                if runner.finished is None:
                    runner.root.halt()
                raise
        view.done(mf.mission.name, result)
        if result.reason == "max_time":
            print(f"homebot: stopped after {result.time:g} s of simulated time (--max-time {args.max_time:g}), "
                  "the mission still running", file=sys.stderr)
            print("  hint: a loop that never reaches an outcome, or a skill that never ends? `homebot trace "
                  "FILE` of a --trace shows where it was; raise --max-time (0 = no limit) if it needs longer",
                  file=sys.stderr)
    finally:
        if recorder is not None:
            recorder.close()
        backend.close()
    return status.SUCCESS if result.succeeded else status.FAILURE


def _view(args: argparse.Namespace) -> Any:
    if args.jsonl:
        return JsonView()
    if sys.stdout.isatty():
        return LiveView()
    return PlainView()


def _queue_lines(queue: Any) -> list[str]:
    if queue is None:
        return []
    snap = queue.snapshot()
    lines = [f"done  {r.task.brief()} -> {r.outcome}" for r in snap.records]
    if snap.current is not None:
        lines.append(f"now   {snap.current.brief()}")
    lines += [f"next  {t.brief()}" for t in snap.pending]
    if snap.paused:
        lines.append("(paused)")
    return lines


class PlainView:
    """One line per change of the active state paths, per log line and per task change (no TTY)."""

    def __init__(self) -> None:
        self._active: list[str] = []
        self._current: Any = None
        self.t = 0.0

    def __enter__(self) -> "PlainView":
        return self

    def __exit__(self, *exc: Any) -> None:
        return None

    def tick(self, info: Any) -> None:
        self.t = info.t
        if info.queue is not None:
            snap = info.queue.snapshot()
            current = snap.current.id if snap.current is not None else None
            if current != self._current and snap.current is not None:
                self._emit({"t": info.t, "task": snap.current.brief()})
            self._current = current
        if info.active != self._active:
            self._active = list(info.active)
            if info.active:
                self._emit({"t": info.t, "active": list(info.active)})

    def log(self, path: str, message: str) -> None:
        self._emit({"t": self.t, "log": message, "path": path})

    def _emit(self, event: dict[str, Any]) -> None:
        t = f"{event['t']:9.2f}s"
        if "task" in event:
            print(f"{t}  task    {event['task']}", flush=True)
        elif "log" in event:
            print(f"{t}  log     {event['path']}: {event['log']}", flush=True)
        else:
            print(f"{t}  active  {' | '.join(event['active'])}", flush=True)

    def done(self, name: str, result: Any) -> None:
        word = "succeeded" if result.succeeded else "did not succeed"
        print(f"mission {name!r} {word}: outcome {result.outcome!r} ({result.reason}) after {result.ticks} ticks, "
              f"{result.time:.2f} s", flush=True)


class JsonView(PlainView):
    """The same events as :class:`PlainView`, as JSON Lines (``--jsonl``)."""

    def _emit(self, event: dict[str, Any]) -> None:
        print(json.dumps(event), flush=True)

    def done(self, name: str, result: Any) -> None:
        print(json.dumps({"mission": name, "outcome": result.outcome, "reason": result.reason,
                          "succeeded": result.succeeded, "ticks": result.ticks, "time": result.time}), flush=True)


class LiveView(PlainView):
    """A rich.live panel: the clock, the active state paths, the task queue, the last log lines."""

    REFRESH = 0.1
    """Seconds of wall time between redraws (the panel, not the mission, reads wall time)."""

    def __init__(self) -> None:
        super().__init__()
        from rich.live import Live

        from engine.terminal import console

        self.console = console()
        self.live = Live(console=self.console, auto_refresh=False, transient=False)
        self.logs: list[str] = []
        self.info: Any = None
        self._last = 0.0

    def __enter__(self) -> "LiveView":
        self.live.__enter__()
        return self

    def __exit__(self, *exc: Any) -> None:
        if self.info is not None:
            self.live.update(self._render(), refresh=True)
        self.live.__exit__(*exc)

    def tick(self, info: Any) -> None:
        import time

        self.info = info
        self.t = info.t
        now = time.monotonic()
        if now - self._last >= self.REFRESH:
            self._last = now
            self.live.update(self._render(), refresh=True)

    def log(self, path: str, message: str) -> None:
        self.logs = (self.logs + [f"{self.t:7.2f}s {path}: {message}"])[-6:]

    def _render(self) -> Any:
        from rich.console import Group
        from rich.panel import Panel
        from rich.text import Text

        info = self.info
        parts: list[Any] = [Text(f"t = {info.t:.2f} s   tick {info.tick}   {info.status}", style="bold")]
        parts.append(Text("active: ", style="cyan") + Text("\n        ".join(info.active) or "-"))
        queue = _queue_lines(info.queue)
        if queue:
            parts.append(Text("queue:", style="cyan"))
            parts.extend(Text("  " + line) for line in queue)
        if self.logs:
            parts.append(Text("log:", style="cyan"))
            parts.extend(Text("  " + line, style="dim") for line in self.logs)
        return Panel(Group(*parts), title="homebot run", expand=False)

    def done(self, name: str, result: Any) -> None:
        style = "green" if result.succeeded else "red"
        self.console.print(f"[{style}]mission {name!r}: outcome {result.outcome!r}[/] ({result.reason}) after "
                           f"{result.ticks} ticks, {result.time:.2f} s")
