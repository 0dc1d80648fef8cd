"""The web mission view's HTTP server (standard library only; every asset is in ``static/``).

The page polls ``/api/state`` a few times a second; typed sentences go to ``POST /api/command``
and are handled by a :class:`engine.cli.repl.Session` - the REPL's parser, renderer, errors and
task queue, word for word - whose printed output is captured and sent back. POSTs must carry a
JSON body (``Content-Type: application/json``): a page on another site cannot send one without a
CORS preflight, which this server never answers, so it cannot drive the robot.
"""

from __future__ import annotations

import contextlib
import json
import shutil
import subprocess
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from pathlib import Path
from typing import Any

from engine.cli.repl import Session

STATIC = {"/": ("index.html", "text/html; charset=utf-8"), "/app.js": ("app.js", "text/javascript; charset=utf-8"),
          "/app.css": ("app.css", "text/css; charset=utf-8")}
IMAGE_HZ = 2.0
"""Camera frames for the page: 2 a second is enough to follow the robot and cheap to render."""


class Lines:
    """A file-like sink for a rich console: keeps the printed lines until :meth:`take` (thread-safe)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._buf = ""
        self.lines: list[str] = []

    def write(self, text: str) -> int:
        with self._lock:
            self._buf += text
            *done, self._buf = self._buf.split("\n")
            self.lines.extend(done)
        return len(text)

    def flush(self) -> None:
        return None

    def isatty(self) -> bool:
        return False

    def take(self) -> list[str]:
        with self._lock:
            out, self.lines = self.lines, []
        return out


class WebSession(Session):
    """The REPL's session, plus what the page shows: active states, the robot's estimate, the
    latest camera frame and the map (through a sink-less :class:`engine.recording.Recorder`)."""

    def __init__(self, *args: Any, stubs: dict[str, Any] | None = None, **kw: Any) -> None:
        super().__init__(*args, **kw)
        self.stubs = stubs or {}
        self.active: list[str] = []
        self.t = 0.0
        self.pose: tuple[float, float, float] | None = None
        self.rec: Any = None

    def _start_queue(self) -> None:
        """As the REPL's, but the backend is built in the queue thread that ticks it: the EGL
        renderer draws black frames from a thread other than the one that created it."""
        from engine.dsl.build import task_factory
        from engine.registry import backend_factory
        from engine.runner import Runner
        from engine.task_queue import TaskQueue

        ready = threading.Event()
        failure: list[BaseException] = []
        with contextlib.suppress(Exception):  # the camera panel's worker starts without imports
            from engine.recording import prepare

            prepare(backend=self.backend_name)

        def body() -> None:
            try:
                self.backend = backend_factory(self.backend_name)(robot=self.robot, world=self.world, seed=0)
                self.queue = TaskQueue(task_factory(self.tasks_dir), keep_alive=True, policy="skip")
                self.runner = Runner(self.queue, backend=self.backend, realtime=True, hooks=[self._report], log=self._log)
                self._attach()
            except BaseException as exc:  # noqa: BLE001 - handed to the caller, which reports it
                failure.append(exc)
                return
            finally:
                ready.set()
            self._run()

        self.thread = threading.Thread(target=body, name="homebot-queue", daemon=True)
        self.thread.start()
        ready.wait()
        if failure:
            self.thread, self.queue, self.runner = None, None, None
            raise failure[0]

    def _attach(self) -> None:
        if self.stubs:
            from engine.stubs import apply_stubs

            apply_stubs(self.queue, self.stubs)
        self.runner.add_hook(self._watch)
        try:
            from engine.recording import Recorder, attach

            self.rec = attach(self.runner, Recorder(image_hz=IMAGE_HZ), self.backend)
        except Exception:  # noqa: BLE001 - no foxglove SDK: the page works without camera and map
            self.rec = None

    def _watch(self, info: Any) -> None:
        self.active, self.t = list(info.active), float(info.t)
        robot = getattr(self.backend, "robot", None)
        if robot is not None:
            p = robot.base.localisation.pose
            self.pose = (float(p.x), float(p.y), float(p.yaw))

    def close(self) -> None:
        super().close()
        if self.rec is not None:
            self.rec.close()


class App:
    """What the handlers share: the session, its output sinks and cached graphs and images."""

    def __init__(self, session: WebSession, out: Lines, err: Lines) -> None:
        self.session = session
        self.out, self.err = out, err
        self.lock = threading.Lock()  # one command at a time, as at a prompt
        self._graphs: dict[str, dict[str, Any]] = {}
        self._map_png: bytes | None = None

    # -- state --------------------------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        from engine.recording.recorder import queue_state

        s = self.session
        q = queue_state(s.queue) if s.queue is not None else None
        kind = q["current"]["kind"] if q and q["current"] else None
        rec = s.rec
        grid = getattr(rec, "map_grid", None)
        return {
            "t": s.t, "backend": s.backend_name, "queue": q, "active": s.active, "kind": kind,
            "graph_ids": sorted(active_ids(s.active)), "robot": s.pose,
            "path": getattr(rec, "last_path", None),
            "map": None if grid is None else {"origin": list(grid.origin), "resolution": grid.resolution,
                                              "width": int(grid.data.shape[1]), "height": int(grid.data.shape[0])},
            "camera": getattr(rec, "last_jpeg", None) is not None,
            "output": self.out.take(), "errors": self.err.take(),
        }

    def command(self, text: str) -> dict[str, Any]:
        with self.lock:
            self.out.take(), self.err.take()
            if text.strip().startswith(":") and text.strip().split()[0] in (":quit", ":q", ":exit", ":wait", ":arena"):
                return {"output": [], "errors": [f"{text.strip().split()[0]} is a REPL-only command here"]}
            self.session.handle(text)
            return {"output": self.out.take(), "errors": self.err.take()}

    def control(self, op: str) -> dict[str, Any]:
        if op not in ("pause", "resume", "cancel", "clear"):
            return {"output": [], "errors": [f"unknown control {op!r}: pause, resume, cancel or clear"]}
        return self.command(f":{op}")

    # -- pictures -----------------------------------------------------------------------------
    def graph(self, kind: str) -> dict[str, Any]:
        """The task machine's diagram as `homebot graph --format dot` draws it, as SVG (graphviz),
        or the same graph as nested HTML lists when ``dot`` is not installed."""
        if kind in self._graphs:
            return self._graphs[kind]
        from engine.dsl.graph import build_graph, to_dot
        from engine.dsl.validate import validate

        path = self.session.tasks_dir / f"{kind}.yaml"
        if not path.is_file():
            return {"html": f"<p>no machine file for {kind}</p>"}
        (mf,) = validate(str(path))
        graph = build_graph(mf)
        out: dict[str, Any] = {}
        dot = shutil.which("dot")
        if dot:
            svg = subprocess.run([dot, "-Tsvg"], input=to_dot(graph).encode(), capture_output=True, check=False).stdout
            if svg:
                text = svg.decode("utf-8", "replace")
                out = {"svg": text[text.find("<svg"):]}
        if not out:
            out = {"html": _html_graph(graph.root)}
        self._graphs[kind] = out
        return out

    def camera_jpeg(self) -> bytes | None:
        """The recording's latest /camera/color frame (already JPEG, as the recorder logged it)."""
        return getattr(self.session.rec, "last_jpeg", None)

    def map_png(self) -> bytes | None:
        grid = getattr(self.session.rec, "map_grid", None)
        if grid is None:
            return None
        if self._map_png is None:
            import cv2
            import numpy as np

            d = grid.data
            img = np.full(d.shape, 205, np.uint8)  # unknown: grey, as map_server writes it
            img[d == 0] = 254
            img[d >= int(round(grid.occupied_thresh * 100))] = 0
            ok, png = cv2.imencode(".png", img[::-1])  # row 0 is the map's bottom edge
            self._map_png = png.tobytes() if ok else None
        return self._map_png


