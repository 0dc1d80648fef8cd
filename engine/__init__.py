"""homebot's orchestration core.

The engine knows no robot, no simulator and no numpy-heavy code (DESIGN.md). It finds skills,
robots, backends and arenas only through the plug-in registries in :mod:`engine.registry`.

The runtime API (what the mission loader builds from YAML; everything is a :class:`Node`)::

    from engine.node import SkillNode                       # a leaf running a registered skill
    from engine.bt import Sequence, Fallback, Parallel      # composites (memory=True|False)
    from engine.bt import Retry, Timeout, Repeat, Invert, ForceOutcome   # decorators
    from engine.fsm import StateMachine, State              # hierarchical state machines
    from engine.task_queue import TaskQueue                 # tasks -> machines, failure policy
    from engine.runner import Runner                        # ticks root, steps backend, clock
    from engine.clock import SimClock, WallClock
    from engine.trace import Tracer, read_trace

    wait = SkillNode("wait", {"seconds": 2.0}, name="pause")
    look = Timeout("look", SkillNode("check", {"condition": "$seen == true"}), seconds=30)
    fetch = StateMachine("fetch", [
        State(SkillNode("set", {"key": "seen", "value": True}, name="spot"), {"succeeded": "pause"}),
        State(wait, {"succeeded": "look"}),
        State(look, {"succeeded": "succeeded", "failed": "failed", "timeout": "failed"}),
    ], outputs={"seen": bool})
    result = Runner(fetch, backend=backend, tracer=Tracer("run.jsonl")).run()
    result.outcome, result.succeeded       # ("succeeded", True): finished on tick 40, at t = 2.0 s

Composition rules: any node can be a state or a child; a machine maps each state's outcomes to
states or its own outcomes; ``Parallel`` of machines gives the per-body-part machines;
``TaskQueue(machine_factory)`` runs :class:`engine.tasks.Task` entries through the machines
the factory builds. The runner calls ``setup`` once (paths, scopes, tracer), then ``tick``.
Modules: ``node`` (status model, SkillNode), ``bt``, ``fsm``, ``blackboard`` (scopes, remaps,
types), ``clock``, ``runner``, ``task_queue``, ``trace`` (JSON Lines schema v1), ``expr`` (the
safe condition language), ``builtin_skills``, ``async_skill`` (``AsyncSkill``: a skill written
as straight-line ``async def run()``, stepped once per tick), ``dry`` (the no-hardware backend),
``testing`` (probe leaves with a lifecycle journal, ``stub`` to substitute scripted leaves for
named skills, ``tick``/``runner_for``).
"""
