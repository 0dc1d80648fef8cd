"""The detector interface: registered back ends, the unknown-name error, the shipped model on sim frames, the oracle."""

from __future__ import annotations

import numpy as np
import pytest

from engine.errors import NotAvailable
from robots.hal import CameraIntrinsics, RGBDImage
from skills.perception.detectors import Detector, detector_names, load_detector
from skills.perception.detectors.centernet import decode_centernet


def test_back_ends_are_registered() -> None:
    assert {"default", "yolo", "oracle"} <= set(detector_names())


def test_unknown_detector_is_a_located_error_with_a_hint() -> None:
    with pytest.raises(NotAvailable) as e:
        load_detector("yolov8", where="mission.yaml:12:9")
    text = e.value.render()
    assert text.startswith("mission.yaml:12:9: unknown detector 'yolov8'")
    assert "did you mean 'yolo'" in text and "default" in text
    assert e.value.reference == "unknown-detector"


def test_bad_options_and_missing_model_are_user_errors(tmp_path) -> None:
    from engine.errors import HomebotError

    with pytest.raises(HomebotError):
        load_detector("default", wings=3)
    with pytest.raises(NotAvailable):
        load_detector("default", model=tmp_path / "none.onnx")
    with pytest.raises(NotAvailable):
        load_detector("yolo")


def test_centernet_decoding_is_exact_on_a_made_up_map() -> None:
    maps = np.zeros((2 + 4, 30, 40), np.float32)
    maps[1, 10, 20] = 0.9  # class 1 peak at cell (20, 10)
    maps[1, 10, 21] = 0.5  # a shoulder of the same peak: suppressed by the 3x3 max
    maps[2, 10, 20], maps[3, 10, 20] = np.log(5.0), np.log(2.5)  # 5 x 2.5 cells
    maps[4, 10, 20], maps[5, 10, 20] = 0.25, 0.5
    out = decode_centernet(maps, ["a", "b"], stride=4, score_threshold=0.3, scale=(2.0, 2.0))
    assert len(out) == 1
    label, score, box = out[0]
    cx, cy = (20.25 * 4) * 2, (10.5 * 4) * 2
    assert label == "b" and score == pytest.approx(0.9)
    assert box == pytest.approx((cx - 5 * 4, cy - 2.5 * 4, cx + 5 * 4, cy + 2.5 * 4))


def test_shipped_model_finds_the_objects_of_an_unseen_world_seed() -> None:
    """Loose floor (the bench holds the target): recall over the approach views of one seed."""
    pytest.importorskip("pybullet")
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
    from _learned_metrics import detection_metrics

    from sim.detection_frames import eval_frames

    det = load_detector("default")
    assert isinstance(det, Detector) and det.name == "default"
    frames = list(eval_frames("apartment", [907], frames_per_location=1))
    pairs = [(f.image, f.truth) for f in frames]
    assert len(pairs) >= 8
    # the sink is looked into (from its approach pose the rim hides the basin's floor and the cutlery)
    in_sink = {t.label for f in frames if f.location == "sink" for t in f.truth if not t.difficult}
    assert {"spoon", "fork", "knife"} <= in_sink
    r = detection_metrics(pairs, load_detector("default", score_threshold=0.05))
    hits = sum(r["recall"][n] * r["truth"][n] for n in r["truth"])
    assert hits / r["objects"] >= 0.6, r["recall"]
    assert r["map50"] >= 0.5, r["ap"]
    for image, _ in pairs:  # a box is what the frame shows (a bottle the top edge cuts is boxed to the edge)
        for d in det.detect(image):
            x0, y0, x1, y1 = d.box
            assert 0 <= x0 < x1 <= image.rgb.shape[1] and 0 <= y0 < y1 <= image.rgb.shape[0]


def test_oracle_detector_boxes_the_objects_in_view() -> None:
    pytest.importorskip("pybullet")
    from sim.backend import SimBackend

    b = SimBackend("hsr", seed=3, people=False, echo=None, start=(2.35, 6.2, 180.0))  # at the kitchen table
    try:
        h = b.robot.head.move_to(0.0, -0.6)
        for _ in range(60):
            if h.done:
                break
            b.step(0.05)
        det = load_detector("oracle", backend=b)
        img = b.oracle.segmentation()
        dets = det.detect(img)
        plain = det.detect(RGBDImage(img.rgb, img.depth, img.intrinsics, img.pose, img.stamp, img.frame_id))
        assert [d.label for d in dets] == [d.label for d in plain]  # re-rendered at the same pose
        assert dets, "the kitchen table carries objects"
        library = set(b.spec.library)
        assert all(d.label in library and d.detector == "oracle" for d in dets)
    finally:
        b.close()


def test_detector_protocol_is_structural() -> None:
    class Mine:
        name = "mine"

        def detect(self, image: RGBDImage) -> list:
            return []

    assert isinstance(Mine(), Detector)
    img = RGBDImage(np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4), np.float32), CameraIntrinsics.from_fov(4, 4, 1.0), np.eye(4))
    assert Mine().detect(img) == []