def active_ids(paths: list[str]) -> set[str]:
    """Graph ids (``a__b``) of every state on the active paths of a task queue, from the task's
    machine down (``<queue>/<task id>/<kind>/<state>/...`` -> ``state``, ``state__child``...)."""
    ids: set[str] = set()
    for p in paths:
        parts = p.split("/")[3:]
        for i in range(1, len(parts) + 1):
            ids.add("__".join(parts[:i]))
    return ids


def _html_graph(c: Any) -> str:
    import html

    items = "".join(f'<li class="node" data-id="{html.escape(n.id)}">{html.escape(n.label)}</li>'
                    for n in c.nodes if n.kind != "entry")
    subs = "".join(f'<li class="cluster" data-id="{html.escape(s.id)}"><b>{html.escape(s.label)}</b>{_html_graph(s)}</li>'
                   for s in c.clusters)
    return f"<ul>{items}{subs}</ul>"


def make_handler(app: App) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        server_version = "homebot-serve"

        def log_message(self, fmt: str, *args: Any) -> None:  # quiet: the terminal is the user's
            return None

        def _send(self, body: bytes, ctype: str, status: int = 200) -> None:
            self.send_response(status)
            self.send_header("Content-Type", ctype)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)

        def _json(self, value: Any, status: int = 200) -> None:
            self._send(json.dumps(value).encode(), "application/json", status)

        def do_GET(self) -> None:
            route, _, query = self.path.partition("?")
            if route in STATIC:
                name, ctype = STATIC[route]
                self._send(resources.files("engine.webview").joinpath("static", name).read_bytes(), ctype)
            elif route == "/api/state":
                self._json(app.state())
            elif route == "/api/graph":
                kind = dict(p.split("=", 1) for p in query.split("&") if "=" in p).get("kind", "")
                try:
                    self._json(app.graph(kind))
                except Exception as exc:  # noqa: BLE001 - an invalid machine file: say so on the page
                    self._json({"html": f"<p>cannot draw {kind}: {exc}</p>"})
            elif route in ("/api/camera.jpg", "/api/map.png"):
                body = app.camera_jpeg() if route == "/api/camera.jpg" else app.map_png()
                if body is None:
                    self._send(b"", "text/plain", HTTPStatus.NO_CONTENT)
                else:
                    self._send(body, "image/jpeg" if route.endswith("jpg") else "image/png")
            else:
                self._send(b"not found", "text/plain", HTTPStatus.NOT_FOUND)

        def do_POST(self) -> None:
            if self.headers.get("Content-Type", "").split(";")[0].strip() != "application/json":
                self._send(b"JSON only", "text/plain", HTTPStatus.UNSUPPORTED_MEDIA_TYPE)
                return
            try:
                body = json.loads(self.rfile.read(int(self.headers.get("Content-Length", "0") or 0)) or b"{}")
            except (ValueError, json.JSONDecodeError):
                self._json({"errors": ["the request is not JSON"]}, HTTPStatus.BAD_REQUEST)
                return
            if self.path == "/api/command":
                text = str(body.get("text", ""))
                if "\n" in text or len(text) > 1000:
                    self._json({"output": [], "errors": ["one line of at most 1000 characters, please"]})
                    return
                self._json(app.command(text))
            elif self.path == "/api/control":
                self._json(app.control(str(body.get("op", ""))))
            else:
                self._send(b"not found", "text/plain", HTTPStatus.NOT_FOUND)

    return Handler


def make_server(session: WebSession, out: Lines, err: Lines, host: str = "127.0.0.1", port: int = 8000) -> Any:
    """A ThreadingHTTPServer on ``host:port`` (0: any free port) serving the page of ``session``."""
    app = App(session, out, err)
    server = ThreadingHTTPServer((host, port), make_handler(app))
    server.daemon_threads = True
    server.app = app  # type: ignore[attr-defined]
    return server


__all__ = ["App", "Lines", "Path", "WebSession", "active_ids", "make_server"]
