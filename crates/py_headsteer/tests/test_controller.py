"""The composed controller from Python: the scenarios, determinism, refused input, errors."""

from pathlib import Path

import numpy as np
import pytest

import headsteer as hs


def test_scenarios_are_the_papers_three():
    assert hs.scenarios() == ["turn-on-spot", "find-hidden-object", "look-under-table"]
    cmds = hs.scenario("look-under-table")
    assert cmds.dtype == np.float64 and cmds.ndim == 2 and cmds.shape[1] == 6
    assert np.abs(cmds).max() <= 1.0
    assert cmds[:, 2].min() < -0.5  # the head goes down
    with pytest.raises(hs.ScenarioError, match="unknown scenario"):
        hs.scenario("no-such-scenario")


def test_run_lowers_the_body_like_the_rust_test():
    ctl = hs.Controller()
    out = ctl.run(hs.scenario("look-under-table"))
    t = len(out["t"])
    assert out["q"].shape == (t, len(ctl.joint_names)) and out["base"].shape == (t, 4, 4)
    assert out["com"].shape == (t, 3) and out["zmp"].shape == (t, 2)
    assert out["com"][0, 2] - out["com"][:, 2].min() >= 0.12  # the pass mark of issue 6
    assert np.allclose(out["t"], ctl.dt * np.arange(1, t + 1))
    names = out["phase_names"]
    assert names[0] == "steering" and set(out["phase"]) <= set(range(len(names)))
    assert out["footsteps"].shape[1] == 4 and len(out["footsteps"]) == out["steps"][-1]
    assert not out["refused"].any()


def test_same_commands_same_states():
    cmds = hs.scenario("look-under-table")[:1500]
    a, b = hs.Controller().run(cmds), hs.Controller().run(cmds)
    for key in ["q", "base", "head", "com", "zmp"]:
        assert np.array_equal(a[key], b[key])
    # tick and run agree, bit for bit.
    c = hs.Controller()
    for row in cmds[:300]:
        s = c.tick(row)
    assert np.array_equal(s["q"], a["q"][299]) and s["t"] == a["t"][299]


def test_bad_commands_are_refused_and_the_robot_stands():
    ctl = hs.Controller()
    start = ctl.state()
    for bad in ([np.nan, 0, 0, 0, 0, 0], [0, 0, 3.0, 0, 0, 0], [0, 0, 0, 0, np.inf, 0]):
        s = ctl.tick(np.array(bad, dtype=np.float64))
        assert s["refused"]
    assert np.all(np.isfinite(s["q"]))
    assert np.abs(s["com"] - start["com"]).max() < 1e-3
    assert [e["kind"] for e in s["events"]] == ["command_refused"]
    assert s["events"][0]["message"] == "command refused: axis pitch is inf"
    with pytest.raises(ValueError, match=r"\(6,\)"):
        ctl.tick(np.zeros(5))
    with pytest.raises(TypeError):
        ctl.tick(np.zeros(6, dtype=np.float32))
    with pytest.raises(ValueError, match=r"\(T, 6\)"):
        ctl.run(np.zeros((10, 5)))


def test_config_errors(tmp_path):
    with pytest.raises(hs.ModelError):
        hs.Controller(model="no-such-robot.urdf")
    # A URDF alone: the config `headsteer robot init` guesses (on hrp2c: its own feet).
    from conftest import HRP2C_URDF

    guessed = hs.Controller(model=str(HRP2C_URDF)).state()
    builtin = hs.Controller().state()
    assert guessed["q"].shape == builtin["q"].shape
    assert np.allclose(guessed["com"], builtin["com"], atol=5e-3)
    arm = tmp_path / "arm.urdf"
    arm.write_text(
        '<robot name="arm"><link name="a"><inertial><mass value="1"/>'
        '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>'
    )
    with pytest.raises(hs.ConfigError, match="no humanoid found"):
        hs.Controller(model=str(arm))
    bad = tmp_path / "robot.toml"
    bad.write_text('name = "x"\n')
    with pytest.raises(hs.ConfigError):
        hs.Controller(config=str(bad))


