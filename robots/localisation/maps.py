"""Which map file belongs to a world: the one the robot localises in and, by default, the one the
navigation skills plan on.

In order: the environment variable ``HOMEBOT_MAP``; the map built for exactly this world file,
cached by its content in ``~/.cache/homebot/maps/world-<sha256[:12]>.yaml`` (``homebot map build
--world FILE`` without ``--out``: a copy of the file shares it, an edited or regenerated home gets a new map); the map
built for the world and cached in ``~/.cache/homebot/maps/<world>.yaml`` (``homebot map build
--world <world> --out ...``); the map shipped in ``skills/navigation/maps/<world>.yaml``. Files
are ROS ``map_server`` YAML + PGM.

Map files themselves (:func:`load_map`, :func:`save_map`) live here too, beside the grid, so the
robot's localiser, the simulator's backend and the navigation skills read one format through one
reader (``sim`` never imports ``skills``; ``skills.navigation.mapio`` re-exports these).

The YAML keys are those of ``map_server``/Nav2's ``map_io``: ``image`` (relative to the YAML),
``resolution`` (m/cell), ``origin`` ``[x, y, yaw]``, ``occupied_thresh``, ``free_thresh``,
``negate`` and ``mode`` (``trinary``, ``scale`` or ``raw``). Loading follows ``map_io``: with
``negate: 0`` a pixel ``p`` has occupancy ``(255 - p) / 255``; above ``occupied_thresh`` is
occupied, below ``free_thresh`` free, anything between unknown. Saving follows ``map_saver``'s
trinary output: free 254, occupied 0, unknown 205. Image row 0 is the top of the map, grid row 0
the bottom, so the image is flipped both ways.

Every problem in a YAML file is reported as ``file:line:column: message`` with a hint.
"""

from __future__ import annotations

import os
from pathlib import Path

import cv2
import numpy as np

from engine.errors import SourceErrors, SourceProblem
from engine.located import FileFormat, load_file
from robots.localisation.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid

SHIPPED_MAPS = Path(__file__).resolve().parents[2] / "skills" / "navigation" / "maps"
"""Maps built with ``homebot map build --world <name> --seed 0`` and shipped for the default world."""


def world_map_path(world_path: str | Path | None) -> Path | None:
    """The map file of the world at ``world_path`` (it may not exist: the cache path then)."""
    env = os.environ.get("HOMEBOT_MAP")
    if env:
        return Path(env)
    if world_path is None:
        return None
    stem = Path(world_path).stem
    by_content = content_map_path(world_path)
    if by_content is not None and by_content.is_file():
        return by_content
    cached = Path.home() / ".cache" / "homebot" / "maps" / f"{stem}.yaml"
    if cached.is_file():
        return cached
    shipped = SHIPPED_MAPS / f"{stem}.yaml"
    return shipped if shipped.is_file() else cached


def content_map_path(world_path: str | Path) -> Path | None:
    """``~/.cache/homebot/maps/world-<sha256 of the world file[:12]>.yaml`` (None: no such file)."""
    import hashlib

    p = Path(world_path)
    if not p.is_file():
        return None
    digest = hashlib.sha256(p.read_bytes()).hexdigest()[:12]
    return Path.home() / ".cache" / "homebot" / "maps" / f"world-{digest}.yaml"


MODES = ("trinary", "scale", "raw")


def save_map(grid: OccupancyGrid, yaml_path: str | Path, image: str | None = None) -> Path:
    """Write ``grid`` as ``yaml_path`` plus a trinary PGM beside it; returns the YAML path."""
    yaml_path = Path(yaml_path)
    image = image or yaml_path.with_suffix(".pgm").name
    img = np.full(grid.shape, 205, dtype=np.uint8)
    img[grid.data == FREE] = 254
    img[grid.data >= int(round(grid.occupied_thresh * 100))] = 0
    yaml_path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(yaml_path.parent / image), np.flipud(img)):
        raise OSError(f"cannot write {yaml_path.parent / image}")
    ox, oy, yaw = grid.origin
    text = (
        f"image: {image}\n"
        f"mode: trinary\n"
        f"resolution: {grid.resolution:g}\n"
        f"origin: [{ox:g}, {oy:g}, {yaw:g}]\n"
        f"negate: 0\n"
        f"occupied_thresh: {grid.occupied_thresh:g}\n"
        f"free_thresh: {grid.free_thresh:g}\n"
    )
    yaml_path.write_text(text)
    return yaml_path


MAP = FileFormat(
    "map file",
    empty_hint="a map file has image, resolution and origin (as written by `homebot map build` or ROS map_saver)",
    alias_hint="write the value out; map files are read without anchors and aliases",
    reference="map-yaml",
)
"""The map_server YAML format of the one located reader (:mod:`engine.located`)."""

_KEYS_HINT = "keys: image, resolution, origin, occupied_thresh, free_thresh, negate, mode"


