"""MovingAI 2D grid benchmark files (Sturtevant, IEEE TCIAIG 2012): ``.map`` and ``.scen``.

The benchmark is how grid planners are compared in the field, so the exact planner is tested and
timed on it. Cells follow the files: ``x`` is the column, ``y`` the row, ``(0, 0)`` top left.
Passable terrain is ``.``, ``G`` and ``S``; everything else (``@``, ``O``, ``T``, ``W``) is
blocked (``W`` is only enterable from water; none of the bundled maps has any).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from engine.errors import SourceErrors, SourceProblem

PASSABLE = b".GS"


@dataclass(frozen=True, slots=True)
class Scenario:
    """One benchmark query: start and goal as (x, y) cells and the optimal octile length."""

    id: int
    bucket: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float


def _problem(path: Path, line: int, column: int, message: str, hint: str) -> SourceErrors:
    return SourceErrors([SourceProblem(str(path), line, column, message, hint, "movingai-format")])


def load_map(path: str | Path) -> np.ndarray:
    """Read a ``.map`` file into ``free[row, col]`` (bool)."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise _problem(path, 1, 1, f"cannot read map: {exc.strerror}", "give the path of a MovingAI .map file") from exc
    lines = raw.splitlines()
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip() != b"map":
        parts = lines[i].decode("ascii", "replace").split()
        if len(parts) == 2:
            header[parts[0]] = parts[1]
        i += 1
    if header.get("type") != "octile":
        raise _problem(path, 1, 1, f"expected 'type octile', found {header.get('type')!r}",
                       "a MovingAI map starts with: type octile / height H / width W / map")
    try:
        h, w = int(header["height"]), int(header["width"])
    except (KeyError, ValueError) as exc:
        raise _problem(path, 2, 1, "missing or bad 'height'/'width' header", "write e.g. 'height 512'") from exc
    rows = lines[i + 1 : i + 1 + h]
    for k, row in enumerate(rows):
        if len(row) < w:
            raise _problem(path, i + 2 + k, len(row) + 1, f"row has {len(row)} cells, the header says width {w}",
                           "every grid row needs exactly 'width' characters")
    if len(rows) != h:
        raise _problem(path, i + 2 + len(rows), 1, f"{len(rows)} grid rows, the header says height {h}",
                       "the grid needs exactly 'height' rows")
    grid = np.frombuffer(b"".join(r[:w] for r in rows), dtype=np.uint8).reshape(h, w)
    return np.isin(grid, np.frombuffer(PASSABLE, dtype=np.uint8))


def load_scen(path: str | Path) -> list[Scenario]:
    """Read a ``.scen`` file (``version 1``, nine tab-separated fields a line)."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="ascii", errors="replace").splitlines()
    except OSError as exc:
        raise _problem(path, 1, 1, f"cannot read scenarios: {exc.strerror}",
                       "give the path of a MovingAI .map.scen file") from exc
    if not lines or not lines[0].startswith("version"):
        raise _problem(path, 1, 1, "missing 'version' header", "a .scen file starts with 'version 1'")
    out: list[Scenario] = []
    for n, line in enumerate(lines[1:], start=2):
        p = line.split("\t") if "\t" in line else line.split()
        if not line.strip():
            continue
        if len(p) < 9:
            raise _problem(path, n, 1, f"expected 9 fields, found {len(p)}",
                           "bucket map width height start-x start-y goal-x goal-y optimal")
        try:
            out.append(Scenario(len(out), int(p[0]), (int(p[4]), int(p[5])), (int(p[6]), int(p[7])), float(p[8])))
        except ValueError as exc:
            raise _problem(path, n, 1, f"bad number: {exc}", "fields 1, 3-8 are integers, field 9 a number") from exc
    return out


def spread(scenarios: list[Scenario], k: int) -> list[Scenario]:
    """``k`` scenarios evenly spread over the file (all buckets): the peers' "spread50" pick."""
    if k >= len(scenarios):
        return list(scenarios)
    idx = np.linspace(0, len(scenarios) - 1, k).round().astype(int)
    return [scenarios[i] for i in idx]
