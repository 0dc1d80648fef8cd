"""YAML loading that remembers where every value came from, so errors point at ``file:line:column``.

PyYAML's composer keeps a start mark on every node; we walk the node tree once and record the
mark of each mapping key / sequence item under its path (``("furniture", 3, "pose")``). A pydantic
``ValidationError`` carries the same path in ``loc``, so each problem maps straight to the line
the user wrote. Pure Python: no pybullet here (the arena loader imports this package).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from engine.errors import SourceErrors, SourceProblem

Path_ = tuple[Any, ...]


class Located:
    """A parsed YAML document plus the 1-based (line, column) of every path in it."""

    def __init__(self, file: str, data: Any, marks: dict[Path_, tuple[int, int]]) -> None:
        self.file = file
        self.data = data
        self.marks = marks

    def where(self, path: Path_) -> tuple[int, int]:
        """The mark of ``path`` or of its longest known prefix (a missing key points at its parent)."""
        path = tuple(path)
        while path:
            if path in self.marks:
                return self.marks[path]
            path = path[:-1]
        return self.marks.get((), (1, 1))

    def problem(self, path: Path_, message: str, hint: str | None = None, reference: str = "invalid-world") -> SourceProblem:
        line, col = self.where(path)
        return SourceProblem(self.file, line, col, message, hint, reference)


def _marks(node: yaml.Node, path: Path_, marks: dict[Path_, tuple[int, int]], ctor: yaml.SafeLoader) -> None:
    """Record the start mark of ``node`` and, recursively, of every child under its path."""
    marks.setdefault(path, (node.start_mark.line + 1, node.start_mark.column + 1))
    if isinstance(node, yaml.MappingNode):
        for key_node, value_node in node.value:
            key = ctor.construct_object(key_node, deep=True)
            key = key if isinstance(key, (str, int, float, bool)) or key is None else str(key)
            # the value's own mark is the precise place for a "bad value" problem
            marks[path + (key,)] = (value_node.start_mark.line + 1, value_node.start_mark.column + 1)
            _marks(value_node, path + (key,), marks, ctor)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _marks(item, path + (i,), marks, ctor)


def load_located(path: str | Path) -> Located:
    """Parse ``path``; a YAML syntax error becomes one located :class:`SourceErrors`."""
    path = Path(path)
    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SourceErrors([SourceProblem(file, 1, 1, f"cannot read world file: {exc.strerror}",
                                          "check the path; `homebot world list` shows the built-in worlds",
                                          "unreadable-world")]) from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        raise SourceErrors([SourceProblem(file, line, col, f"YAML syntax error: {exc.problem}",
                                          "check indentation and brackets near this position", "yaml-syntax")]) from None
    marks: dict[Path_, tuple[int, int]] = {}
    if node is None:
        return Located(file, {}, {(): (1, 1)})
    ctor = yaml.SafeLoader("")
    data = ctor.construct_document(node)
    _marks(node, (), marks, yaml.SafeLoader(""))
    return Located(file, data, marks)


def pydantic_problems(doc: Located, exc: ValidationError, prefix: Path_ = ()) -> list[SourceProblem]:
    """One located problem per pydantic error; union-branch noise is dropped."""
    problems: list[SourceProblem] = []
    seen: set[tuple[Path_, str]] = set()
    for err in exc.errors(include_url=False):
        loc = tuple(part for part in err["loc"] if not (isinstance(part, str) and ("[" in part or part.startswith("function-"))))
        path = prefix + loc
        msg = err["msg"]
        hint = "the world file format is documented in sim/worlds/schema.py"
        if err["type"] == "literal_error" and isinstance(err.get("input"), str):
            import re

            from engine.registry import did_you_mean

            choices = re.findall(r"'([^']*)'", str((err.get("ctx") or {}).get("expected", "")))
            msg = f"{loc[-1]}: {err['input']!r} is not one of {', '.join(choices)}"
            near = did_you_mean(err["input"], choices)
            if near:
                hint = f"did you mean {near[0]!r}?"
        elif err["type"] == "extra_forbidden":
            msg = f"unknown key {loc[-1]!r}"
        elif err["type"] == "missing":
            msg = f"missing key {loc[-1]!r}"
        elif loc:  # the line and column say where; the key says what
            key = next((str(p) for p in reversed(loc) if not isinstance(p, int)), str(loc[-1]))
            msg = f"{key}: {msg}"
        if (path, msg) in seen:
            continue
        seen.add((path, msg))
        problems.append(doc.problem(path, msg, hint))
    return problems
