"""The controller in the Rapier world from Python: standing statics, a push forward, scenes,
determinism, logs, refused input and errors.

The physics is checked against what does not depend on Rapier: a robot at rest carries its
weight (the URDF's total mass times g) on its feet and its centre of pressure lies under its
centre of mass; the combined CoP is the force-weighted mean of the feet's; the controller
inside the loop is open loop, so its plan equals the kinematic ``Controller``'s, bit for bit.
"""


import numpy as np
import pytest

import headsteer as hs
from conftest import runs_alongside

G = 9.81
DT = 0.005
T_STAND = 400  # 2 s
# Head forward at full rate for 1 s, then no input for 6 s: the stepper stops the head,
# straightens the body, steps (about 2.5 s to 4 s) and shifts the CoM over the new support.
PUSH = np.zeros((1400, 6))
PUSH[:200, 0] = 1.0

ARRAY_KEYS = [
    "t", "command", "q", "q_command", "base", "com", "com_planned", "zmp_planned", "cop",
    "cop_left", "cop_right", "force_left", "force_right", "contact", "cop_margin", "steps",
    "phase", "refused", "fallen",
]


@pytest.fixture(scope="module")
def standing():
    sim = hs.Simulation()
    return sim, sim.run(np.zeros((T_STAND, 6)))


@pytest.fixture(scope="module")
def pushed():
    sim = hs.Simulation()
    return sim, sim.run(PUSH)


def same(a, b):
    """Bit-identical results (NaN where NaN)."""
    assert a.keys() == b.keys()
    for k in a:
        if isinstance(a[k], np.ndarray):
            assert a[k].dtype == b[k].dtype and a[k].shape == b[k].shape, k
            eq_nan = a[k].dtype.kind == "f"
            assert np.array_equal(a[k], b[k], equal_nan=eq_nan), k
        else:
            assert a[k] == b[k], k


def test_shapes_and_time(standing):
    sim, out = standing
    t, nq = T_STAND, len(sim.joint_names)
    assert nq == hs.RobotModel.builtin().nq
    shapes = {
        "t": (t,), "command": (t, 6), "q": (t, nq), "q_command": (t, nq), "base": (t, 4, 4),
        "com": (t, 3), "com_planned": (t, 3), "zmp_planned": (t, 2), "cop": (t, 2),
        "cop_left": (t, 2), "cop_right": (t, 2), "force_left": (t, 3), "force_right": (t, 3),
        "contact": (t, 2), "cop_margin": (t,), "steps": (t,), "phase": (t,), "refused": (t,),
        "fallen": (t,),
    }
    for k, s in shapes.items():
        assert out[k].shape == s, k
    assert set(out) == set(shapes) | {"phase_names", "fell", "fall_time", "fall_reason", "events"}
    assert out["contact"].dtype == np.bool_ and out["steps"].dtype == np.int64
    assert sim.dt == DT and sim.scene == "empty" and sim.target is None and sim.props == []
    assert np.allclose(out["t"], DT * np.arange(1, t + 1), atol=1e-9)
    assert sim.time == pytest.approx(out["t"][-1])


def test_standing_still_does_not_fall(standing):
    sim, out = standing
    assert out["fell"] is False and out["fall_time"] is None and out["fall_reason"] is None
    assert sim.fall is None and not out["fallen"].any()
    assert out["contact"].all() and (out["steps"] == 0).all() and not out["refused"].any()
    # The measured base stays where half-sitting puts it.
    _, base0 = hs.RobotModel.builtin().half_sitting()
    assert np.abs(out["base"][-1][:3, 3] - base0[:3, 3]).max() < 0.01
    r = out["base"][-1][:3, :3]
    assert np.allclose(r.T @ r, np.eye(3), atol=1e-5) and np.arccos(np.clip(r[2, 2], -1, 1)) < 0.02


