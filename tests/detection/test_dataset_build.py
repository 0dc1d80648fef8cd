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
