"""The detector's training targets: Gaussian peaks at the box centres, and a crop that cuts an object
mostly away ignores it (no positive and no background loss over it) instead of teaching it as background."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from skills.perception.detectors.grid import STRIDE
from skills.perception.detectors.train import CROP, Sample, _crop, targets


def test_targets_peak_at_centres_and_zero_the_background_weight_inside_ignored_boxes() -> None:
    boxes = np.array([[1, 8, 8, 40, 24], [0, 100, 60, 120, 100]], np.float32)
    ignore = np.array([[150, 10, 190, 50]], np.float32)
    heat, ind, size, off, mask, weight = targets(boxes, 3, CROP[0] // STRIDE, CROP[1] // STRIDE, ignore=ignore)
    ow = CROP[1] // STRIDE
    assert mask.sum() == 2
    for k, (c, x0, y0, x1, y1) in enumerate(boxes):
        iy, ix = divmod(int(ind[k]), ow)
        assert heat[int(c), iy, ix] == 1.0  # the peak sits in the centre's cell
        assert ix == int((x0 + x1) / 2 / STRIDE) and iy == int((y0 + y1) / 2 / STRIDE)
        assert size[k] == pytest.approx(np.log([(x1 - x0) / STRIDE, (y1 - y0) / STRIDE]))
        assert 0 <= off[k].min() and off[k].max() < 1
    assert heat[2].max() == 0.0
    assert weight[10 // STRIDE:50 // STRIDE, 150 // STRIDE:190 // STRIDE].max() == 0.0
    assert weight[:, :140 // STRIDE].min() == 1.0
    assert weight.mean() > 0.9


def test_a_crop_labels_whole_objects_and_ignores_ones_cut_mostly_away() -> None:
    img = np.zeros((480, 640, 3), np.uint8)
    jpeg = cv2.imencode(".jpg", img)[1].tobytes()
    # full-frame boxes: a small object in the bottom right corner, a big one in the top left; a crop
    # around the small one cuts the big one to a sliver
    boxes = np.array([[3, 600, 440, 630, 470], [5, 0, 0, 360, 300]], np.float32)
    labelled = {3: 0, 5: 0}
    ignored_big = 0
    rng = np.random.default_rng(0)
    for _ in range(60):
        crop, labels, ignored = _crop(Sample(jpeg, boxes), rng)
        assert crop.shape == (*CROP, 3)
        for c in labels[:, 0].astype(int):
            labelled[c] += 1
        for x0, y0, x1, y1 in ignored:
            assert 0 <= x0 < x1 <= CROP[1] and 0 <= y0 < y1 <= CROP[0]
            assert x0 == 0 and y0 == 0  # only the big box (top left) is ever cut mostly away
            ignored_big += 1
        big = [row for row in labels if int(row[0]) == 5]
        for _c, x0, y0, x1, y1 in big:
            assert (x1 - x0) * (y1 - y0) >= 0.4 * 180 * 150 * 0.8 ** 2  # a label is a mostly visible object
    assert labelled[3] > 10 and labelled[5] > 10 and ignored_big > 10
