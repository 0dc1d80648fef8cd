"""``homebot dataset build`` on a tiny run: YOLO layout, labels inside the image, names = the library."""

from __future__ import annotations

import pytest
import yaml

pytest.importorskip("pybullet")


def test_tiny_dataset_build_writes_yolo_labels(tmp_path, capsys) -> None:
    from engine.cli import main
    from sim.worlds.loader import load_world

    out = tmp_path / "data"
    rc = main(["dataset", "build", "--world", "apartment", "--out", str(out), "--images", "10", "--views", "2",
               "--backgrounds", "2", "--seed", "5"])
    assert rc == 0
    meta = yaml.safe_load((out / "data.yaml").read_text())
    names = list(load_world("apartment").library)
    assert meta["names"] == names and meta["nc"] == len(names)
    assert meta["train"] == "images/train" and meta["val"] == "images/val"
    # the geometry the default detector's size check compares depth measurements with
    assert set(meta["sizes"]) == set(names) and meta["sizes"]["knife"] == [0.2, 0.02, 0.006]
    assert ["spoon", "fork", "knife"] in meta["siblings"]
    # their handles and heads (length, width): the size check reads a half-hidden utensil slice by slice
    assert meta["profiles"]["spoon"] == [[0.119, 0.021], [0.051, 0.035]] and set(meta["profiles"]) == {"spoon", "fork", "knife"}
    images = sorted((out / "images" / "train").glob("*.jpg")) + sorted((out / "images" / "val").glob("*.jpg"))
    assert len(images) == 10 and len(list((out / "images" / "val").glob("*.jpg"))) == 1
    boxes = 0
    for img in images:
        split = img.parent.name
        for line in (out / "labels" / split / (img.stem + ".txt")).read_text().splitlines():
            c, cx, cy, w, h = line.split()
            assert 0 <= int(c) < len(names)
            cx, cy, w, h = map(float, (cx, cy, w, h))
            assert 0 < w <= 1 and 0 < h <= 1
            assert -1e-6 <= cx - w / 2 and cx + w / 2 <= 1 + 1e-6 and -1e-6 <= cy - h / 2 and cy + h / 2 <= 1 + 1e-6
            boxes += 1
    assert boxes >= 10  # one to seven objects an image, most of them visible
    assert "wrote" in capsys.readouterr().out


def test_dataset_build_refuses_bad_arguments(tmp_path, capsys) -> None:
    from engine.cli import main

    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    assert main(["dataset", "build", "--out", str(tmp_path / "busy"), "--images", "2"]) == 1
    assert "not empty" in capsys.readouterr().err
    assert main(["dataset", "build", "--out", str(tmp_path / "x"), "--images", "0"]) == 1
    assert "--images 0" in capsys.readouterr().err


def _table_view():  # type: ignore[no-untyped-def]
    """A synthetic empty-room view: a 320 x 240 camera 1.1 m up looking at a 1.2 x 0.8 m table top 0.75 m high."""
    import numpy as np

    from robots.hal import CameraIntrinsics
    from sim.studio import RoomView, look_at

    K = CameraIntrinsics.from_fov(320, 240, 1.047)
    T = look_at(np.array([-1.0, 0.0, 1.1]), np.array([0.3, 0.0, 0.75]))
    vs, us = np.mgrid[0:K.height, 0:K.width].astype(float)
    rays = np.stack([(us - K.cx) / K.fx, (vs - K.cy) / K.fy, np.ones_like(us)], -1) @ T[:3, :3].T
    t = (0.75 - T[2, 3]) / np.where(rays[..., 2] < -1e-6, rays[..., 2], -1e-6)  # along the ray to the table's plane
    hit = T[:3, 3] + rays * t[..., None]
    on = (t > 0) & (np.abs(hit[..., 0]) < 0.6) & (np.abs(hit[..., 1]) < 0.4)
    depth = np.where(on, t, np.nan).astype(np.float32)  # t is the optical-axis depth (ray z component 1)
    rgb = np.full((K.height, K.width, 3), 90, np.uint8)
    return RoomView(rgb, depth, T, [("table/top", np.array([0.0, 0.0, 0.75]), 0.0, (0.6, 0.4))]), K


def test_focus_composites_crowd_the_focus_classes_so_they_hide_each_other() -> None:
    """``dataset build --focus``: half the objects of the focus classes, stood beside or behind others
    (the side table's pair of bottles, bottles behind the fruit), so partly hidden ones are taught."""
    import numpy as np

    from sim.dataset import CutOutBank, composite
    from sim.studio import CutOut

    view, K = _table_view()
    bottle = np.zeros((30, 10, 4), np.uint8)
    bottle[..., :3], bottle[..., 3] = 200, 255
    bank = CutOutBank([[CutOut(str(c), bottle, (5.0, 30.0), 1.0, 0.3)] for c in range(10)])

    def stats(focus):  # type: ignore[no-untyped-def]
        rng = np.random.default_rng(1)
        boxes, nearest = [], []
        for _ in range(12):
            _img, b = composite(view, K, bank, rng, focus=focus)
            boxes += b
            feet = np.array([((x0 + x1) / 2, y1) for _c, x0, _y0, x1, y1 in b]).reshape(-1, 2)
            for i, f in enumerate(feet):  # pixels from an object's foot to the nearest other one's
                others = np.delete(feet, i, axis=0)
                if len(others):
                    nearest.append(float(np.min(np.hypot(*(others - f).T))))
        return sum(c == 3 for c, *_ in boxes) / max(1, len(boxes)), float(np.median(nearest))

    share, apart = stats([3])
    plain_share, plain_apart = stats(None)
    assert share > 0.4 and plain_share < 0.25
    assert apart < 0.5 * plain_apart  # stood 5-16 cm from another (19 px here), not anywhere on the table (74 px)
