"""URDF text for link trees of primitives (furniture, doors, objects, people).

PyBullet's ``createMultiBody`` takes no joint limits, so articulated pieces are written as URDF
(limits, damping, per-visual colours, compound collision shapes) and loaded with ``loadURDF``.
Files go to one temporary directory per world; names are stable so two runs load identical files.
"""

from __future__ import annotations

import math
from pathlib import Path
from xml.sax.saxutils import escape

from sim.worlds.layout import LinkSpec, Part, colour


def _origin(xyz: tuple[float, ...], rpy: tuple[float, ...] = (0.0, 0.0, 0.0)) -> str:
    return f'<origin xyz="{xyz[0]:.6g} {xyz[1]:.6g} {xyz[2]:.6g}" rpy="{rpy[0]:.6g} {rpy[1]:.6g} {rpy[2]:.6g}"/>'


def _geometry(p: Part) -> str:
    if p.shape == "box":
        return f'<box size="{2 * p.size[0]:.6g} {2 * p.size[1]:.6g} {2 * p.size[2]:.6g}"/>'
    if p.shape == "cylinder":
        return f'<cylinder radius="{p.size[0]:.6g}" length="{p.size[1]:.6g}"/>'
    if p.shape == "sphere":
        return f'<sphere radius="{p.size[0]:.6g}"/>'
    if p.shape == "capsule":
        return f'<capsule radius="{p.size[0]:.6g}" length="{p.size[1]:.6g}"/>'
    raise ValueError(p.shape)


def _bounds(parts: list[Part]) -> tuple[list[float], list[float]]:
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for p in parts:
        if p.shape == "box":
            ext = p.size[:3]
        elif p.shape in ("cylinder", "capsule"):
            ext = (p.size[0], p.size[0], p.size[1] / 2 + (p.size[0] if p.shape == "capsule" else 0))
        else:
            ext = (p.size[0],) * 3
        for k in range(3):
            lo[k] = min(lo[k], p.pos[k] - ext[k])
            hi[k] = max(hi[k], p.pos[k] + ext[k])
    return lo, hi


def _inertial(link: LinkSpec) -> str:
    if link.mass <= 0 or not link.parts:
        return '<inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>'
    lo, hi = _bounds(link.parts)
    c = [(a + b) / 2 for a, b in zip(lo, hi, strict=True)]
    d = [max(b - a, 1e-3) for a, b in zip(lo, hi, strict=True)]
    m = link.mass
    ixx, iyy, izz = m * (d[1] ** 2 + d[2] ** 2) / 12, m * (d[0] ** 2 + d[2] ** 2) / 12, m * (d[0] ** 2 + d[1] ** 2) / 12
    return (f'<inertial>{_origin(tuple(c))}<mass value="{m:.6g}"/>'
            f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/></inertial>')


def urdf_text(name: str, links: list[LinkSpec], damping: dict[int, float] | None = None) -> str:
    """The URDF of a link tree; ``damping`` maps link index to joint damping."""
    out = [f'<?xml version="1.0"?>\n<robot name="{escape(name)}">']
    for i, link in enumerate(links):
        out.append(f'<link name="l{i}_{escape(link.name)}">')
        out.append(_inertial(link))
        for k, p in enumerate(link.parts):
            rpy = p.rpy if p.rpy is not None else (0.0, 0.0, p.yaw)
            r, g, b = colour(p.colour)
            out.append(f'<visual>{_origin(p.pos, rpy)}<geometry>{_geometry(p)}</geometry>'
                       f'<material name="c{i}_{k}"><color rgba="{r:.4g} {g:.4g} {b:.4g} 1"/></material></visual>')
            out.append(f'<collision>{_origin(p.pos, rpy)}<geometry>{_geometry(p)}</geometry></collision>')
        out.append("</link>")
    for i, link in enumerate(links):
        if i == 0:
            continue
        parent = links[link.parent]
        out.append(f'<joint name="j{i}_{escape(link.name)}" type="{link.joint}">')
        out.append(f'<parent link="l{link.parent}_{escape(parent.name)}"/><child link="l{i}_{escape(link.name)}"/>')
        out.append(_origin(link.origin, link.origin_rpy))
        if link.joint != "fixed":
            ax = link.axis
            out.append(f'<axis xyz="{ax[0]:.6g} {ax[1]:.6g} {ax[2]:.6g}"/>')
            out.append(f'<limit lower="{link.limits[0]:.6g}" upper="{link.limits[1]:.6g}" effort="1000" velocity="10"/>')
            d = (damping or {}).get(i, 0.0)
            out.append(f'<dynamics damping="{d:.6g}" friction="0"/>')
        out.append("</joint>")
    out.append("</robot>\n")
    return "\n".join(out)


def write_urdf(directory: Path, name: str, links: list[LinkSpec], damping: dict[int, float] | None = None) -> Path:
    safe = "".join(ch if ch.isalnum() else "_" for ch in name)
    path = directory / f"{safe}.urdf"
    path.write_text(urdf_text(name, links, damping), encoding="utf-8")
    return path
