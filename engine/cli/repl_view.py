"""What the REPL shows of a running queue: the last thing perception saw, and a rich live panel.

:class:`PerceptionWatch` is the text stream of a :class:`engine.trace.Tracer` the REPL's runner
writes to: of every tick's trace lines it keeps only the blackboard writes of perception's ports
(a detected object, the people seen, a count, a description) and remembers the last one, in words
("person: man, standing, waving, red t shirt at (4.2, 6.1)"). Only lines naming one of those keys
are parsed, so the watch costs a substring test per tick. The engine knows no skill: the values are
the JSON the tracer wrote, read by their field names.

:func:`panel` renders the queue (running, pending, finished), the active state paths and the
last perception as one rich renderable, for ``:watch`` and the interactive ``:wait``.
"""

from __future__ import annotations

import json
import threading
from typing import Any

KEYS = ("perception.person", "perception.people", "perception.count", "perception.description",
        "object", "objects", "count", "them", "people", "it")
_NEEDLES = tuple(f'"key":"{k}"' for k in KEYS) + tuple(f'"key": "{k}"' for k in KEYS)


def _xy(v: Any) -> str:
    if isinstance(v, (list, tuple)) and len(v) >= 2 and all(isinstance(c, (int, float)) for c in v[:3]):
        return "(" + ", ".join(f"{float(c):.2f}" for c in v[:3]) + ")"
    return ""


def describe_value(value: Any) -> str:
    """A perception value (the tracer's JSON of an object pose, a person, a list, a number) in words."""
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return f"{value:g}"
    if isinstance(value, str):
        return value
    if isinstance(value, list):
        if not value:
            return "none"
        head = "; ".join(describe_value(v) for v in value[:3])
        return f"{len(value)}: {head}" + (" ..." if len(value) > 3 else "")
    if isinstance(value, dict):
        if "label" in value:  # an object pose
            return f"{value.get('label')} at {_xy(value.get('position'))}".strip()
        if "gesture" in value or "pose" in value and "signature" in value:  # a person
            who = {"male": "man", "female": "woman"}.get(str(value.get("gender")), "person")
            bits = [who + (f" {value['name']}" if value.get("name") else ""), str(value.get("pose") or "")]
            if value.get("gesture") not in (None, "none"):
                bits.append(str(value["gesture"]).replace("_", " "))
            looks = " ".join(str(x) for x in (value.get("shirt_colour"), value.get("clothing")) if x)
            if looks:
                bits.append(looks)
            return ", ".join(b for b in bits if b) + f" at {_xy(value.get('position'))}"
    return str(value)[:80]


class PerceptionWatch:
    """A text stream for a Tracer that remembers the last perception output written."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.last: tuple[float, str, str] | None = None  # (t, key, words)

    def write(self, text: str) -> int:
        if any(n in text for n in _NEEDLES):
            for line in text.splitlines():
                if '"bb"' not in line or not any(n in line for n in _NEEDLES):
                    continue
                try:
                    ev = json.loads(line)
                except ValueError:
                    continue
                if ev.get("event") != "bb" or ev.get("key") not in KEYS or ev.get("value") in (None, [], ""):
                    continue  # a port's default written on entry is not something seen
                with self._lock:
                    self.last = (float(ev.get("t", 0.0)), str(ev["key"]), describe_value(ev["value"]))
        return len(text)

    def flush(self) -> None:
        return None

    def line(self) -> str:
        """'t=12.3s perception.person: man, standing, waving at (4.20, 6.10, 1.00)', or 'nothing yet'."""
        with self._lock:
            last = self.last
        return "nothing yet" if last is None else f"t={last[0]:.1f}s {last[1]}: {last[2]}"


def panel(snapshot: Any, active: list[str], perception: str, t: float | None = None) -> Any:
    """The queue, the active states and what perception last saw, as a rich renderable."""
    from rich.console import Group
    from rich.panel import Panel
    from rich.text import Text

    parts: list[Any] = []
    if t is not None:
        parts.append(Text(f"t = {t:.1f} s", style="bold"))
    parts.append(Text("active:     ", style="cyan") + Text("\n            ".join(active) or "-"))
    parts.append(Text("perception: ", style="cyan") + Text(perception))
    parts.append(Text("queue:", style="cyan"))
    for line in queue_lines(snapshot):
        parts.append(Text("  " + line))
    return Panel(Group(*parts), title="homebot repl", expand=False)


def queue_lines(snap: Any) -> list[str]:
    """Finished, running and pending tasks, one a line (what ``:tasks`` prints)."""
    out = []
    for rec in snap.records:
        out.append(f"done     {rec.task.brief()}  -> {rec.outcome}" + (f" ({rec.note})" if rec.note else ""))
    if snap.current is not None:
        out.append(f"running  {snap.current.brief()}" + (f"  [{snap.current_path}]" if snap.current_path else ""))
    for task in snap.pending:
        out.append(f"pending  {task.brief()}")
    return out or ["(empty)"]