def test_run_records_a_log_that_read_log_reads_back(tmp_path):
    path = tmp_path / "run.mcap"
    cmds = hs.scenario("look-under-table")[:1200]
    ctl = hs.Controller()
    out = ctl.run(cmds, log=str(path), name="under-table-start")
    log = hs.read_log(str(path))
    assert log["meta"]["scenario"] == "under-table-start" and log["meta"]["world"] == "kinematic"
    assert log["meta"]["dt"] == 0.005 and log["meta"]["joint_names"] == ctl.joint_names
    st = log["state"]
    # One state per tick plus the initial one; the logged values are the run's, bit for bit.
    assert st["q"].shape == (len(cmds) + 1, len(ctl.joint_names))
    assert np.array_equal(st["q"][1:], out["q"]) and np.array_equal(st["com"][1:], out["com"])
    assert np.array_equal(st["t"][1:], out["t"])
    assert np.allclose(st["base"][1:], out["base"], atol=1e-12)
    assert np.array_equal(log["input_raw"]["axes"], cmds)
    assert log["input_filtered"]["axes"].shape == cmds.shape
    assert st["phase"][0] == "steering" and len(log["log"]) >= 1
    assert log["sim"] == {}
    with pytest.raises(hs.HeadsteerError):
        hs.read_log(str(tmp_path / "missing.mcap"))
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(path.read_bytes()[:1000])
    with pytest.raises(hs.HeadsteerError):
        hs.read_log(str(bad))


def test_run_reports_the_touchdowns_the_footsteps_show():
    out = hs.Controller().run(hs.scenario("turn-on-spot"))
    downs = [e for e in out["events"] if e["kind"] == "touchdown"]
    assert len(downs) == len(out["footsteps"]) == out["steps"][-1] > 0
    # Each touchdown's tick is where the step count goes up (a second route to the same fact).
    rises = np.flatnonzero(np.diff(np.concatenate([[0], out["steps"]])) > 0)
    assert [e["tick"] for e in downs] == list(rises)
    assert all(e["t"] == out["t"][e["tick"]] for e in downs)
    assert downs[0]["message"].startswith("step 1: ")


def test_a_log_draws_the_robots_mesh_visuals_on_scene_robot(tmp_path):
    # Unitree G1 from example-robot-data (a test dependency): its visuals are meshes, which
    # Foxglove cannot fetch by `package://`; the log carries each as its hull on its link.
    import json
    import sysconfig
    import xml.etree.ElementTree as ET

    import mcap.reader

    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data"
    urdf = share / "robots/g1_description/urdf/g1_29dof_rev_1_0.urdf"
    visuals = [
        link.get("name")
        for link in ET.parse(urdf).getroot().iter("link")
        for v in link.findall("visual")
        if v.find("geometry/mesh") is not None
    ]

    def scene_robot(path):
        with open(path, "rb") as f:
            reader = mcap.reader.make_reader(f)
            return [json.loads(m.data) for _, _, m in reader.iter_messages(topics=["/scene/robot"])]

    g1 = tmp_path / "g1.mcap"
    hs.Controller(model=str(urdf)).run(np.zeros((10, 6)), log=str(g1))
    (msg,) = scene_robot(g1)
    assert [e["frame_id"] for e in msg["entities"]] == visuals
    assert all(len(e["triangles"][0]["indices"]) >= 12 for e in msg["entities"])  # a solid
    sim = tmp_path / "sim.mcap"
    hs.Simulation(model=str(urdf)).run(np.zeros((10, 6)), log=str(sim))
    assert [e["frame_id"] for e in scene_robot(sim)[0]["entities"]] == visuals
    # hrp2c's visuals are primitives (Foxglove draws them from the URDF): no such channel.
    plain = tmp_path / "hrp2c.mcap"
    hs.Controller().run(np.zeros((10, 6)), log=str(plain))
    assert scene_robot(plain) == []
