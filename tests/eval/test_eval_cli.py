"""``homebot eval`` options that need no simulator: a generated home as the world, competition
missions by name (an unknown one refused with the known ones), and the summary per task kind."""

from __future__ import annotations

import argparse

import pytest

from engine.errors import HomebotError
from sim.eval_cli import _jobs, add_arguments, episode


def args_of(*argv: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    return parser.parse_args(list(argv))


def test_a_generated_home_is_a_world_commands_are_drawn_for_and_staged_in() -> None:
    from engine.language.understand import front_end
    from sim.generate_cli import draw
    from sim.referee import stage
    from sim.worlds import world_path

    path = world_path("generated:7")
    sentence = draw("generated:7", 1, 1, "both")[0]["sentence"]
    tasks = front_end(path).tasks_for(sentence)
    assert tasks and stage(path, tasks, seed=1).data["floorplan"]  # its vocabulary parses it, its referee stages it
    line = episode({"sentence": "fly to the moon", "seed": 0, "robot": "hsr", "world": "generated:7", "time_limit": 10.0, "record": None})
    assert line["outcome"] == "not_understood"


def test_competition_missions_are_episodes_and_unknown_ones_are_refused() -> None:
    jobs = _jobs(args_of("storing_groceries", "--episodes", "2", "--seed", "4"))
    assert [(j["mission"], j["seed"]) for j in jobs] == [("storing_groceries", 4), ("storing_groceries", 5)]
    with pytest.raises(HomebotError, match="no competition mission 'storing'") as exc:
        _jobs(args_of("storing"))
    assert "storing_groceries" in (exc.value.hint or "")


def test_gpsr_is_three_commands_drawn_for_the_world_100_points_each(monkeypatch: pytest.MonkeyPatch) -> None:
    import sim.eval_cli
    from sim.competitions import episode as mission_episode

    ran: list[tuple[str, int]] = []

    def fake(job: dict) -> dict:  # a command episode: the first two succeed, the third fails
        ran.append((job["sentence"], job["seed"]))
        ok = len(ran) < 3
        return {"tasks": ["navigate(to=kitchen)"], "success": ok, "outcome": "succeeded" if ok else "failed", "sim_s": 10.0,
                "failure": None if ok else {"task": "navigate(to=kitchen)", "state": None, "reason": "blocked"}}

    monkeypatch.setattr(sim.eval_cli, "episode", fake)
    line = mission_episode({"mission": "gpsr", "seed": 2, "robot": "hsr", "world": "apartment", "time_limit": 60.0, "record": None})
    assert [s for _, s in ran] == [20, 21, 22] and len({c for c, _ in ran}) == 3
    assert line["sentence"] == " | ".join(c for c, _ in ran)
    assert [c["points"] for c in line["checks"]] == [100, 100, 0] and line["score"] == round(200 / 300, 3)
    assert line["success"] is False and line["failure"]["reason"] == "blocked" and line["sim_s"] == 30.0
