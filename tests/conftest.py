"""Shared test options and fixtures.

``--update-goldens`` rewrites the golden files under ``tests/golden/`` instead of comparing;
a normal run compares. ``shared_dir`` is ``../shared`` beside the checkout, and tests that need
its benchmark data skip when it is absent (the project must pass without it).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = Path(__file__).resolve().parent / "golden"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--update-goldens", action="store_true", help="rewrite golden files instead of comparing")


@pytest.fixture
def update_goldens(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-goldens"))


def _shared() -> Path | None:
    for cand in (ROOT.parent / "shared", ROOT.parent.parent / "shared"):
        if (cand / "DESIGN.md").exists():
            return cand
    return None


@pytest.fixture
def shared_dir() -> Path:
    path = _shared()
    if path is None:
        pytest.skip("../shared is absent")
    return path


@pytest.fixture
def golden(update_goldens: bool):
    """``golden(relpath, data)``: compare ``data`` (JSON-able) with ``tests/golden/relpath``.

    With ``--update-goldens`` the file is rewritten. JSON Lines when ``data`` is a list and the
    name ends in ``.jsonl``; pretty JSON otherwise.
    """

    def check(relpath: str, data) -> None:
        path = GOLDEN / relpath
        if relpath.endswith(".jsonl"):
            text = "".join(json.dumps(row, sort_keys=True) + "\n" for row in data)
        else:
            text = json.dumps(data, indent=2, sort_keys=True) + "\n"
        if update_goldens or not path.exists():
            if not update_goldens:
                pytest.fail(f"golden file {path} is missing; run pytest --update-goldens to create it")
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
            return
        assert text == path.read_text(), f"differs from golden {path} (rerun with --update-goldens if intended)"

    return check