def test_standing_weight_is_on_the_feet(standing):
    sim, out = standing
    mass = hs.RobotModel.builtin().total_mass  # from the URDF, not from Rapier
    assert sim.total_mass == pytest.approx(mass, rel=1e-4)
    fz = out["force_left"][:, 2] + out["force_right"][:, 2]
    late = slice(T_STAND // 2, None)  # the last second, transients gone
    assert np.mean(fz[late]) == pytest.approx(mass * G, rel=1e-3)
    assert np.abs(fz[late] / (mass * G) - 1).max() < 0.01  # at every tick, not just on average
    # No horizontal force at rest on flat ground (friction balances nothing).
    fxy = out["force_left"][late, :2] + out["force_right"][late, :2]
    assert np.abs(fxy.mean(axis=0)).max() < 0.01 * mass * G
    # Half-sitting is left-right symmetric: each foot carries half the weight.
    share = out["force_left"][late, 2] / fz[late]
    assert np.abs(share - 0.5).max() < 0.05


def test_standing_cop_is_under_the_com_and_inside_the_feet(standing):
    _, out = standing
    assert np.isfinite(out["cop"]).all()
    # At rest the ground's resultant passes through the CoM: CoP = CoM ground projection.
    late = slice(T_STAND // 2, None)
    err = np.linalg.norm(out["cop"][late] - out["com"][late, :2], axis=1)
    assert err.max() < 0.005
    # Inside the support polygon of the two feet at every tick, with margin.
    assert (out["cop_margin"] > 0.01).all()
    # The combined CoP is the normal-force-weighted mean of the two feet's.
    fl, fr = out["force_left"][:, 2:], out["force_right"][:, 2:]
    mean = (fl * out["cop_left"] + fr * out["cop_right"]) / (fl + fr)
    assert np.abs(out["cop"] - mean).max() < 1e-9
    # Left foot on the left (y > 0), the combined CoP between them.
    assert (out["cop_left"][:, 1] > out["cop"][:, 1]).all()
    assert (out["cop"][:, 1] > out["cop_right"][:, 1]).all()


def test_a_push_forward_makes_it_step_without_falling(pushed):
    sim, out = pushed
    assert out["fell"] is False and sim.fall is None
    assert out["steps"][-1] > 0
    stepping = out["phase_names"].index("stepping")
    assert (out["phase"] == stepping).any()
    # Single support happened (a foot in the air), and the CoP never left the support polygon.
    assert (out["contact"].sum(axis=1) == 1).any()
    assert (out["cop_margin"] > 0).all()
    # The measured robot follows the plan to a few centimetres...
    assert np.abs(out["com"] - out["com_planned"]).max() < 0.03
    # ...and ends standing over the middle of its feet: the left one where it started, the
    # right one where the controller placed it (one step forward), both on the ground.
    (step,) = hs.Controller().run(PUSH)["footsteps"]
    assert step[0] == 1 and step[1] > 0.1  # right foot, forward
    model = hs.RobotModel.builtin()
    q0, base0 = model.half_sitting()
    left = model.frame_pose(model.config_frames["left_sole"], q0, base0)[:2, 3]
    middle = (left + step[1:3]) / 2
    assert out["contact"][-1].all()
    assert np.linalg.norm(out["com"][-1, :2] - middle) < 0.01
    assert np.linalg.norm(out["cop"][-1] - middle) < 0.01


def test_the_controller_in_the_loop_is_the_kinematic_one(pushed):
    # Open loop: the controller never sees the measurement, so its plan is Controller.run's.
    _, out = pushed
    ref = hs.Controller().run(PUSH)
    assert np.array_equal(out["com_planned"], ref["com"])
    assert np.array_equal(out["zmp_planned"], ref["zmp"])
    assert np.array_equal(out["steps"], ref["steps"]) and np.array_equal(out["phase"], ref["phase"])
    # The same events, at the same ticks, and a touchdown where the step count goes up.
    assert out["events"] == ref["events"]
    downs = [e["tick"] for e in out["events"] if e["kind"] == "touchdown"]
    assert downs and downs == list(np.flatnonzero(np.diff(out["steps"]) > 0) + 1)
    # What goes to the world is the controller's joints plus small stabilizer offsets.
    assert np.abs(out["q_command"] - ref["q"]).max() < 0.2


def test_same_commands_same_arrays():
    cmds = PUSH[:300]
    a, b = hs.Simulation().run(cmds), hs.Simulation().run(cmds)
    same(a, b)
    # Two calls continue where the first left off: the same as one call.
    c = hs.Simulation()
    first, second = c.run(cmds[:120]), c.run(cmds[120:])
    for k in ARRAY_KEYS:
        joined = np.concatenate([first[k], second[k]])
        assert np.array_equal(joined, a[k], equal_nan=joined.dtype.kind == "f"), k
    # tick is run's row.
    d = hs.Simulation()
    for row in cmds[:50]:
        s = d.tick(row)
    assert np.array_equal(s["q"], a["q"][49]) and np.array_equal(s["base"], a["base"][49])
    assert s["t"] == a["t"][49] and s["steps"] == a["steps"][49] and s["fell"] is False


def test_bad_input_raises_and_leaves_the_simulation_usable():
    sim = hs.Simulation()
    sim.run(np.zeros((20, 6)))
    t0 = sim.time
    with pytest.raises(ValueError, match=r"\(T, 6\)"):
        sim.run(np.zeros((10, 5)))
    with pytest.raises(ValueError, match=r"\(T, 6\)"):
        sim.run(np.zeros((0, 6)))
    with pytest.raises(ValueError, match=r"\(T, 6\)"):
        sim.run(np.zeros(6))
    with pytest.raises(TypeError, match="float64"):
        sim.run(np.zeros((10, 6), dtype=np.float32))
    with pytest.raises(TypeError):
        sim.run("forward")
    with pytest.raises(ValueError, match=r"\(6,\)"):
        sim.tick(np.zeros(7))
    assert sim.time == t0  # nothing ran
    # Non-finite or out-of-range commands are refused by the controller, as in Controller:
    # treated as no input, and the robot keeps standing.
    bad = np.zeros((40, 6))
    bad[5] = np.nan
    bad[10, 3] = np.inf
    bad[15, 2] = 3.0
    out = sim.run(bad)
    assert out["refused"][[5, 10, 15]].all() and out["refused"].sum() == 3
    assert not out["fell"] and np.isfinite(out["q"]).all() and (out["steps"] == 0).all()
    # Fortran order and lists are accepted; still standing.
    out = sim.run(np.asfortranarray(np.zeros((20, 6))))
    out = sim.run([[0.0] * 6] * 20)
    assert sim.time == pytest.approx(t0 + 0.4) and not out["fell"]


def test_config_and_scene_errors(tmp_path):
    with pytest.raises(hs.ConfigError, match="unknown scene"):
        hs.Simulation(scene="no-such-room")
    with pytest.raises(hs.ModelError):
        hs.Simulation(model="no-such-robot.urdf")
    bad = tmp_path / "robot.toml"
    bad.write_text('name = "x"\n')
    with pytest.raises(hs.ConfigError):
        hs.Simulation(config=str(bad))
    assert issubclass(hs.SimulationError, hs.HeadsteerError)


@pytest.mark.parametrize(
    "scene, props",
    [
        ("hidden-object", {"screen", "object", "stand"}),
        ("find-hidden-object", {"screen", "object", "stand"}),
        ("under-table", {"table", "object"}),
        ("look-under-table", {"table", "object"}),
        ("turn-on-spot", set()),
    ],
)
def test_scenes(scene, props):
    sim = hs.Simulation(scene=scene)
    assert sim.scene == scene and props <= set(sim.props)
    out = sim.run(np.zeros((20, 6)))
    if "object" in props:
        assert sim.target == "object"
        # From half-sitting the screen, or the table top, hides the object (the scenes' design).
        assert out["object_visible"].dtype == np.bool_ and not out["object_visible"].any()
    else:
        assert sim.target is None and "object_visible" not in out and sim.props == []


def test_looking_under_the_table_sees_the_object():
    # The paper's scenario in its scene: the head goes down until the object shows.
    cmds = hs.scenario("look-under-table")
    sim = hs.Simulation(scene="look-under-table")
    out = sim.run(cmds)
    # Issue 7's pass marks in Rapier: no fall, the measured CoP inside the support polygon at
    # every tick, the CoM lowered by 0.12 m or more.
    assert not out["fell"] and (out["cop_margin"] > 0).all()
    assert out["com"][0, 2] - out["com"][:, 2].min() >= 0.12
    seen = out["object_visible"]
    assert not seen[0] and seen.any()
    # Seen only once the body is lowered: the CoM is at least 5 cm down when it first shows.
    first = np.argmax(seen)
    assert out["com"][0, 2] - out["com"][first, 2] > 0.05


def test_run_with_a_log(tmp_path):
    path = tmp_path / "sim.mcap"
    cmds = PUSH[:200]
    out = hs.Simulation().run(cmds, log=str(path), name="push")
    same(out, hs.Simulation().run(cmds))  # logging changes nothing
    log = hs.read_log(str(path))
    assert log["meta"]["world"] == "rapier" and log["meta"]["scenario"] == "push"
    assert log["meta"]["scene"] == "empty"  # recorded, so that `headsteer replay` rebuilds it
    sim = log["sim"]
    assert sim["q"].shape == out["q"].shape and np.allclose(sim["t"], out["t"])
    assert np.array_equal(sim["cop"], out["cop"], equal_nan=True)
    assert np.array_equal(sim["fell"], out["fallen"])
    sim = hs.Simulation()
    with pytest.raises(hs.HeadsteerError, match="directory"):
        sim.run(cmds, log=str(tmp_path))  # a directory, not a file
    assert sim.time == 0.0  # nothing ran
    same(sim.run(cmds), out)


def test_run_releases_the_gil(no_forced_switches):
    sim = hs.Simulation()
    cmds = np.zeros((100, 6))
    assert any(runs_alongside(lambda: sim.run(cmds)) for _ in range(3))


def magenta(img):
    """Pixels of the object's colour (230, 40, 200), flat-shaded: red and blue high, green low."""
    r, g, b = (img[..., k].astype(int) for k in range(3))
    return (r > 2 * g + 40) & (b > 2 * g + 30)


def test_the_head_camera_image_agrees_with_the_visibility_check(tmp_path):
    # Two methods: the world's visibility test of the object (frustum and occluders, on its
    # corners) and the ray-cast image. Under the table the object is hidden at the start and
    # shows once the body is lowered: the image has its colour exactly then.
    cmds = hs.scenario("look-under-table")
    probe = hs.Simulation(scene="look-under-table")
    seen = probe.run(cmds)["object_visible"]
    first = int(np.argmax(seen))
    assert not seen[0] and seen[first]

    sim = hs.Simulation(scene="look-under-table")
    start = sim.camera_image()
    assert start.shape == (120, 160, 3) and start.dtype == np.uint8
    assert magenta(start).sum() == 0
    assert np.array_equal(start, sim.camera_image())  # deterministic
    # Sky (blue above red) at the top row; the table in front (brown: red above blue) at the
    # bottom row.
    assert (start[0, :, 2] > start[0, :, 0]).all()
    assert (start[-1, :, 0] > start[-1, :, 2]).all()
    sim.run(cmds[: first + 40])
    later = sim.camera_image(320, 240)
    assert later.shape == (240, 320, 3)
    assert magenta(later).sum() > 20, magenta(later).sum()
    with pytest.raises(hs.ConfigError):
        sim.camera_image(0, 120)


def test_a_camera_simulation_logs_the_head_camera(tmp_path):
    import mcap.reader

    path = tmp_path / "camera.mcap"
    sim = hs.Simulation(scene="hidden-object", camera=True)
    plain = hs.Simulation(scene="hidden-object")
    cmds = np.zeros((60, 6))
    same(sim.run(cmds, log=str(path)), plain.run(cmds))  # images change no physics
    with open(path, "rb") as f:
        images = [
            (m.log_time, len(m.data))
            for _, ch, m in mcap.reader.make_reader(f).iter_messages()
            if ch.topic == "/camera/head/image"
        ]
    # 10 Hz of sim time over 0.3 s: ticks 0, 20, 40, 60.
    assert [t for t, _ in images] == [0, 100_000_000, 200_000_000, 300_000_000]
    # Each holds 160 x 120 x 3 bytes in base64 (4/3 of it), in JSON.
    assert all(n > 160 * 120 * 4 for _, n in images)