def load_map(yaml_path: str | Path) -> OccupancyGrid:
    """Read a ``map_server`` YAML (and its image) into an :class:`OccupancyGrid`."""
    path = Path(yaml_path)
    doc = load_file(path, MAP, not_found_hint="give the .yaml of a map saved by `homebot map build` or ROS map_saver")
    if not isinstance(doc.data, dict):
        raise SourceErrors([doc.problem((), "a map file is a mapping of keys", _KEYS_HINT)])
    data = doc.data

    def _problem(key: str | None, message: str, hint: str, *, at_key: bool = False) -> SourceProblem:
        return doc.problem((key,) if key is not None else (), message, hint, key=at_key)

    problems: list[SourceProblem] = []
    known = {"image", "resolution", "origin", "occupied_thresh", "free_thresh", "negate", "mode"}
    for key in data:
        if key not in known:
            problems.append(_problem(key, f"unknown key {key!r}", f"known keys: {', '.join(sorted(known))}", at_key=True))
    for key in ("image", "resolution", "origin"):
        if key not in data:
            problems.append(_problem(None, f"missing required key {key!r}", "map_server needs image, resolution and origin"))

    def number(key: str, default: float, lo: float, hi: float) -> float:
        value = data.get(key, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= value <= hi:
            problems.append(_problem(key, f"{key} must be a number in [{lo:g}, {hi:g}], got {value!r}",
                                     f"e.g. {key}: {default}"))
            return default
        return float(value)

    res = number("resolution", 0.05, 1e-6, 1e6) if "resolution" in data else 0.05
    if "resolution" in data and data["resolution"] == 0:
        problems.append(_problem("resolution", "resolution must be > 0", "e.g. resolution: 0.05"))
    occ = number("occupied_thresh", 0.65, 0.0, 1.0)
    fre = number("free_thresh", 0.196, 0.0, 1.0)
    negate = data.get("negate", 0)
    if negate not in (0, 1, True, False):
        problems.append(_problem("negate", f"negate must be 0 or 1, got {negate!r}", "negate: 0"))
    mode = data.get("mode", "trinary")
    if mode not in MODES:
        problems.append(_problem("mode", f"unknown mode {mode!r}", f"one of {', '.join(MODES)}"))
    origin = data.get("origin", [0, 0, 0])
    if "origin" in data and not (isinstance(origin, list) and len(origin) == 3
                                 and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in origin)):
        problems.append(_problem("origin", f"origin must be [x, y, yaw], got {origin!r}", "origin: [-5.0, -5.0, 0.0]"))
        origin = [0, 0, 0]
    image = data.get("image")
    img = None
    if image is not None:
        ipath = (path.parent / str(image)) if not Path(str(image)).is_absolute() else Path(str(image))
        img = cv2.imread(str(ipath), cv2.IMREAD_GRAYSCALE) if ipath.is_file() else None
        if img is None:
            problems.append(_problem("image", f"cannot read image {str(image)!r}",
                                     "the image path is relative to the YAML file; PGM and PNG are supported"))
    if fre >= occ:
        problems.append(_problem("free_thresh", f"free_thresh {fre:g} must be below occupied_thresh {occ:g}",
                                 "the defaults are free_thresh: 0.196, occupied_thresh: 0.65"))
    if problems:
        raise SourceErrors(problems)
    assert img is not None
    img = np.flipud(img).astype(np.float64)
    if mode == "raw":
        grid = np.clip(img, -1, 100).astype(np.int8)
        grid[img > 100] = UNKNOWN
    else:
        p = img / 255.0 if negate else (255.0 - img) / 255.0
        grid = np.full(img.shape, UNKNOWN, dtype=np.int8)
        grid[p > occ] = OCCUPIED
        grid[p < fre] = FREE
        if mode == "scale":
            mid = (p >= fre) & (p <= occ)
            grid[mid] = np.round(99 * (p[mid] - fre) / (occ - fre)).astype(np.int8)
    return OccupancyGrid(grid, res, tuple(origin), occ, fre, meta={"yaml": str(path), "image": str(image)})


def localisation_map_path(map_yaml: str | Path) -> Path:
    """``<map>.loc.yaml`` beside a map: the fine map of measured surfaces the localiser uses."""
    p = Path(map_yaml)
    return p.with_name(p.stem + ".loc.yaml")


def save_localisation_map(grid: OccupancyGrid, map_yaml: str | Path) -> Path:
    """Write the localisation map beside ``map_yaml`` (map_server YAML + PNG: a fine grid)."""
    loc = localisation_map_path(map_yaml)
    return save_map(grid, loc, image=loc.with_suffix(".png").name)


def load_localisation_map(map_yaml: str | Path) -> OccupancyGrid:
    """The map the robot localises in: ``<map>.loc.yaml`` when ``homebot map build`` wrote one
    (the surfaces where the laser measured them, on a fine grid: a 5 cm grid's cell centres are
    up to 2.5 cm off every surface, and a room whose walls all sit near cell boundaries biases
    the pose by that much), else the map itself. The navigation skills plan on the map itself;
    a separate, finer localisation map is what ROS setups that run amcl on their own map do."""
    loc = localisation_map_path(map_yaml)
    return load_map(loc) if loc.is_file() else load_map(map_yaml)
