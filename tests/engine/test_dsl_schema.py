"""The JSON Schema: every valid mission passes it, structural mistakes do not (as editors see them)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from engine.dsl.schema import mission_schema
from engine.registry import skills

jsonschema = pytest.importorskip("jsonschema")
ROOT = Path(__file__).resolve().parents[2]
FILES = [ROOT / "missions" / "demo.yaml", *sorted((ROOT / "missions" / "golden").rglob("*.yaml"))]


@pytest.fixture(scope="module")
def validator():
    schema = mission_schema(skills())
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_valid_missions_pass_the_schema(path: Path, validator) -> None:
    errors = list(validator.iter_errors(yaml.safe_load(path.read_text())))
    assert not errors, [e.message for e in errors]


@pytest.mark.parametrize("mutate", [
    lambda d: d["states"]["greet"].update(parms={}),              # unknown key
    lambda d: d["states"]["greet"].update(skill="wiat"),          # unknown skill
    lambda d: d["states"]["report"].update(seconds="soon"),       # wrong type
    lambda d: d.pop("initial"),                                   # missing key
    lambda d: d["states"]["greet"]["params"].update(text=3),      # a skill parameter of the wrong type
    lambda d: d["states"]["greet"]["params"].update(volume=3),    # a parameter the skill does not have
], ids=["unknown-key", "unknown-skill", "wrong-type", "missing-key", "param-type", "unknown-param"])
def test_schema_rejects_structural_mistakes(mutate, validator) -> None:
    doc = yaml.safe_load((ROOT / "missions" / "demo.yaml").read_text())
    assert not list(validator.iter_errors(doc))
    mutate(doc)
    assert list(validator.iter_errors(doc))


def test_schema_lists_registered_skills_with_their_params() -> None:
    schema = mission_schema(skills())
    skill_state = schema["$defs"]["SkillState"]
    assert set(skills()) == set(skill_state["properties"]["skill"]["enum"])
    wait_rule = next(r for r in skill_state["allOf"] if r["if"]["properties"]["skill"]["const"] == "wait")
    assert wait_rule["then"]["properties"]["params"]["required"] == ["seconds"]
