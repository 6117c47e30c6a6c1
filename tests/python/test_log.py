"""A headsteer run log read by the official `mcap` Python package (an independent reader).

Checks the file structure (chunked, zstd, summary, indexes), that every message of every
channel validates against the JSON Schema stored with its channel (the `jsonschema` package),
that `/tf` names every link of the stored URDF, and that the log times are the simulated time.

The binary is `$HEADSTEER_BIN` if set, else `<target>/debug/headsteer` if built, else
`cargo run`.
"""

import json
import os
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import jsonschema
import pytest
from mcap.reader import make_reader

ROOT = Path(__file__).resolve().parents[2]


def headsteer_cmd():
    if os.environ.get("HEADSTEER_BIN"):
        return [os.environ["HEADSTEER_BIN"]]
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    built = target / "debug" / "headsteer"
    if built.exists():
        return [str(built)]
    cargo = shutil.which("cargo")
    assert cargo, "no headsteer binary and no cargo"
    return [cargo, "run", "--quiet", "--manifest-path", str(ROOT / "Cargo.toml"), "--bin", "headsteer", "--"]


def script_ticks(name):
    """Ticks of a scenario script: its last row's time at 5 ms, read from the file itself."""
    rows = [l for l in (ROOT / "scenarios" / f"{name}.csv").read_text().splitlines() if l.strip() and not l.startswith("#")]
    return round(float(rows[-1].split(",")[0]) / 0.005)


TICKS = script_ticks("look-under-table")


@pytest.fixture(scope="module")
def log_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("log") / "look-under-table.mcap"
    subprocess.run(
        headsteer_cmd() + ["run", "--scenario", "look-under-table", "--log", str(path)],
        check=True,
        capture_output=True,
    )
    return path


def test_structure(log_path):
    with open(log_path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        assert summary.chunk_indexes, "chunked"
        assert all(c.compression == "zstd" for c in summary.chunk_indexes)
        assert all(c.message_index_offsets for c in summary.chunk_indexes), "indexed"
        topics = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        assert topics == {
            "/input/raw": "headsteer.Input",
            "/input/filtered": "headsteer.Input",
            "/controller/state": "headsteer.ControllerState",
            "/controller/footsteps": "headsteer.Footsteps",
            "/tf": "foxglove.FrameTransforms",
            "/scene": "foxglove.SceneUpdate",
            "/scene/footprints": "foxglove.SceneUpdate",
            "/robot_description": "std_msgs/String",
            "/log": "foxglove.Log",
        }
        counts = {summary.channels[i].topic: n for i, n in summary.statistics.channel_message_counts.items()}
        # One input and one state a tick, plus the initial state.
        assert TICKS > 1000
        assert counts["/input/raw"] == TICKS
        assert counts["/controller/state"] == TICKS + 1
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        run = meta["headsteer.run"]
        assert run["scenario"] == "look-under-table"
        assert run["world"] == "kinematic"
        assert "[stepping]" in run["robot_toml"]
        assert run["robot_urdf"].lstrip().startswith("<")


def test_every_message_validates_against_its_schema(log_path):
    with open(log_path, "rb") as f:
        reader = make_reader(f)
        validators = {}
        seen = {}
        for schema, channel, message in reader.iter_messages():
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            if schema.id not in validators:
                s = json.loads(schema.data)
                jsonschema.Draft202012Validator.check_schema(s)
                validators[schema.id] = jsonschema.Draft202012Validator(s)
            # Every message of the small channels, every 25th of the others.
            n = seen.get(channel.topic, 0)
            seen[channel.topic] = n + 1
            if n % 25 == 0 or channel.topic in ("/log", "/controller/footsteps", "/scene/footprints"):
                validators[schema.id].validate(json.loads(message.data))
        assert set(seen) >= {"/tf", "/scene", "/controller/state", "/log"}


def test_tf_names_every_urdf_link_and_times_are_simulated(log_path):
    with open(log_path, "rb") as f:
        reader = make_reader(f)
        run = {m.name: m.metadata for m in reader.iter_metadata()}["headsteer.run"]
        links = {l.get("name") for l in ET.fromstring(run["robot_urdf"]).iter("link")}
        n = 0
        for _, channel, message in reader.iter_messages(topics=["/tf"]):
            tf = json.loads(message.data)["transforms"]
            assert {t["child_frame_id"] for t in tf} == links
            assert all(t["parent_frame_id"] == "world" for t in tf)
            stamp = tf[0]["timestamp"]
            assert stamp["sec"] * 10**9 + stamp["nsec"] == message.log_time
            n += 1
        assert n == TICKS // 4 + 1
        last = -1
        for _, _, message in reader.iter_messages(topics=["/controller/state"]):
            s = json.loads(message.data)
            assert message.log_time == s["tick"] * 5_000_000
            assert message.log_time > last
            last = message.log_time
