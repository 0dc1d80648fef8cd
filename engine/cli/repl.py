"""``homebot repl``: type commands, see their clauses and tasks, run them on a robot.

Each line is a GPSR command (parsed by :mod:`engine.language`) or a REPL command (``:help``).
A parsed command's tasks go to a task queue (:class:`engine.task_queue.TaskQueue`) that a
runner ticks in a background thread, on the chosen backend, each task through its machine
``missions/tasks/<kind>.yaml``. A task kind without a machine file is reported plainly and the
sentence is not queued: nothing is pretended. An unparseable line shows where it failed and the
closest names, and the REPL carries on.

Line editing, tab completion of the arena's names and a history kept between sessions (in
``$XDG_STATE_HOME/homebot/history``, default ``~/.local/state/homebot/history``) come from
readline when standard input is a terminal; from a pipe, lines are read one by one.
"""

from __future__ import annotations

import argparse
import os
import sys
import threading
from importlib import resources
from pathlib import Path
from typing import Any

from engine.cli.args import text_line
from engine.errors import HomebotError

SUMMARY = "type commands, see their tasks, run them on a robot"
DESCRIPTION = """\
An interactive command line for the robot: type a GPSR command, see its clauses and tasks, and
the tasks are queued and run (each through missions/tasks/<kind>.yaml) on the backend. Tab
completes the arena's names; history is kept in $XDG_STATE_HOME/homebot/history."""

HELP = """\
Type a command, e.g. "go to the kitchen then find a cup and take it and bring it to me".
Its clauses and tasks are shown and the tasks are queued for the robot. When a paraphrase
could mean two things ("...and give it": to you, or to Morgan?) the robot asks one question
and the next line answers it ("me", "Morgan"). Errors and "not queued" go to stderr.
  :help            this text
  :tasks           the queue: running, pending and finished tasks, the active states and
                   what perception last saw
  :watch [SECONDS] a live panel of the same until the queue is idle (Ctrl-C back to the prompt)
  :pause           start no new task (the running one goes on); :resume to go on
  :cancel          halt the running task (the robot stops, the skills clean up)
  :clear           drop the pending tasks
  :wait [SECONDS]  wait until the queue has nothing left to do (for scripts)
  :wait running    wait until a task is running (for scripts)
  :speed N|max     run N times faster than the wall clock (1 = real time), or as fast as it can
  :arena FILE      parse with another arena file from now on
  :quit            leave (Ctrl-D too)
Tab completes rooms, locations, objects, names and categories."""
EXAMPLES = """

examples:
  homebot repl --backend sim                      # type "go to the kitchen" and watch it drive
  homebot repl --backend dry --arena missions/arenas/eindhoven2024.yaml
  echo "go to the kitchen" | homebot repl --backend dry
  homebot repl --backend sim --speed 4           # four seconds of robot time per second
  homebot repl --backend sim --gui                # and watch it in the simulator's window
  homebot repl --backend sim --mcap session.mcap --live   # record it, and watch it in Foxglove"""

COMMANDS = (":help", ":tasks", ":watch", ":pause", ":resume", ":cancel", ":clear", ":wait", ":speed", ":arena",
            ":quit")


def parse_speed(text: str) -> float | None:
    """``N`` (a positive factor on the wall clock) or ``max`` (None: no pacing at all)."""
    import math

    word = text.strip().lower()
    if word == "max":
        return None
    value = float(word)  # ValueError for anything else
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"speed must be a positive number or 'max', not {text!r}")
    return value


