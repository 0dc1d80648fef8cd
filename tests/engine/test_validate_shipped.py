"""Every mission file homebot ships validates: the demo, the golden missions, the task machines
(missions/tasks/) and the competition missions (missions/*.yaml). Nothing ships unproven."""

from __future__ import annotations

from pathlib import Path

import pytest

from engine.dsl.validate import validate

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted(ROOT.glob("missions/*.yaml")) + sorted(ROOT.glob("missions/tasks/*.yaml")) + \
    sorted(ROOT.glob("missions/golden/**/*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_shipped_mission_validates(path: Path) -> None:
    validate(path)
