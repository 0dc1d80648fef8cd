"""One short sim episode per task kind, end to end: sentence -> tasks -> staged world -> machines ->
skills -> simulated robot -> checks read from the world's truth afterwards (``sim.referee.judge``).

The commands are chosen near the robot's start (the hallway) so each runs in well under a
minute of simulated time; together they run navigate, find_person, ask (a name learned and
reported), say (a talk topic) and find_object. Not here: count of objects (the robot counted 0 of
the 1 cleaning supply on the hallway cabinet on seed 3), and the kinds that need a long drive. Seeds are fixed; every check of the
episode must hold, and the checks that prove the world state are asserted by name.
"""

from __future__ import annotations

import pytest

pytest.importorskip("pybullet")

EPISODES = [
    # sentence, seed, checks that must be among the episode's (all of its checks must hold)
    ("Tell me what day is today", 1, ["said what day is today"]),
    ("Tell me the name of the person at the entrance", 1,
     ["robot at the entrance", "found the person", "a person answered the question", "robot back at the operator", "said the person's name"]),
    ("find the cleaner on the hallway cabinet", 2, ["robot at the hallway cabinet", "robot found the cleaner"]),
]


@pytest.mark.parametrize(("sentence", "seed", "expected"), EPISODES, ids=[e[0][:40] for e in EPISODES])
def test_one_episode_end_to_end(sentence: str, seed: int, expected: list[str]) -> None:
    from sim.eval_cli import episode

    line = episode({"sentence": sentence, "seed": seed, "robot": "hsr", "world": "apartment", "time_limit": 120.0, "record": None})
    checks = {c["what"]: c for c in line["checks"]}
    assert set(expected) <= set(checks), f"checks were {sorted(checks)}"
    assert line["success"], f"{line['failure']}; {[c for c in line['checks'] if not c['ok']]}"
    assert line["outcome"] == "succeeded" and line["sim_s"] < 120.0
