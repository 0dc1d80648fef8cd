"""Graph export: golden Mermaid/DOT of nested missions, and structural checks on every mission."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from engine.dsl.graph import build_graph, render
from engine.dsl.validate import validate

ROOT = Path(__file__).resolve().parents[2]
MISSIONS = sorted((ROOT / "missions" / "golden").glob("g*.yaml")) + [ROOT / "missions" / "demo.yaml"]


@pytest.mark.parametrize("stem", ["g05_parallel_body_parts", "g11_nested_three_levels", "g13_queue_abort"])
@pytest.mark.parametrize("fmt", ["mermaid", "dot"])
def test_graph_golden(stem: str, fmt: str, golden) -> None:
    (mf,) = validate(ROOT / "missions" / "golden" / f"{stem}.yaml")
    golden(f"engine/graph_{stem}.{fmt}.json", render(mf, fmt).splitlines())


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.stem)
def test_every_state_is_drawn_and_every_edge_joins_drawn_nodes(path: Path) -> None:
    (mf,) = validate(path)
    graph = build_graph(mf)
    ids: set[str] = set()

    def collect(c) -> None:
        ids.update(n.id for n in c.nodes)
        ids.update([c.id])
        for sub in c.clusters:
            collect(sub)

    collect(graph.root)
    for e in graph.edges:
        assert e.src in ids and e.dst in ids, e
    mermaid = render(mf, "mermaid")
    assert mermaid.count("{") == mermaid.count("}")
    if not mf.is_queue:
        for name in mf.mission.states:
            assert re.search(rf"\bas {re.escape(name)}\b", mermaid), name


def test_nested_levels_are_nested_blocks_in_mermaid() -> None:
    (mf,) = validate(ROOT / "missions/golden/g11_nested_three_levels.yaml")
    depth = best = 0
    for line in render(mf, "mermaid").splitlines():
        depth += line.count("{") - line.count("}")
        best = max(best, depth)
    assert best == 3  # tidy { fetch { grasp_it { ... } } }


@pytest.mark.skipif(shutil.which("dot") is None, reason="graphviz is not installed")
@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.stem)
def test_dot_output_is_accepted_by_graphviz(path: Path) -> None:
    (mf,) = validate(path)
    done = subprocess.run(["dot", "-Tsvg"], input=render(mf, "dot"), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_trace_overlay_colours_what_the_run_entered(tmp_path: Path) -> None:
    from engine.cli import main
    from engine.trace import read_trace

    trace = tmp_path / "t.jsonl"
    assert main(["run", str(ROOT / "missions/golden/g07_retry.yaml"), "--backend", "dry", "--trace", str(trace)]) == 0
    (mf,) = validate(ROOT / "missions/golden/g07_retry.yaml")
    mermaid = render(mf, "mermaid", read_trace(trace))
    assert "  class open_door,open_door__pull bad" in mermaid  # ran out of attempts
    assert "  class give_up,grasp,grasp__status_queue ok" in mermaid
    dot = render(mf, "dot", read_trace(trace))
    assert 'give_up [shape=box, style="rounded,filled", fillcolor="#c8f0c8"' in dot
