"""Pure geometry of the world files: walls with doorway gaps, seeded placements that never overlap."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.worlds.layout import footprint, walls
from sim.worlds.loader import load_world


def _inside_a_wall(ws, x: float, y: float) -> bool:
    return any(w.z0 == 0 and w.rect[0] - 1e-9 <= x <= w.rect[2] + 1e-9 and w.rect[1] - 1e-9 <= y <= w.rect[3] + 1e-9 for w in ws)


def test_doorways_are_gaps_and_room_edges_are_walls() -> None:
    w = load_world("apartment")
    ws = walls(w.geometry.floorplan)
    for d in w.geometry.floorplan.doorways:
        assert not _inside_a_wall(ws, *d.center), d.name
        # the gap is as wide as the doorway: 5 cm inside each end is free, 5 cm beyond is wall
        horizontal = any(abs(d.center[1] - r.min[1]) < 1e-6 or abs(d.center[1] - r.max[1]) < 1e-6 for r in w.geometry.floorplan.rooms.values())
        for s, free in ((d.width / 2 - 0.05, True), (d.width / 2 + 0.05, False)):
            for sign in (-1, 1):
                p = (d.center[0] + sign * s, d.center[1]) if horizontal else (d.center[0], d.center[1] + sign * s)
                assert _inside_a_wall(ws, *p) != free, (d.name, p)
    for r in w.geometry.floorplan.rooms.values():  # every room corner is closed
        for corner in ((r.min[0], r.min[1]), (r.max[0], r.max[1])):
            assert _inside_a_wall(ws, *corner)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 100_000))
def test_placements_for_any_seed_stay_on_their_surface_and_apart(seed: int) -> None:
    w = load_world("apartment", seed=seed)
    by_surface: dict[tuple[str, str], list] = {}
    for o in w.objects:
        surf = w.pieces[o.on].surfaces[o.surface]
        c, s = math.cos(-surf.yaw), math.sin(-surf.yaw)
        dx, dy = o.x - surf.center[0], o.y - surf.center[1]
        lx, ly = c * dx - s * dy, s * dx + c * dy
        rel = o.yaw - surf.yaw
        hx = abs(math.cos(rel)) * o.model.size[0] / 2 + abs(math.sin(rel)) * o.model.size[1] / 2
        hy = abs(math.sin(rel)) * o.model.size[0] / 2 + abs(math.cos(rel)) * o.model.size[1] / 2
        assert abs(lx) + hx <= surf.half[0] + 1e-6 and abs(ly) + hy <= surf.half[1] + 1e-6, o.name
        assert abs(o.z - surf.center[2]) < 0.01
        by_surface.setdefault((o.on, o.surface), []).append((lx, ly, hx, hy, o.name))
    for items in by_surface.values():
        for i, a in enumerate(items):
            for b in items[i + 1:]:
                assert abs(a[0] - b[0]) >= a[2] + b[2] or abs(a[1] - b[1]) >= a[3] + b[3], (a[4], b[4])


def test_furniture_footprints_do_not_overlap() -> None:
    from sim.worlds.layout import polygons_overlap

    w = load_world("apartment")
    prints = [(f.name, footprint(f)) for f in w.geometry.furniture]
    for i, (na, a) in enumerate(prints):
        for nb, b in prints[i + 1:]:
            assert not polygons_overlap(a, b, margin=0.005), (na, nb)
    assert np.isfinite(np.concatenate([p for _, p in prints])).all()
