"""open_fridge / close_fridge on the simulated HSR in the lab, judged from the door's hinge angle
(oracle) afterwards: open past 60 degrees through the magnetic seal, then shut again."""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from manip_helpers import SimBackend, run_skill


def test_hsr_opens_the_refrigerator_along_the_hinge_arc_then_shuts_it() -> None:
    b = SimBackend("hsr", world="lab", seed=0, echo=None, people=False, start=(5.6, 3.0, 0.0))
    try:
        out, r, logs = run_skill(b, "open_fridge", {}, {})
        assert out == "succeeded", logs
        deg = math.degrees(b.oracle.fridge_angle("refrigerator"))
        assert deg > 60.0, logs
        assert abs(math.degrees(r.blackboard.get("fridge.angle")) - deg) < 10.0  # what the camera measured
        out, _, logs = run_skill(b, "close_fridge", {}, {})
        assert out == "succeeded", logs
        assert math.degrees(b.oracle.fridge_angle("refrigerator")) < 3.0, logs  # held by the seal
    finally:
        b.close()
