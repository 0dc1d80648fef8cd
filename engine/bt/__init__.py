"""Behaviour-tree nodes usable as states of a machine: :mod:`.composites` and :mod:`.decorators`."""

from engine.bt.composites import Composite, Fallback, Parallel, Sequence
from engine.bt.decorators import Decorator, ForceOutcome, Invert, Repeat, Retry, Timeout

__all__ = ["Composite", "Decorator", "Fallback", "ForceOutcome", "Invert", "Parallel", "Repeat", "Retry", "Sequence", "Timeout"]
