"""The recorder: channels on one foxglove Context, an MCAP sink and an optional live server."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from typing import Any, Protocol

from engine.errors import HomebotError, NotAvailable

LIVE_HOST = "127.0.0.1"
"""The live stream listens on localhost only: a robot's camera is nobody else's business."""
DEFAULT_PORT = 8765
"""Foxglove's default WebSocket port."""
DEFAULT_IMAGE_HZ = 5.0
DEFAULT_IMAGE_SCALE = 0.5
"""Recorded images at half the camera's size (same field of view): a quarter of the pixels to
render on a CPU-only machine; ``--image-scale 1`` records them full size."""

# JSON schemas of the engine's own channels (foxglove shows them in its Raw Messages panel)
ACTIVE_SCHEMA = {"type": "object", "title": "homebot.ActiveStates", "properties": {
    "tick": {"type": "integer"}, "t": {"type": "number"}, "status": {"type": "string"},
    "active": {"type": "array", "items": {"type": "string"}}}}
QUEUE_SCHEMA = {"type": "object", "title": "homebot.TaskQueue", "properties": {
    "paused": {"type": "boolean"}, "current": {"type": ["object", "null"]},
    "pending": {"type": "array"}, "done": {"type": "array"}}}
SPEECH_SCHEMA = {"type": "object", "title": "homebot.Speech", "properties": {
    "direction": {"type": "string", "enum": ["in", "out"]}, "text": {"type": "string"}}}


class Collector(Protocol):
    """A source of channels, called after every tick with the simulated time and the tick's info."""

    def collect(self, rec: Recorder, t: float, info: Any) -> None: ...


def _foxglove() -> Any:
    try:
        import foxglove
    except ImportError:
        raise NotAvailable("recording needs the foxglove SDK", hint="pip install foxglove-sdk mcap") from None
    return foxglove


def ns(t: float) -> int:
    """Simulated seconds as the nanoseconds foxglove stamps messages with."""
    return round(t * 1e9)


