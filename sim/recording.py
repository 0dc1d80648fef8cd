"""What only the simulator adds to a recording (``homebot.recorders`` entry ``sim_truth``).

* The truth on its own channel: ``/truth/tf`` (map -> ``truth/base_footprint``, from
  ``backend.oracle``), beside the robot's estimate on ``/tf``; the robot never sees it.
* The sensor channels (``/camera/color``, ``/camera/depth``, ``/camera/calibration``, ``/scan``)
  made off the simulation's thread by :class:`sim.render_worker.RenderWorker` from state
  snapshots, so recording them costs the run next to nothing; the robot collector leaves its
  in-process captures to it. If the worker cannot run, they are captured in process as before.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from robots.recording import TF_HZ


def prepare(backend: str | None = None) -> None:
    """A recording is coming (``engine.recording.prepare``, before the backend is built): fork the
    render workers' zygote while this process has no GL context (:func:`sim.render_worker.prefork`).
    Nothing for a backend other than the sim (``dry``: no camera to render)."""
    if backend not in (None, "sim"):
        return
    from sim.render_worker import prefork

    prefork()


class EpisodeRecording:
    """``homebot eval --record-failures DIR`` for one episode: its JSON Lines trace
    (:attr:`tracer`, for the runner) and its MCAP recording, DIR/episode_SEED.jsonl and .mcap, kept
    only if the episode failed. Make it *before* the episode's backend (it forks the render
    workers' zygote while the process has no GL context: :func:`prepare`); without ``record`` in
    the job it does nothing."""

    def __init__(self, job: dict[str, Any]) -> None:
        self.trace: Path | None = Path(job["record"]) / f"episode_{job['seed']}.jsonl" if job.get("record") else None
        self.mcap = self.trace.with_suffix(".mcap") if self.trace is not None else None
        self.tracer: Any = None
        if self.trace is not None:
            from engine.trace import Tracer

            self.trace.parent.mkdir(parents=True, exist_ok=True)
            self.tracer = Tracer(self.trace)
            prepare()

    def run(self, runner: Any, backend: Any) -> Any:
        """Run the episode to its end, recorded when the job says so; the run's result."""
        if self.mcap is None:
            return runner.run()
        from engine.recording import record_run

        return record_run(runner, self.mcap, backend)

    def finish(self, failed: bool) -> None:
        """Close the trace; a success's files are deleted (only failures are kept). Once."""
        if self.tracer is None:
            return
        self.tracer.close()
        self.tracer = None
        if not failed:
            for f in (self.trace, self.mcap):
                if f is not None:
                    f.unlink(missing_ok=True)


def collectors(backend: Any) -> list[Any]:
    from sim.backend import SimBackend

    return [TruthCollector(backend), SensorCollector(backend)] if isinstance(backend, SimBackend) else []


