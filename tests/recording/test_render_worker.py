"""The recording's render worker: a copy of the world in another process renders what the robot's
camera sees and casts what its lidar reads, noise included, without touching the simulation."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("pybullet")
cv2 = pytest.importorskip("cv2")


def test_worker_sees_what_the_sensors_see_and_changes_nothing() -> None:
    from robots.recording import encode_rgbd
    from sim.backend import SimBackend
    from sim.render_worker import RenderWorker

    b = SimBackend("hsr", world="apartment", seed=3, echo=None)
    try:
        cam, lidar = b.robot.head_camera, b.robot.lidar
        b.robot.head.move_to(0.6, -0.3)
        b.robot.base.command_velocity(0.2, 0.0, 0.5)
        for _ in range(20):  # base and head somewhere else than where the world file put them
            b.step(0.05)
        worker = RenderWorker(b, cam, 1.0, lidar)
        rng_before = cam.raw._rng.bit_generator.state
        worker.request(b.time, image=True, scan=True)
        assert cam.raw._rng.bit_generator.state == rng_before  # the noise stream is read, not drawn from
        (frame,) = worker.close()  # the frames; the worker ends on its own
        worker.wait_closed()  # then its CPU figures
        assert worker.error is None and worker.cpu is not None and worker.cpu > 0
        # the robot's own capture now draws the noise the worker reproduced
        img = cam.raw.capture()
        scan = lidar.raw.scan()
    finally:
        b.close()
    assert math.isclose(frame.t, b.time)
    frame_id, jpeg, png = frame.image
    assert frame_id == cam.frame_id
    depth_worker = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_UNCHANGED)
    _, png_here = encode_rgbd(img.rgb, img.depth)
    depth_here = cv2.imdecode(np.frombuffer(png_here, np.uint8), cv2.IMREAD_UNCHANGED)
    assert depth_worker.shape == (480, 640) and depth_worker.dtype == np.uint16
    assert (depth_here > 0).mean() > 0.5  # the camera sees the room, not nothing
    same = np.abs(depth_worker.astype(int) - depth_here.astype(int)) <= 1
    assert same.mean() > 0.999  # same render, same noise draws (a rounding at most)
    rgb_worker = cv2.cvtColor(cv2.imdecode(np.frombuffer(jpeg, np.uint8), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
    assert np.abs(rgb_worker.astype(int) - img.rgb.astype(int)).mean() < 3.0  # JPEG at quality 80
    laser_id, ranges = frame.scan
    assert laser_id == lidar.frame_id
    np.testing.assert_array_equal(ranges, scan.ranges)  # the same ray cast and range noise