class Recorder:
    """Channels by topic, created on first use; counts of what was logged (for summaries, tests).

    Args:
        mcap: file to write (overwritten), or None.
        live_port: serve the channels over Foxglove's WebSocket protocol on 127.0.0.1:PORT
            (0: any free port, read :attr:`port`), or None for no server.
        image_hz: rate of colour and depth images (the costly channels).
        image_scale: their size relative to the camera's (0 < scale <= 1; calibration to match).
    """

    def __init__(self, mcap: str | Path | None = None, live_port: int | None = None,
                 image_hz: float = DEFAULT_IMAGE_HZ, name: str = "homebot",
                 image_scale: float = DEFAULT_IMAGE_SCALE) -> None:
        fg = _foxglove()
        self.fg = fg
        from foxglove.messages import Timestamp

        self._Timestamp = Timestamp  # one import, not one per message
        self.ctx = fg.Context()
        self.image_hz = float(image_hz)
        self.image_scale = float(image_scale)
        self.channels: dict[str, Any] = {}
        self.counts: Counter[str] = Counter()
        self.first: dict[str, int] = {}
        self.last: dict[str, int] = {}
        self.collectors: list[Collector] = []
        self.t = 0.0
        self.path = Path(mcap) if mcap is not None else None
        self.writer: Any = None
        self.server: Any = None
        self._active: list[str] | None = None
        self._queue: str | None = None
        self.root: Any = None
        self.clock: Any = None
        """The runner's root node (set by :func:`attach`; collectors look for running skills in it)."""
        if self.path is not None:
            try:
                self.writer = fg.open_mcap(str(self.path), allow_overwrite=True, context=self.ctx)
            except Exception as exc:  # noqa: BLE001 - the SDK's error types are not public
                raise HomebotError(f"cannot write the recording {str(self.path)!r}: {exc}",
                                   hint="check that the directory exists and is writable") from None
        self.relay: Any = None
        if live_port is not None:
            relay = _relay_available()
            try:  # behind the relay (both protocol names), the SDK's server takes a private port
                self.server = fg.start_server(name=name, host=LIVE_HOST, port=0 if relay else int(live_port),
                                              context=self.ctx)
                if relay:
                    from engine.recording.relay import Relay

                    self.relay = Relay(LIVE_HOST, int(live_port), int(self.server.port))
            except Exception as exc:  # noqa: BLE001
                self.close()
                raise HomebotError(f"cannot serve the live stream on {LIVE_HOST}:{live_port}: {exc}",
                                   hint="another program holds the port? choose one with --port P") from None

    @property
    def port(self) -> int | None:
        """The live stream's port: the relay's, else the SDK server's (None: no live stream)."""
        if self.relay is not None:
            return int(self.relay.port)
        return None if self.server is None else int(self.server.port)

    # -- channels -------------------------------------------------------------------------
    def typed(self, topic: str, kind: str) -> Any:
        """The channel of a Foxglove schema (``kind``: FrameTransforms, LaserScan, Grid, ...)."""
        ch = self.channels.get(topic)
        if ch is None:
            import foxglove.channels as chans

            ch = getattr(chans, f"{kind}Channel")(topic, context=self.ctx)
            self.channels[topic] = ch
        return ch

    def log(self, topic: str, kind: str, msg: Any, t: float | None = None) -> None:
        """Log a Foxglove message on ``topic`` at simulated time ``t`` (default: the last tick's)."""
        stamp = ns(self.t if t is None else t)
        self.typed(topic, kind).log(msg, log_time=stamp)
        self._count(topic, stamp)

    def log_json(self, topic: str, schema: dict[str, Any], value: dict[str, Any], t: float | None = None) -> None:
        """Log a JSON message on a channel with a JSON schema (the engine's own channels)."""
        ch = self.channels.get(topic)
        if ch is None:
            ch = self.fg.Channel(topic, schema=schema, context=self.ctx)
            self.channels[topic] = ch
        stamp = ns(self.t if t is None else t)
        ch.log(json.dumps(value, default=str), log_time=stamp)
        self._count(topic, stamp)

    def _count(self, topic: str, stamp: int) -> None:
        self.counts[topic] += 1
        self.first.setdefault(topic, stamp)
        self.last[topic] = stamp

    def timestamp(self, t: float | None = None) -> Any:
        v = ns(self.t if t is None else t)
        return self._Timestamp(v // 1_000_000_000, v % 1_000_000_000)

    # -- what the engine knows ------------------------------------------------------------
    def tick(self, info: Any) -> None:
        """Runner hook: active states and the queue when they change, then every collector."""
        self.t = float(info.t)
        if info.active != self._active:
            self._active = list(info.active)
            self.log_json("/mission/active", ACTIVE_SCHEMA,
                          {"tick": info.tick, "t": info.t, "status": info.status, "active": list(info.active)})
        if info.queue is not None:
            snap = queue_state(info.queue)
            key = json.dumps(snap, sort_keys=True, default=str)
            if key != self._queue:
                self._queue = key
                self.log_json("/mission/queue", QUEUE_SCHEMA, snap)
        for c in self.collectors:
            c.collect(self, self.t, info)

    def log_line(self, path: str, message: str) -> None:
        """Runner ``log`` callback: a skill's log line as a foxglove Log."""
        from foxglove.messages import Log, LogLevel

        t = self.clock.now() if self.clock is not None else self.t  # logged during a tick: that tick's time
        self.log("/log", "Log", Log(timestamp=self.timestamp(t), level=LogLevel.Info, message=str(message), name=path), t)

    def speech(self, direction: str, text: str, t: float) -> None:
        self.log_json("/speech", SPEECH_SCHEMA, {"direction": direction, "text": text}, t)

    def blackboard(self, scope: str, key: str, value: Any) -> None:
        """A blackboard write: collectors with ``on_blackboard`` see it (typed perception outputs)."""
        for c in self.collectors:
            fn = getattr(c, "on_blackboard", None)
            if fn is not None:
                fn(self, self.t, scope, key, value)

    def summary(self) -> dict[str, dict[str, Any]]:
        return {topic: {"count": n, "first": self.first[topic] / 1e9, "last": self.last[topic] / 1e9}
                for topic, n in sorted(self.counts.items())}

    def close(self) -> None:
        for c in self.collectors:
            fn = getattr(c, "close", None)
            if fn is not None:
                fn(self)
        if self.writer is not None:
            self.writer.close()
            self.writer = None
        if getattr(self, "relay", None) is not None:
            self.relay.close()
            self.relay = None
        if self.server is not None:
            self.server.stop()
            self.server = None


def _relay_available() -> bool:
    """The relay that also accepts ``foxglove.websocket.v1`` needs the websockets package."""
    try:
        import websockets.asyncio.server  # noqa: F401
    except ImportError:
        return False
    return True


def queue_state(queue: Any) -> dict[str, Any]:
    """The task queue as plain data (the ``/mission/queue`` channel and the web view)."""
    snap = queue.snapshot()

    def task(t: Any) -> dict[str, Any]:
        return {"id": t.id, "kind": t.kind, "brief": t.brief()}

    return {"paused": bool(snap.paused), "current": task(snap.current) if snap.current is not None else None,
            "current_path": getattr(snap, "current_path", None),
            "pending": [task(t) for t in snap.pending],
            "done": [{**task(r.task), "outcome": r.outcome, "note": r.note} for r in snap.records]}


def prepare(backend: str | None = None) -> None:
    """Announce a recording before the backend (named ``backend``, if known) is built: each
    ``homebot.recorders`` plug-in whose module has a ``prepare(backend=...)`` gets to run it (the
    sim's forks its render workers' zygote while the process has no GL context yet, so a worker
    starts without a fresh interpreter's imports). A plug-in that fails here only loses that head
    start."""
    import importlib
    from importlib.metadata import entry_points

    seen: set[str] = set()
    for ep in sorted(entry_points(group="homebot.recorders"), key=lambda e: e.name):
        module = ep.value.partition(":")[0]
        if module in seen:
            continue
        seen.add(module)
        try:
            fn = getattr(importlib.import_module(module), "prepare", None)
            if fn is not None:
                fn(backend=backend)
        except Exception:  # noqa: BLE001, S112 - an optional speed-up, never a reason to fail a run
            continue


def robot_collectors(backend: Any) -> list[Collector]:
    """Collectors for this backend from the ``homebot.recorders`` entry point group: each entry
    is a callable ``(backend) -> list of collectors`` (empty when it does not apply)."""
    from importlib.metadata import entry_points

    found: list[Collector] = []
    for ep in sorted(entry_points(group="homebot.recorders"), key=lambda e: e.name):
        found.extend(ep.load()(backend))
    # a collector that ``provides`` a channel group (the sim's off-thread camera: "images")
    # takes it over from the others (``yield_channels``)
    for c in found:
        groups = set(getattr(c, "provides", ()))
        if groups:
            for other in found:
                if other is not c and hasattr(other, "yield_channels"):
                    other.yield_channels(groups)
    return found


def attach(runner: Any, rec: Recorder, backend: Any = None) -> Recorder:
    """Feed ``rec`` from ``runner``: its tick hook, its log lines (chained with any log callback
    already set), the blackboard's writes (chained with the tracer's) and the backend's collectors."""
    rec.root = runner.root
    rec.clock = runner.clock
    found = robot_collectors(backend if backend is not None else runner.backend)
    rec.collectors.extend(found)
    for c in found:  # e.g. a render worker builds its world while the run starts
        start = getattr(c, "start", None)
        if start is not None:
            start(rec)
    runner.add_hook(rec.tick)
    previous_log = runner.log

    def log(path: str, message: str) -> None:
        if previous_log is not None:
            previous_log(path, message)
        rec.log_line(path, message)

    runner.log = log
    bb = runner.blackboard
    previous = bb._recorder

    def on_write(scope: str, key: str, value: Any) -> None:
        if previous is not None:
            previous(scope, key, value)
        rec.blackboard(scope, key, value)

    bb._recorder = on_write
    return rec


def record_run(runner: Any, mcap: str | Path, backend: Any = None, image_hz: float = DEFAULT_IMAGE_HZ,
               image_scale: float = DEFAULT_IMAGE_SCALE) -> Any:
    """Run ``runner`` to its end while recording to ``mcap``; returns the run's result. The call
    ``homebot eval --record-failures DIR`` makes per episode (it keeps the file if it failed)."""
    rec = attach(runner, Recorder(mcap, image_hz=image_hz, image_scale=image_scale), backend)
    try:
        return runner.run()
    finally:
        rec.close()


def read_summary(path: str | Path) -> dict[str, Any]:
    """Channels of an MCAP file with schema, message count and first/last log time (seconds),
    read with the ``mcap`` reader (what ``homebot trace FILE.mcap`` prints)."""
    try:
        from mcap.reader import make_reader
    except ImportError:
        raise NotAvailable("reading MCAP needs the mcap package", hint="pip install mcap") from None
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            summary = reader.get_summary()
            if summary is None or summary.statistics is None:
                raise HomebotError(f"{path} has no MCAP summary (the recording was cut off?)")
            stats = summary.statistics
            first: dict[int, int] = {}
            last: dict[int, int] = {}
            for _schema, channel, message in reader.iter_messages(log_time_order=False):
                first[channel.id] = min(first.get(channel.id, message.log_time), message.log_time)
                last[channel.id] = max(last.get(channel.id, message.log_time), message.log_time)
    except FileNotFoundError:
        raise HomebotError(f"no such file {str(path)!r}") from None
    except HomebotError:
        raise
    except Exception as exc:  # noqa: BLE001 - the reader's errors for a damaged file
        raise HomebotError(f"{path} is not a readable MCAP file: {exc}",
                           hint="record one with `homebot run MISSION --mcap FILE`") from None
    channels = []
    for cid, ch in sorted(summary.channels.items(), key=lambda kv: kv[1].topic):
        schema = summary.schemas.get(ch.schema_id)
        channels.append({"topic": ch.topic, "schema": schema.name if schema else "", "encoding": ch.message_encoding,
                         "count": int(stats.channel_message_counts.get(cid, 0)),
                         "first": first.get(cid, 0) / 1e9, "last": last.get(cid, 0) / 1e9})
    return {"messages": int(stats.message_count), "start": stats.message_start_time / 1e9,
            "end": stats.message_end_time / 1e9, "channels": channels}

__all__ = [
    "DEFAULT_PORT",
    "LIVE_HOST",
    "Collector",
    "Recorder",
    "attach",
    "ns",
    "prepare",
    "queue_state",
    "read_summary",
    "record_run",
    "robot_collectors",
]
