"""Exit codes of ``homebot``, in one place."""

SUCCESS = 0
"""The command did what was asked (a mission ended in a success outcome)."""
FAILURE = 1
"""A user-fixable problem (invalid file, unparseable sentence, mission failed)."""
INTERNAL = 2
"""A bug in homebot; rerun with ``--debug`` for the traceback."""
INTERRUPTED = 130
"""Stopped with Ctrl-C."""
