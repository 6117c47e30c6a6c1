"""Parameter sweeps (issue 18): config overrides, session records, and ``headsteer.sweep`` on
a local Ray (``num_cpus=2``) with a tiny design: 2 × 2 cells × 2 seeds × 10 s sessions in the
Rapier world (the module is built optimised, about 1 s a session)."""

import math
from pathlib import Path

import pytest

import headsteer as hs
from headsteer import sweep
from headsteer.sweep_report import cells, report

ray = pytest.importorskip("ray")
pq = pytest.importorskip("pyarrow.parquet")

DURATION = 10.0


@pytest.fixture(scope="module")
def local_ray():
    # A small object store: records are tiny, and CI containers have little /dev/shm.
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             object_store_memory=100 * 1024 * 1024)
    yield
    ray.shutdown()


def tiny_design():
    return sweep.Design.grid({"safe_radius": [0.05, 0.09], "beta": [0.0, 0.1]}, seeds=2,
                             duration=DURATION)


def without_wall_time(rows):
    return [{k: v for k, v in r.items() if k != sweep.WALL_TIME} for r in rows]


def same(a, b):
    """Records equal field by field (NaN equal to NaN)."""
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.keys() == y.keys()
        for k in x:
            if isinstance(x[k], float) and math.isnan(x[k]):
                assert isinstance(y[k], float) and math.isnan(y[k]), k
            else:
                assert x[k] == y[k], (k, x[k], y[k])


@pytest.fixture(scope="module")
def clean(local_ray, tmp_path_factory):
    """The tiny design run once on two workers."""
    out = tmp_path_factory.mktemp("clean") / "results.parquet"
    stats = sweep.run(tiny_design(), out, workers=2, progress=False)
    return out, stats, sweep.load(out)


# --- Overrides ----------------------------------------------------------------------------


@pytest.mark.parametrize("overrides, key", [
    ({"stepping": {"safe_radiuss": 0.05}}, "stepping.safe_radiuss"),
    ({"stepping": {"safe_radius": "wide"}}, "stepping.safe_radius"),
    ({"stepping": {"safe_radius": -0.01}}, "safe_radius"),
    ({"controller": {"dt": 0.0}}, "controller.dt"),
    ({"simulation": {"friction": -1.0}}, "simulation.friction"),
    ({"ik_limits": {"NO_SUCH_JOINT": {"lower": 1.0}}}, "NO_SUCH_JOINT"),
    ({"frames": {"head": "x"}}, "frames"),
    ({"stepping": 0.05}, "stepping"),
])
def test_a_bad_override_raises_config_error_naming_the_key(overrides, key):
    for make in (hs.check_config, lambda overrides: hs.Controller(overrides=overrides),
                 lambda overrides: hs.Simulation(overrides=overrides)):
        with pytest.raises(hs.ConfigError, match=key.replace(".", r"\.")):
            make(overrides=overrides)


def test_overrides_that_only_fit_together_are_checked_together():
    # Each fits alone; together the step leaves the stepper's reach (max_reach 0.32 m).
    hs.check_config(overrides={"stepping": {"alpha_x": 0.2}})
    hs.check_config(overrides={"stepping": {"alpha_y": 0.25}})
    with pytest.raises(hs.ConfigError, match="max_reach"):
        hs.check_config(overrides={"stepping": {"alpha_x": 0.2, "alpha_y": 0.25}})


def test_an_override_with_the_configs_own_value_changes_nothing():
    # The merged document is written out and parsed again: the round trip must be exact.
    a = hs.run_session(4, DURATION, world="kinematic")
    b = hs.run_session(4, DURATION, world="kinematic",
                       overrides={"stepping": {"safe_radius": 0.07, "beta_x": 0.05}})
    same([a], [b])


def test_overrides_reach_the_controller():
    # A smaller safe circle is left sooner: more steps for the same user (summed over seeds).
    small = sum(hs.run_session(s, 20.0, world="kinematic",
                               overrides={"stepping": {"safe_radius": 0.03}})["steps"]
                for s in (1, 2, 3))
    large = sum(hs.run_session(s, 20.0, world="kinematic",
                               overrides={"stepping": {"safe_radius": 0.12}})["steps"]
                for s in (1, 2, 3))
    assert small > large


def test_random_steering_and_pushes_are_the_seeds():
    a, b = hs.random_steering(7, 5.0), hs.random_steering(7, 5.0)
    assert a.shape == (1000, 6) and (a == b).all()
    assert not (a == hs.random_steering(8, 5.0)).all()
    assert abs(a).max() <= 1.0
    pushes = hs.random_pushes(7, 60.0)
    assert pushes and all(20.0 <= math.hypot(*p["force"][:2]) <= 50.0 for p in pushes)
    with pytest.raises(ValueError):
        hs.random_steering(1, -1.0)


