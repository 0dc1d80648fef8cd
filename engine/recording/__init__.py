"""Recordings and the live stream of a run: MCAP files and Foxglove's WebSocket protocol.

One :class:`Recorder` owns a ``foxglove.Context`` whose channels feed every sink at once: an MCAP
file (``homebot run --mcap FILE``) and/or a WebSocket server on 127.0.0.1 speaking Foxglove's
protocol under both its names, ``foxglove.sdk.v1`` and ``foxglove.websocket.v1`` (``--live [--port
P]``; :mod:`engine.recording.relay`), so the file and the stream carry the same channels. Messages are stamped with the run's *simulated* time (nanoseconds from 0), so a file
lines up with the JSON Lines trace tick by tick.

The engine side records what the engine knows (active states, the task queue, log lines, the
blackboard's typed perception outputs are handed on); the robot's channels come from collectors
found through the ``homebot.recorders`` entry point group (robots.recording for the HAL,
sim.recording for the simulator's truth), so this package imports nothing from skills, robots
or sim.
"""

from __future__ import annotations

from engine.recording.recorder import Collector, Recorder, attach, prepare, record_run

__all__ = ["Collector", "Recorder", "attach", "prepare", "record_run"]
