"""Skills and the robot layer see the world only through the HAL: no module under ``skills/`` or
``robots/`` imports the physics client or the simulator, or touches ``.oracle`` (an AST scan, so
a string or a comment that mentions them does not count, and an aliased import does)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FORBIDDEN_MODULES = ("pybullet", "pybullet_utils", "pybullet_data", "sim")


def _modules() -> list[Path]:
    return sorted(p for pkg in ("skills", "robots") for p in (ROOT / pkg).rglob("*.py"))


def _violations(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    out = []
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "__import__" \
                and node.args and isinstance(node.args[0], ast.Constant):
            names = [str(node.args[0].value)]
        for n in names:
            if n.split(".")[0] in FORBIDDEN_MODULES:
                out.append(f"{path.relative_to(ROOT)}:{node.lineno}: imports {n}")
        if isinstance(node, ast.Attribute) and node.attr == "oracle":
            out.append(f"{path.relative_to(ROOT)}:{node.lineno}: touches .oracle")
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "getattr" \
                and len(node.args) >= 2 and isinstance(node.args[1], ast.Constant) and node.args[1].value == "oracle":
            out.append(f"{path.relative_to(ROOT)}:{node.lineno}: getattr(..., 'oracle')")
    return out


def test_the_scan_sees_what_it_should(tmp_path):
    """The scanner itself: each forbidden form is caught, harmless mentions are not."""
    bad = tmp_path / "bad.py"
    bad.write_text("import pybullet as p\nfrom sim.backend import SimBackend\nimport sim.world\n"
                   "x = backend.oracle.robot_pose()\ny = getattr(b, 'oracle')\nz = __import__('pybullet')\n")
    ok = tmp_path / "ok.py"
    ok.write_text("'''the oracle and pybullet are named here only'''\n# import sim\nfrom simple import x\n")
    global ROOT
    old, ROOT = ROOT, tmp_path
    try:
        assert len(_violations(bad)) == 6
        assert _violations(ok) == []
    finally:
        ROOT = old


@pytest.mark.parametrize("package", ["skills", "robots"])
def test_no_pybullet_sim_or_oracle(package):
    found = [v for p in _modules() if p.relative_to(ROOT).parts[0] == package for v in _violations(p)]
    assert found == [], "\n".join(found)


def test_the_sim_backend_reads_maps_without_the_skills():
    """``sim`` implements the HAL below the skills (DESIGN.md): its backend reads the robot's map
    through ``robots.localisation.maps``, not ``skills.navigation.mapio`` (which re-exports it)."""
    tree = ast.parse((ROOT / "sim" / "backend.py").read_text(encoding="utf-8"))
    found = [f"sim/backend.py:{n.lineno}: imports {n.module}" for n in ast.walk(tree)
             if isinstance(n, ast.ImportFrom) and n.module and n.module.startswith("skills.navigation")]
    assert found == [], "\n".join(found)
    from robots.localisation import maps
    from skills.navigation import mapio

    assert mapio.load_map is maps.load_map and mapio.save_map is maps.save_map