# --- Records ------------------------------------------------------------------------------


def test_records_are_complete_and_typed(clean):
    out, stats, rows = clean
    assert stats["sessions"] == stats["ran"] == 8 and stats["skipped"] == 0
    assert len(rows) == 8 and len({r["key"] for r in rows}) == 8
    schema = pq.read_schema(out)
    types = {"int64": int, "double": float, "string": str, "bool": bool}
    for f in schema:
        for r in rows:
            v = r[f.name]
            nullable = f.name in ("fall_time_s", "fall_reason")
            if v is None:
                assert nullable, f.name
                continue
            assert isinstance(v, types[str(f.type)]), (f.name, v)
    cells_seen = {(r["param.safe_radius"], r["param.beta"]) for r in rows}
    assert cells_seen == {(0.05, 0.0), (0.05, 0.1), (0.09, 0.0), (0.09, 0.1)}
    for r in rows:
        assert r["world"] == "rapier" and r["robot"] == "hrp2c" and r["seed"] in (1, 2)
        assert r["fell"] == (r["fall_time_s"] is not None)
        if not r["fell"]:
            assert r["simulated_s"] == DURATION and r["ticks"] == 2000
        assert 0.0 <= r["head_held_fraction"] <= 1.0
        assert r["head_follow_ratio"] <= 1.0
        assert r["min_cop_margin_m"] <= 0.07 and r["max_tilt_rad"] >= 0.0
        assert r[sweep.WALL_TIME] > 0.0


def test_a_record_is_the_session_run_directly(clean):
    _, _, rows = clean
    r = next(r for r in rows if r["param.safe_radius"] == 0.05 and r["param.beta"] == 0.1
             and r["seed"] == 2)
    direct = hs.run_session(2, DURATION, overrides={
        "stepping": {"safe_radius": 0.05, "beta_x": 0.1, "beta_y": 0.1}})
    for k, v in direct.items():
        if k == "seed":
            continue
        want = r[k]
        assert (v == want) or (isinstance(v, float) and math.isnan(v) and math.isnan(want)), k


def test_the_same_design_gives_the_same_records_on_one_worker(clean, tmp_path):
    _, _, rows = clean
    out = tmp_path / "one.parquet"
    sweep.run(tiny_design(), out, workers=1, progress=False)
    same(without_wall_time(sweep.load(out)), without_wall_time(rows))


def test_a_session_that_fails_once_is_retried(clean, tmp_path, monkeypatch):
    _, _, rows = clean
    faults = tmp_path / "faults"
    faults.mkdir()
    tasks = tiny_design().tasks()
    # One raises, one kills its worker process.
    (faults / tasks[1]["key"]).write_text("raise")
    (faults / tasks[6]["key"]).write_text("exit")
    monkeypatch.setenv(sweep.FAULT_ENV, str(faults))
    out = tmp_path / "faulty.parquet"
    stats = sweep.run(tiny_design(), out, workers=2, progress=False)
    assert (faults / (tasks[1]["key"] + ".taken")).exists()
    assert (faults / (tasks[6]["key"] + ".taken")).exists()
    assert stats["ran"] == 8
    got = sweep.load(out)
    assert sorted(r["key"] for r in got) == sorted(t["key"] for t in tasks)
    same(without_wall_time(got), without_wall_time(rows))


def test_a_restart_skips_what_is_done(clean, tmp_path):
    out_clean, _, rows = clean
    table = pq.read_table(out_clean)
    kept = table.slice(0, 3)
    # Marked, to see that these three are not run again.
    wall = kept.column_names.index(sweep.WALL_TIME)
    import pyarrow as pa

    kept = kept.set_column(wall, sweep.WALL_TIME, pa.array([-1.0] * 3))
    out = tmp_path / "partial.parquet"
    pq.write_table(kept, out)
    stats = sweep.run(tiny_design(), out, workers=2, progress=False)
    assert stats["ran"] == 5 and stats["skipped"] == 3
    got = sweep.load(out)
    assert [r[sweep.WALL_TIME] for r in got[:3]] == [-1.0] * 3
    assert all(r[sweep.WALL_TIME] > 0 for r in got[3:])
    same(without_wall_time(got), without_wall_time(rows))
    # Everything done: nothing runs.
    assert sweep.run(tiny_design(), out, workers=2, progress=False)["ran"] == 0


