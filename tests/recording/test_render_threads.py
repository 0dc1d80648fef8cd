"""Camera frames from a thread other than the one that built the simulation (the REPL's queue
thread): PyBullet's EGL context works only in the thread that loaded it, and such frames used to
come back black (or as the last frame drawn). They are drawn in that thread's copy of the world."""

from __future__ import annotations

import threading

import numpy as np
import pytest

pytest.importorskip("pybullet")


def _in_thread(fn):  # type: ignore[no-untyped-def]
    box = {}
    t = threading.Thread(target=lambda: box.setdefault("value", fn()))
    t.start()
    t.join()
    return box["value"]


def test_frames_from_another_thread_show_the_scene_now() -> None:
    from sim.backend import SimBackend

    b = SimBackend("hsr", world="apartment", seed=0, echo=None, ideal_sensors=True)
    try:
        cam = b.robot.head_camera
        first = _in_thread(cam.capture)  # the first frame ever drawn, from a second thread
        assert first.rgb.mean() > 60 and np.isfinite(first.depth).mean() > 0.5  # not black, not empty
        here = cam.capture()
        np.testing.assert_allclose(first.depth, here.depth, atol=1e-4, equal_nan=True)  # the same view
        b.robot.head.move_to(1.0, -0.2)
        for _ in range(20):
            b.step(0.05)
        moved = _in_thread(cam.capture)  # another thread (an ident may be reused; its context is not)
        now = cam.capture()
        assert np.abs(moved.rgb.astype(int) - now.rgb.astype(int)).mean() < 1.0  # this instant, not the last frame
        assert np.abs(moved.rgb.astype(int) - first.rgb.astype(int)).mean() > 5.0  # the head did turn
        seg = _in_thread(lambda: b.oracle.segmentation())  # the truth too: same body ids in the copy
        assert set(np.unique(seg.segmentation)) == set(np.unique(b.oracle.segmentation().segmentation))
    finally:
        b.close()