class SensorCollector:
    """The camera's frames at the recorder's image rate and the lidar's scans at ``TF_HZ``, made
    by a worker process (started when the recorder is attached; the robot collector leaves these
    channels to it). If the worker fails, they are captured in process from then on."""

    def __init__(self, backend: Any) -> None:
        from robots.recording import image_camera

        self.backend = backend
        robot = backend.robot
        self.camera = image_camera(robot)
        self.provides = frozenset({"images", "scan"}) if self.camera is not None else frozenset()
        self.lidar = robot.lidar if robot.has("lidar") else None
        self.worker: Any = None
        self._next_image = 0.0
        self._next_scan = 0.0
        self._own_taken = -1.0
        self.own_scans = 0
        """Scans logged as the robot's own (the rest were cast by the worker)."""
        self._fallback: Any = None

    def start(self, rec: Any) -> None:
        """Start the worker now, so it builds its world while the run starts."""
        if self.worker is None and self.camera is not None:
            from sim.render_worker import RenderWorker

            self.worker = RenderWorker(self.backend, self.camera, getattr(rec, "image_scale", 1.0), self.lidar)

    def collect(self, rec: Any, t: float, info: Any) -> None:
        if self.camera is None:
            return
        if self.worker is None:
            self.start(rec)
        image = rec.image_hz > 0 and t + 1e-9 >= self._next_image
        scan = self.lidar is not None and t + 1e-9 >= self._next_scan
        if image:
            self._next_image = t + 1.0 / rec.image_hz
        if scan:
            self._next_scan = t + 1.0 / TF_HZ
        if scan and self._own_scan(rec, t):
            scan = False
        if image or scan:
            if self.worker.error is None:
                self.worker.request(t, image=image, scan=scan)
            else:
                self._in_process(rec, image, scan)
        self._log(rec, self.worker.ready())

    def _own_scan(self, rec: Any, t: float) -> bool:
        """Log the scan the robot itself took since the last scan slot (its localiser's), if it
        took one, stamped when it was taken: what it saw, and no ray cast for the worker (6-8 ms
        of its CPU each). The localiser scans when it has moved far enough, while it refines at
        rest and at its consistency checks, so while the robot drives most slots have one."""
        last = getattr(self.lidar, "_last", None)  # BelievedLidar keeps the last tick's scan
        if last is None or last[0] <= self._own_taken:
            return False
        age = self.backend.time - last[0]
        if age > 1.0 / TF_HZ - 1e-6:  # taken before the previous slot: not this slot's
            return False
        from robots.recording import log_scan

        self._own_taken = last[0]
        s = last[1]
        log_scan(rec, t - age, s.frame_id or self.lidar.frame_id, s.angle_min, s.angle_max, s.ranges)
        self.own_scans += 1
        return True

    def _in_process(self, rec: Any, image: bool, scan: bool) -> None:
        """The worker failed: capture on this thread (slow, but the recording stays whole)."""
        from robots.recording import RobotCollector

        if self._fallback is None:
            rec.log_line("recording", f"camera images and scans captured in process: {self.worker.error}")
            self._fallback = RobotCollector(self.backend.robot)
        if image:
            self._fallback._images(rec)
        if scan:
            self._fallback._scan(rec)

    def _log(self, rec: Any, frames: list[Any]) -> None:
        from robots.recording import log_images, log_scan

        for f in frames:
            if f.image is not None:
                frame_id, jpeg, png = f.image
                log_images(rec, f.t, frame_id, self.worker.intrinsics, jpeg, png)
            if f.scan is not None:
                frame_id, ranges = f.scan
                m = self.lidar.raw._mount if hasattr(self.lidar, "raw") else self.lidar._mount
                lo = float(m.angle_min)
                log_scan(rec, f.t, frame_id, lo, lo + float(m.angle_increment) * (len(ranges) - 1), ranges)

    def close(self, rec: Any) -> None:
        if self.worker is not None:
            self._log(rec, self.worker.close())
            if self.worker.error is not None and self._fallback is None:
                rec.log_line("recording", f"camera images and scans incomplete: {self.worker.error}")


class TruthCollector:
    def __init__(self, backend: Any) -> None:
        self.oracle = backend.oracle
        self._next = 0.0

    def collect(self, rec: Any, t: float, info: Any) -> None:
        if t + 1e-9 < self._next:
            return
        self._next = t + 1.0 / TF_HZ
        from robots.recording import fm

        m = fm()
        FrameTransform, FrameTransforms, Quaternion, Vector3 = m.FrameTransform, m.FrameTransforms, m.Quaternion, m.Vector3
        p = self.oracle.robot_pose()
        tf = FrameTransform(timestamp=rec.timestamp(), parent_frame_id="map", child_frame_id="truth/base_footprint",
                            translation=Vector3(x=float(p.x), y=float(p.y), z=0.0),
                            rotation=Quaternion(x=0.0, y=0.0, z=math.sin(p.yaw / 2), w=math.cos(p.yaw / 2)))
        rec.log("/truth/tf", "FrameTransforms", FrameTransforms(transforms=[tf]))
        rec.truth_pose = (float(p.x), float(p.y), float(p.yaw))