@pytest.mark.parametrize("grid, error", [
    ({"safe_radius": [0.05, 0.09], "no_such_param": [1.0]}, hs.ConfigError),
    ({"safe_radius": [0.05, -0.09]}, hs.ConfigError),
    ({"alpha_y": [0.2, 0.1]}, hs.ConfigError),  # below sole width + margin
    ({"nosection.key": [1.0]}, ValueError),
    ({"safe_radius": [float("nan")]}, ValueError),
])
def test_a_bad_design_raises_before_any_task_starts(grid, error, tmp_path, monkeypatch):
    def no_ray():
        raise AssertionError("Ray was asked for before the design was checked")

    monkeypatch.setattr(sweep, "_ray", no_ray)
    out = tmp_path / "bad.parquet"
    with pytest.raises(error):
        sweep.run(sweep.Design.grid(grid, seeds=2, duration=DURATION), out, progress=False)
    assert not out.exists() and not Path(str(out) + ".parts").exists()


def test_the_cli_refuses_a_bad_parameter_with_one_line(tmp_path, capsys):
    code = sweep.main(["run", "--param", "safe_radius=0.05,abc", "--out",
                       str(tmp_path / "x.parquet")])
    assert code == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "safe_radius" in err[0]


# --- Designs and the report ---------------------------------------------------------------


def test_parse_param_forms():
    assert sweep.parse_param("alpha_x=0.1,0.2") == ("alpha_x", [0.1, 0.2])
    assert sweep.parse_param("safe_radius=0.03:0.12:4") == ("safe_radius",
                                                            [0.03, 0.06, 0.09, 0.12])
    assert sweep.parse_param("beta=0:0.1") == ("beta", (0.0, 0.1))
    for bad in ["safe_radius", "=1", "x=1:2:3:4", "x=1:2:0"]:
        with pytest.raises(ValueError):
            sweep.parse_param(bad)


def test_latin_hypercube_is_stratified_and_seeded():
    n = 7
    d = sweep.Design.latin_hypercube({"a": (0.0, 1.0), "b": (2.0, 4.0)}, n, seed=3, seeds=1)
    assert d.cells == sweep.Design.latin_hypercube({"a": (0.0, 1.0), "b": (2.0, 4.0)}, n,
                                                   seed=3, seeds=1).cells
    for name, (lo, hi) in {"a": (0.0, 1.0), "b": (2.0, 4.0)}.items():
        strata = sorted(int((c[name] - lo) / (hi - lo) * n) for c in d.cells)
        assert strata == list(range(n))


def test_overrides_for_names():
    assert sweep.overrides_for({"beta": 0.1, "safe_radius": 0.05}) == {
        "stepping": {"beta_x": 0.1, "beta_y": 0.1, "safe_radius": 0.05}}
    assert sweep.overrides_for({"controller.max_linear_speed": 0.2}) == {
        "controller": {"max_linear_speed": 0.2}}
    assert sweep.cell_id("hrp2c", "rapier", 10.0, True, {"a": 0.1, "b": 0.2}) == \
        sweep.cell_id("hrp2c", "rapier", 10.0, True, {"b": 0.2, "a": 0.1})


def test_report_figures_and_summary(clean, tmp_path):
    out, _, rows = clean
    summary = Path(report(out, tmp_path / "report"))
    text = summary.read_text()
    assert (tmp_path / "report" / "hrp2c_heat_safe_radius_beta.png").stat().st_size > 1000
    assert (tmp_path / "report" / "hrp2c_pareto.png").stat().st_size > 1000
    assert "Best setting" in text and "paper's values" in text
    # The cells' figures against the records, counted here independently.
    params, cs = cells(rows)
    assert params == ["safe_radius", "beta"] and len(cs) == 4
    for c in cs:
        mine = [r for r in rows if r["cell_id"] == c["cell_id"]]
        assert c["sessions"] == 2
        assert c["fall_rate"] == sum(r["fell"] for r in mine) / 2
        assert math.isclose(c["responsiveness"],
                            1 - sum(r["head_held_fraction"] for r in mine) / 2)
        assert math.isclose(c["cop_margin_mean_m"],
                            sum(r["min_cop_margin_m"] for r in mine) / 2)


def test_a_urdf_robot_sweeps_with_its_guessed_config():
    urdf = Path(__file__).resolve().parents[2] / "models" / "hrp2c" / "hrp2c.urdf"
    assert sweep.robot_files(str(urdf)) == (str(urdf), None)
    toml = urdf.with_suffix(".toml")
    assert sweep.robot_files(str(toml)) == (None, str(toml))
    design = sweep.Design.grid({"safe_radius": [0.05]}, seeds=1, duration=DURATION)
    design.robots = [str(urdf)]
    sweep.validate(design)  # the guessed config loads, the override is checked on it
    design.robots = [str(urdf.with_name("missing.urdf"))]
    with pytest.raises(ValueError, match="neither"):
        sweep.validate(design)


def test_a_robot_given_by_its_file_is_labelled_by_its_stem():
    from headsteer.sweep_report import robot_label

    assert robot_label("/x/robots/talos_reduced.urdf") == "talos_reduced"
    assert robot_label("models/g1.toml") == "g1"
    assert robot_label("hrp2c") == "hrp2c"