def _speed_arg(text: str) -> float | None:
    try:
        return parse_speed(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number or 'max', not {text!r}") from None


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = HELP + EXAMPLES
    parser.add_argument("--arena", metavar="FILE", help="arena YAML to parse with (default: the simulated home's)")
    parser.add_argument("--backend", default=None,
                        help="backend that runs the queue: sim (default when installed) or dry")
    parser.add_argument("--robot", default="hsr", help="robot for the sim backend (default hsr)")
    parser.add_argument("--world", default=None, help="world for the sim backend (default apartment)")
    parser.add_argument("--tasks", metavar="DIR", default=None,
                        help="folder of task machines <kind>.yaml (default missions/tasks)")
    parser.add_argument("--speed", metavar="N|max", type=_speed_arg, default=1.0,
                        help="robot time per wall-clock second: 1 real time (default), 4 four times faster, "
                             "max as fast as the machine goes (also :speed at the prompt)")
    parser.add_argument("--gui", action="store_true", help="show the simulator's window (sim backend; needs a display)")
    from engine.cli.run import add_recording_arguments

    add_recording_arguments(parser)  # --mcap FILE, --live [--port P], --image-hz HZ


def history_path() -> Path:
    base = os.environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local", "state")
    return Path(base) / "homebot" / "history"


def default_tasks_dir() -> Path:
    return Path(str(resources.files("missions").joinpath("tasks")))


class Session:
    """The REPL's state: the language front end, the queue and the thread that runs it."""

    def __init__(self, arena: str | None, backend: str, robot: str, world: str | None, out: Any,
                 tasks: str | None = None, err: Any = None, speed: float | None = 1.0, gui: bool = False) -> None:
        from engine.language import front_end

        self.tasks_dir = Path(tasks) if tasks else default_tasks_dir()
        self.arena_path = arena
        self.front = front_end(arena)
        self.backend_name = backend
        self.robot = robot
        self.world = world
        self.out = out
        self.err = err if err is not None else out  # parse errors and "not queued" (stderr in a terminal)
        self.pending: Any = None  # a question the fallback asked; the next line answers it
        self.queue: Any = None
        self.runner: Any = None
        self.backend: Any = None
        self.thread: threading.Thread | None = None
        self.enqueued_at = 0  # runner tick of the last append; the queue applies it a tick later
        self._reported = 0  # task records already announced
        self.record_args: Any = None  # the --mcap/--live options (homebot repl), or None
        self.recorder: Any = None
        from engine.cli.repl_view import PerceptionWatch

        self.watch = PerceptionWatch()  # what perception last wrote (the runner's trace, filtered)
        self.active: list[str] = []  # the active state paths after the last tick
        self.t = 0.0
        self.speed = speed  # robot seconds per wall second; None: unpaced (max)
        self.gui = gui  # the simulator's window (the backend opens it when the first task is queued)
        self._pace_from: tuple[float, float, float] | None = None  # (wall, robot time, speed) pacing counts from

    # -- the queue ----------------------------------------------------------------------------
    def missing_machines(self, kinds: list[str]) -> list[str]:
        folder = self.tasks_dir
        # for_each is the engine's loop (engine.task_loop), built without a machine file
        return sorted({k for k in kinds if k != "for_each" and not (folder / f"{k}.yaml").exists()})

    def _start_queue(self) -> None:
        from engine.dsl.build import task_factory
        from engine.registry import backend_factory
        from engine.runner import Runner
        from engine.task_queue import TaskQueue

        if self.record_args is not None:
            from engine.cli.run import prepare_recording

            prepare_recording(self.record_args)
        if self.gui and self.backend_name == "dry":
            self.err.print("--gui: the dry backend has no robot to show; running without a window", markup=False)
        extra = {"gui": True} if self.gui else {}
        self.backend = backend_factory(self.backend_name)(robot=self.robot, world=self.world, seed=0, **extra)
        self.queue = TaskQueue(task_factory(self.tasks_dir), keep_alive=True, policy="skip")
        from engine.trace import Tracer

        self.runner = Runner(self.queue, backend=self.backend, hooks=[self._report, self._pace], log=self._log,
                             tracer=Tracer(self.watch))
        if self.record_args is not None:  # --mcap / --live: recorded from the first tick on
            from engine.cli.run import start_recording

            try:
                self.recorder = start_recording(self.record_args, self.runner, self.backend)
            except HomebotError as exc:  # e.g. the port is taken: the queue runs, unrecorded
                self.err.print(f"not recording: {exc.render()}", markup=False)
        self.thread = threading.Thread(target=self._run, name="homebot-queue", daemon=True)
        self.thread.start()

    def _log(self, path: str, message: str) -> None:
        """Skill log lines (queue thread): kept, so a failed task can say why it failed."""
        self._last_log = message

    def _report(self, info: Any) -> None:
        """Runner hook (queue thread): say when a task ends, with the robot's clock and, for a
        failure, the reason its skill gave (e.g. ``no_valid_path: the door to the bedroom is closed``)."""
        self.active, self.t = list(info.active), info.t
        records = info.queue.snapshot().records
        for rec in records[self._reported:]:
            mark = "ok" if rec.succeeded else "!!"
            last = getattr(self, "_last_log", "")
            why = rec.note or ("" if rec.succeeded or not last else last.splitlines()[0])
            note = f" ({why})" if why else ""
            self.out.print(f"[{mark}] t={info.t:.1f}s {rec.task.brief()} ended {rec.outcome}{note}", markup=False)
        if len(records) > self._reported:
            self._last_log = ""  # what is logged from now on belongs to the next task
        self._reported = len(records)

    def _pace(self, info: Any) -> None:
        """Runner hook (queue thread): keep robot time at ``speed`` times the wall clock (the
        runner's own ``realtime`` knows only 1x). A change of speed, or falling more than half a
        second behind (a slow tick), counts afresh from now, so the robot never bursts to catch up."""
        import time

        speed = self.speed
        now = time.monotonic()
        if speed is None:
            self._pace_from = None
            return
        if self._pace_from is None or self._pace_from[2] != speed:
            self._pace_from = (now, info.t, speed)
            return
        wall0, t0, _ = self._pace_from
        delay = wall0 + (info.t - t0) / speed - now
        if delay > 0:
            time.sleep(delay)
        elif delay < -0.5:
            self._pace_from = (now, info.t, speed)

    def set_speed(self, text: str) -> None:
        try:
            self.speed = parse_speed(text)
        except ValueError:
            self.out.print("usage: :speed N|max (N > 0; 1 is real time)", markup=False)
            return
        self.out.print("speed: " + ("max (unpaced)" if self.speed is None else f"{self.speed:g}x the wall clock"))

    def _run(self) -> None:
        try:
            self.runner.run()
        except Exception as exc:  # noqa: BLE001 - shown in the REPL, which carries on
            self.out.print(f"[red]queue stopped: {type(exc).__name__}: {exc}[/red]")

    def enqueue(self, understanding: Any) -> None:
        kinds = [s["kind"] for s in understanding.steps]
        missing = self.missing_machines(kinds)
        if missing:
            self.err.print(
                f"not queued: no task machine for {', '.join(missing)} "
                f"({self.tasks_dir / (missing[0] + '.yaml')} does not exist yet); nothing was run", markup=False)
            return
        if self.queue is None:
            self._start_queue()
        self.queue.extend(understanding.tasks())
        self.enqueued_at = self.runner.ticks
        self.out.print(f"queued {len(kinds)} task{'s' if len(kinds) != 1 else ''} on the {self.backend_name} backend")

    def show_tasks(self) -> None:
        if self.queue is None:
            self.out.print("no task queued yet")
            return
        from engine.cli.repl_view import queue_lines

        snap = self.queue.snapshot()
        state = "paused" if snap.paused else "running"
        self.out.print(f"queue ({state}, policy {snap.policy}):")
        for line in queue_lines(snap):
            self.out.print("  " + line, markup=False)
        if snap.current is not None:
            self.out.print("active: " + ("; ".join(self.active) or "-"), markup=False)
        self.out.print(f"perception: {self.watch.line()}", markup=False)

    def live(self, seconds: float) -> None:
        """A rich live panel (queue, active states, last perception) until the queue is idle,
        ``seconds`` of wall time pass, or Ctrl-C."""
        import time

        from rich.live import Live

        from engine.cli.repl_view import panel

        if self.queue is None:
            self.out.print("no task queued yet")
            return
        deadline = time.monotonic() + seconds
        try:
            with Live(console=self.out, auto_refresh=False, transient=False) as view:
                while time.monotonic() < deadline:
                    snap = self.queue.snapshot()
                    view.update(panel(snap, self.active, self.watch.line(), self.t), refresh=True)
                    settled = self.runner.ticks >= self.enqueued_at + 2 or not self.thread.is_alive()
                    if settled and snap.current is None and not snap.pending and not snap.inbox:
                        break
                    time.sleep(0.1)
        except KeyboardInterrupt:
            self.out.print("back to the prompt (the queue goes on)")

    def drain(self, interactive: bool) -> None:
        """At the end of input: wait for the running and pending tasks (Ctrl-C drops them, and
        says which)."""
        if self.queue is None:
            return
        snap = self.queue.snapshot()
        left = ([snap.current] if snap.current is not None else []) + list(snap.pending)
        if not left and not snap.inbox:
            return
        self.err.print(f"end of input: waiting for {len(left) or snap.inbox} task(s) to finish (Ctrl-C drops them)", markup=False)
        try:
            if interactive:
                self.live(1e9)
            else:
                self.wait(1e9, quiet=True)
        except KeyboardInterrupt:
            snap = self.queue.snapshot()
            left = ([snap.current] if snap.current is not None else []) + list(snap.pending)
            if left:
                self.err.print("dropped: " + ", ".join(t.brief() for t in left), markup=False)

    def control(self, op: str) -> None:
        if self.queue is None:
            self.out.print("no task queued yet")
            return
        getattr(self.queue, op)()
        self.out.print({"pause": "paused: no new task starts", "resume": "resumed",
                        "cancel": "cancelling the running task", "clear": "pending tasks dropped"}[op])

    def wait(self, seconds: float, until_running: bool = False, quiet: bool = False) -> None:
        """Block the prompt until the queue is idle, or until a task runs (wall time)."""
        import time

        if self.queue is None:
            self.out.print("no task queued yet")
            return
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            snap = self.queue.snapshot()
            if until_running and snap.current is not None:
                self.out.print(f"running {snap.current.brief()}")
                return
            settled = self.runner.ticks >= self.enqueued_at + 2 or not self.thread.is_alive()
            if not until_running and settled and snap.current is None and not snap.pending and not snap.inbox:
                if not quiet:
                    self.out.print("queue idle")
                return
            time.sleep(0.02)
        self.out.print(f"still busy after {seconds:g} s")

    def close(self) -> None:
        if self.runner is not None:
            self.runner.cancel("repl closed")
        if self.thread is not None:
            self.thread.join(timeout=5)
        if self.recorder is not None:
            self.recorder.close()
        if self.backend is not None:
            self.backend.close()

    # -- one line -----------------------------------------------------------------------------
    def handle(self, line: str) -> bool:
        """Act on one line; False to leave."""
        from engine.language.render import Renderer

        line = line.strip()
        if not line or line.startswith("#"):
            return True
        if line.startswith(":"):
            word, _, rest = line.partition(" ")
            if word in (":quit", ":q", ":exit"):
                return False
            if word == ":help":
                self.out.print(HELP, markup=False)
            elif word == ":tasks":
                self.show_tasks()
            elif word == ":watch":
                try:
                    self.live(float(rest) if rest.strip() else 600.0)
                except ValueError:
                    self.out.print("usage: :watch [SECONDS]", markup=False)
            elif word in (":pause", ":resume", ":cancel", ":clear"):
                self.control(word[1:])
            elif word == ":wait":
                arg = rest.split()
                until_running = bool(arg) and arg[0] == "running"
                if until_running:
                    arg = arg[1:]
                try:
                    seconds = float(arg[0]) if arg else 600.0
                except ValueError:
                    self.out.print("usage: :wait [running] [SECONDS]", markup=False)
                    return True
                self.wait(seconds, until_running)
            elif word == ":speed":
                self.set_speed(rest)
            elif word == ":arena":
                self.switch_arena(rest.strip())
            else:
                from engine.registry import unknown_name_hint

                self.out.print(f"unknown command {word!r}; {unknown_name_hint(word, set(COMMANDS), 'commands')}",
                               markup=False)
            return True
        if self.pending is not None:  # this line answers the question asked about the last one
            asked, self.pending = self.pending, None
            u = self.front.answer(asked, line)
        else:
            u = self.front.understand(line)
        Renderer(self.out, self.err).show(u, ask=True)
        if u.question:
            self.pending = u
            return True
        if u.ok:
            try:
                self.enqueue(u)
            except HomebotError as exc:  # e.g. the backend could not start: say so, carry on
                self.err.print(f"not queued: {exc.render()}", markup=False)
        return True

    def switch_arena(self, path: str) -> None:
        from engine.language import front_end

        if not path:
            self.out.print("usage: :arena FILE", markup=False)
            return
        try:
            self.front = front_end(path)
        except HomebotError as exc:
            self.out.print(exc.render(), markup=False)
            return
        self.arena_path = path
        a = self.front.arena
        for warning in a.warnings:
            self.out.print(warning, markup=False)
        self.out.print(f"arena {path}: {len(a.rooms)} rooms, {len(a.locations)} locations, {len(a.objects)} objects, "
                       f"{len(a.names)} names", markup=False)


def _readline_setup(session: Session) -> Any:
    try:
        import readline
    except ImportError:  # pragma: no cover - no readline on this platform
        return None
    from engine.language.completion import Completer

    def completer_for() -> Completer:
        return Completer(session.front.arena.all_names(), COMMANDS)

    state: dict[str, Any] = {"completer": completer_for(), "front": session.front, "matches": []}

    def complete(text: str, index: int) -> str | None:
        if index == 0:
            if state["front"] is not session.front:  # :arena switched
                state["completer"], state["front"] = completer_for(), session.front
            before = readline.get_line_buffer()[: readline.get_endidx()]
            state["matches"] = state["completer"].complete(before, text)
        matches = state["matches"]
        return matches[index] if index < len(matches) else None

    readline.set_completer(complete)
    readline.set_completer_delims(" \t\n")
    readline.parse_and_bind("tab: complete")
    path = history_path()
    try:
        readline.read_history_file(path)
    except OSError:
        pass
    readline.set_history_length(1000)
    return readline


def _save_history(readline: Any) -> None:
    if readline is None:
        return
    path = history_path()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        readline.write_history_file(path)
    except OSError:
        pass


def _default_backend() -> str:
    from engine.registry import names

    return "sim" if "sim" in names("homebot.backends") else "dry"


def run(args: argparse.Namespace) -> int:
    from engine.errors import NotAvailable
    from engine.registry import names, unknown_name_hint

    backend = args.backend or _default_backend()
    if backend not in names("homebot.backends"):
        raise NotAvailable(f"unknown backend {backend!r}",
                           hint=unknown_name_hint(backend, set(names("homebot.backends")), "backends"))
    args.backend = backend
    from engine.terminal import console

    out = console(highlight=False, soft_wrap=True)
    err = console(sys.stderr, highlight=False, soft_wrap=True)
    session = Session(args.arena, args.backend or _default_backend(), args.robot, args.world, out, args.tasks, err,
                      speed=getattr(args, "speed", 1.0), gui=getattr(args, "gui", False))
    session.record_args = args if (getattr(args, "mcap", None) or getattr(args, "live", False)) else None
    interactive = sys.stdin.isatty()
    readline = _readline_setup(session)
    if interactive:
        out.print(f"homebot repl: arena {session.front.arena.source}, backend {session.backend_name}. "
                  "Type :help, Tab completes names, Ctrl-D leaves.", markup=False)
    try:
        while True:
            try:
                line = input("homebot> " if interactive else "")
            except EOFError:
                session.drain(interactive)
                break
            except KeyboardInterrupt:
                out.print("")
                continue
            except UnicodeDecodeError:
                line = "\x00"
            text_line(line, "a line of standard input")
            if readline is not None and not interactive and line.strip():
                readline.add_history(line)
            try:
                if not session.handle(line):
                    break
            except Exception as exc:  # noqa: BLE001 - a bug must not end the user's session
                out.print(f"internal error: {type(exc).__name__}: {exc} (the REPL carries on; please report it)",
                          markup=False)
    finally:
        _save_history(readline)
        session.close()
    return 0
