"""Task-queue entries: the typed unit of work between the command language and the executor.

A sentence such as "go to the kitchen then find a cola" expands into tasks
``navigate(to=kitchen)``, ``find_object(what=cola, where=kitchen)``. Each task kind is bound to a
state machine in ``missions/tasks/<kind>.yaml``; the executor runs the queue in order.
"""

from __future__ import annotations

import itertools
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

_ids = itertools.count(1)


def _next_id() -> str:
    return f"t{next(_ids)}"


class Task(BaseModel):
    """One entry of the task queue.

    Attributes:
        kind: the task kind, the name of ``missions/tasks/<kind>.yaml`` (navigate, pick, ...).
        args: arguments, canonical arena names or ``$key`` blackboard references.
        id: unique within a run; assigned when not given.
        origin: where it came from (the sentence, a mission file, the REPL).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    kind: str
    args: dict[str, Any] = Field(default_factory=dict)
    id: str = Field(default_factory=_next_id)
    origin: str = ""

    def brief(self) -> str:
        """``navigate(to=kitchen)``: how traces, the REPL and golden files show a task."""
        inner = ", ".join(f"{k}={v}" for k, v in self.args.items())
        return f"{self.kind}({inner})"
