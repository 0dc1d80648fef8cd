"""MCAP recordings read back with the ``mcap`` reader: channels, schemas, message counts and
timestamps against the run's own JSON Lines trace (same ticks, same poses)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace

import pytest

pytest.importorskip("mcap")
pytest.importorskip("foxglove")

from engine.cli import main
from engine.recording.decode import messages
from engine.recording.recorder import read_summary

ROOT = Path(__file__).resolve().parents[2]


def _trace(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def test_dry_run_records_states_and_log(tmp_path: Path) -> None:
    out, tr = tmp_path / "d.mcap", tmp_path / "d.jsonl"
    assert main(["run", str(ROOT / "missions/demo.yaml"), "--backend", "dry", "--mcap", str(out),
                 "--trace", str(tr)]) == 0
    events = _trace(tr)
    s = read_summary(out)
    topics = {c["topic"]: c for c in s["channels"]}
    assert set(topics) == {"/mission/active", "/log"}  # no robot: no robot channels
    assert topics["/log"]["schema"] == "foxglove.Log"
    assert topics["/log"]["count"] == sum(e["event"] == "log" for e in events)
    # one /mission/active message per change of the active paths; the last one at the run's end
    actives = [m for t, _, m in messages(out, {"/mission/active"})]
    assert actives[-1]["active"] == []
    end = events[-1]
    assert math.isclose(s["end"], end["t"] + 0.05, abs_tol=1e-6)
    for _topic, stamp, m in messages(out, {"/mission/active"}):
        assert math.isclose(stamp / 1e9, m["t"], abs_tol=1e-6)  # log time is the run's simulated time


def test_sim_run_channels_counts_and_poses(tmp_path: Path) -> None:
    pytest.importorskip("pybullet")
    out, tr = tmp_path / "s.mcap", tmp_path / "s.jsonl"
    main(["run", str(ROOT / "missions/smoke.yaml"), "--mcap", str(out), "--trace", str(tr), "--max-time", "2",
          "--image-hz", "5"])
    events = _trace(tr)
    ticks = sum(e["event"] == "robot" for e in events)  # one per tick the runner ran (hook)
    s = read_summary(out)
    topics = {c["topic"]: c for c in s["channels"]}
    expected = {"/tf": "foxglove.FrameTransforms", "/truth/tf": "foxglove.FrameTransforms",
                "/scan": "foxglove.LaserScan", "/map": "foxglove.Grid", "/camera/color": "foxglove.CompressedImage",
                "/camera/depth": "foxglove.CompressedImage", "/camera/calibration": "foxglove.CameraCalibration",
                "/robot_description": "std_msgs/String", "/mission/active": "homebot.ActiveStates"}
    for topic, schema in expected.items():
        assert topics[topic]["schema"] == schema, topic
    # rates: transforms and scans at 10 Hz of simulated time (every other 0.05 s tick), images at 5 Hz
    assert topics["/tf"]["count"] == topics["/scan"]["count"] == topics["/truth/tf"]["count"] == math.ceil(ticks / 2)
    assert topics["/camera/color"]["count"] == topics["/camera/depth"]["count"] == math.ceil(ticks / 4)
    assert 0.0 < s["start"] and s["end"] <= ticks * 0.05 + 1e-9
    # the estimate on /tf and the truth on /truth/tf are the poses the trace logged at those ticks
    robot = {round(e["t"] + 0.05, 6): e for e in events if e["event"] == "robot"}
    checked = 0
    for topic, stamp, m in messages(out, {"/tf", "/truth/tf"}):
        row = robot.get(round(stamp / 1e9, 6))
        if row is None:
            continue
        tf = {t.child_frame_id: t for t in m.transforms}
        if topic == "/truth/tf":
            t = tf["truth/base_footprint"]
            assert math.isclose(t.translation.x, row["oracle"]["pose"][0], abs_tol=2e-4)
            assert math.isclose(t.translation.y, row["oracle"]["pose"][1], abs_tol=2e-4)
        else:  # map -> odom -> base_footprint composes to the localiser's estimate
            mo, ob = tf["map"] if "map" in tf else tf["odom"], tf["base_footprint"]
            yaw = 2 * math.atan2(mo.rotation.z, mo.rotation.w)
            x = mo.translation.x + math.cos(yaw) * ob.translation.x - math.sin(yaw) * ob.translation.y
            y = mo.translation.y + math.sin(yaw) * ob.translation.x + math.cos(yaw) * ob.translation.y
            assert math.isclose(x, row["estimate"]["pose"][0], abs_tol=2e-4)
            assert math.isclose(y, row["estimate"]["pose"][1], abs_tol=2e-4)
            assert len(tf) > 20  # every link of the HSR, not just the base
        checked += 1
    assert checked >= ticks  # both channels, every recorded tick matched a trace row
    image = next(m for _t, _s, m in messages(out, {"/camera/color"}))
    assert image.format == "jpeg" and image.data[:2] == b"\xff\xd8"
    # the camera's calibration beside every image, for the size recorded (half the camera's by default)
    import cv2
    import numpy as np

    assert topics["/camera/calibration"]["count"] == topics["/camera/color"]["count"]
    cal = next(m for _t, _s, m in messages(out, {"/camera/calibration"}))
    h, w = cv2.imdecode(np.frombuffer(image.data, np.uint8), cv2.IMREAD_COLOR).shape[:2]
    assert (cal.width, cal.height) == (w, h) == (320, 240) and cal.frame_id == image.frame_id
    assert math.isclose(cal.K[2], w / 2, rel_tol=0.02) and cal.K[0] == cal.P[0] > 0
    # the robot model: the URDF on /robot_description, whose links are the frames /tf poses
    import xml.etree.ElementTree as ET

    assert topics["/robot_description"]["count"] == 1
    urdf = ET.fromstring(next(m for _t, _s, m in messages(out, {"/robot_description"}))["data"])
    links = {link.get("name") for link in urdf.iter("link")}
    frames = {t.child_frame_id for _t, _s, m in messages(out, {"/tf"}) for t in m.transforms}
    assert urdf.tag == "robot" and frames - {"odom"} <= links and len(frames & links) > 20
    _check_what_foxglove_reads(out)
    # recording changes nothing: the same run without it leaves the byte-identical trace
    plain = tmp_path / "plain.jsonl"
    main(["run", str(ROOT / "missions/smoke.yaml"), "--trace", str(plain), "--max-time", "2"])
    assert plain.read_bytes() == tr.read_bytes()


def _check_what_foxglove_reads(path: Path) -> None:
    """What Foxglove needs to show the robot in its map (the app itself cannot run here): every
    protobuf channel declares Foxglove's own published schema for its message (the SDK's
    FileDescriptorSet, byte for byte) and every message decodes with the schema the *file*
    declares and re-encodes to the same bytes; every JSON message validates against its channel's
    JSON schema; the frames of ``/tf`` form one tree rooted at ``map`` (map -> odom ->
    base_footprint -> every link) that holds every frame another channel names (the camera's, the
    laser's, the map's, the truth's parent); the URDF on ``/robot_description`` is that tree:
    its joints are the transforms' parent/child pairs and it names no mesh file (nothing to load)."""
    import xml.etree.ElementTree as ET

    import foxglove.messages as fm
    import jsonschema
    from mcap.reader import make_reader

    from engine.recording.decode import _protobuf_class

    cache: dict[int, object] = {}
    frames_used: dict[str, set[str]] = {}
    parents: dict[str, str] = {}
    urdf = None
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        for schema in summary.schemas.values():
            if schema.encoding == "protobuf":
                assert schema.name.startswith("foxglove."), schema.name
                own = getattr(fm, schema.name.removeprefix("foxglove.")).get_schema()
                assert own.encoding == "protobuf" and bytes(own.data) == schema.data, schema.name
            else:
                assert schema.encoding == "jsonschema", schema.name
        for schema, channel, msg in reader.iter_messages():
            if channel.message_encoding == "protobuf":
                value = _protobuf_class(schema, cache).FromString(msg.data)
                assert value.SerializeToString() == msg.data, channel.topic
                fid = getattr(value, "frame_id", "")
                if fid:
                    frames_used.setdefault(channel.topic, set()).add(fid)
                for tf in getattr(value, "transforms", ()):
                    if channel.topic == "/tf":
                        assert parents.setdefault(tf.child_frame_id, tf.parent_frame_id) == tf.parent_frame_id
                    else:
                        frames_used.setdefault(channel.topic, set()).add(tf.parent_frame_id)
            else:
                assert channel.message_encoding == "json", channel.topic
                value = json.loads(msg.data)
                jsonschema.validate(value, json.loads(schema.data))
                if channel.topic == "/robot_description":
                    urdf = ET.fromstring(value["data"])

    def root(frame: str) -> str:
        seen = set()
        while frame in parents:
            assert frame not in seen, f"/tf has a cycle through {frame}"
            seen.add(frame)
            frame = parents[frame]
        return frame

    assert parents["odom"] == "map" and parents["base_footprint"] == "odom"
    assert {root(f) for f in parents} == {"map"}
    for topic in ("/camera/color", "/camera/depth", "/camera/calibration", "/scan", "/map", "/truth/tf"):
        for fid in frames_used[topic]:
            assert fid == "map" or root(fid) == "map", (topic, fid)
    assert urdf is not None
    joints = {(j.find("parent").get("link"), j.find("child").get("link")): j.get("name") for j in urdf.iter("joint")}
    planar = {pc for pc, name in joints.items() if name.startswith("odom_")}  # odom -> ... -> base_footprint: /tf's one hop
    assert {p for p, _c in planar} - {c for _p, c in planar} == {"odom"} and ("odom", "base_footprint") not in joints
    assert {c for _p, c in planar} - {p for p, _c in planar} == {"base_footprint"}
    pairs = {(p, c) for c, p in parents.items() if c not in ("odom", "base_footprint")}
    assert pairs == set(joints) - planar  # the model's other joints, each posed by /tf under its own parent
    assert not [m.get("filename") for m in urdf.iter("mesh")]


def test_detections_become_labelled_boxes(tmp_path: Path) -> None:
    from engine.recording import Recorder
    from robots import load_robot
    from robots.recording import RobotCollector
    from skills.perception.models import ObjectPose, Person

    rec = Recorder(tmp_path / "p.mcap")
    c = RobotCollector(SimpleNamespace(description=load_robot("hsr")))
    rec.collectors.append(c)
    rec.t = 1.5
    rec.blackboard("", "objects", [ObjectPose(label="cup", position=[1.0, 2.0, 0.8], extent=[0.08, 0.08, 0.1])])
    rec.blackboard("", "perception.person", Person(position=[3.0, 1.0, 0.0], name="Ana"))
    rec.blackboard("", "place", "kitchen")  # not a perception output: nothing recorded
    rec.close()
    got = {topic: (stamp, m) for topic, stamp, m in messages(tmp_path / "p.mcap")}
    assert set(got) == {"/perception/objects", "/perception/people"}
    stamp, objs = got["/perception/objects"]
    assert stamp == 1_500_000_000
    (cup,) = objs.entities
    assert cup.texts[0].text == "cup" and cup.cubes[0].pose.position.x == 1.0 and cup.frame_id == "map"
    assert got["/perception/people"][1].entities[0].texts[0].text == "Ana"
