"""The JSON Schema of mission files, for editors (VS Code's YAML extension, JetBrains).

Generated from the same pydantic models the validator uses, so the schema can never drift from
what ``homebot validate`` accepts. On top of the structural schema, each registered skill adds
a rule "when ``skill`` is X, ``params`` follows X's ``Params`` model", so an editor completes the
skill names and each skill's parameters. Semantic rules (transitions, reachability, blackboard
data flow) stay with ``homebot validate``: a schema cannot express them.

Use it with a modeline on the first line of a mission file::

    # yaml-language-server: $schema=./homebot.schema.json
"""

from __future__ import annotations

from typing import Any

from pydantic import TypeAdapter
from pydantic.json_schema import GenerateJsonSchema

from engine.dsl import model as m
from engine.dsl.validate import expression_params
from engine.skill import Skill

SCHEMA_ID = "https://homebot.dev/schema/mission-1.json"


class _Lenient(GenerateJsonSchema):
    """A parameter type JSON Schema cannot express (a compiled condition) becomes "any value"."""

    def handle_invalid_for_json_schema(self, schema: Any, error_info: str) -> dict[str, Any]:
        return {}


def mission_schema(skills: dict[str, type[Skill]] | None = None) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a mission file, with per-skill parameter rules."""
    schema = TypeAdapter(m.Mission).json_schema(mode="validation")
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": SCHEMA_ID,
              "title": "homebot mission file (version 1)",
              "description": (m.__doc__ or "").strip().split("\n")[0], **schema}
    defs = schema.setdefault("$defs", {})
    if skills:
        rules = []
        for name in sorted(skills):
            cls = skills[name]
            pschema = cls.Params.model_json_schema(ref_template="#/$defs/{model}", schema_generator=_Lenient)
            for pname in expression_params(cls):
                pschema.setdefault("properties", {})[pname] = {
                    "type": "string", "description": "a condition, e.g. \"$count >= 3 and $object != 'none'\""}
            for dname, dschema in pschema.pop("$defs", {}).items():
                defs.setdefault(dname, dschema)
            pschema["properties"] = {
                k: {"anyOf": [v, {"type": "string", "pattern": r"^\$[^$]"}]}
                for k, v in pschema.get("properties", {}).items()
            }
            doc = (cls.__doc__ or "").strip().split("\n")[0]
            rules.append({"if": {"properties": {"skill": {"const": name}}, "required": ["skill"]},
                          "then": {"properties": {"params": {**pschema, "description": doc}}}})
        for model_name in ("SkillState", "Action"):
            target = defs.get(model_name)
            if target is None:
                continue
            target["properties"]["skill"] = {**target["properties"]["skill"],
                                             "enum": sorted(skills)}
            target["allOf"] = rules
    return schema
