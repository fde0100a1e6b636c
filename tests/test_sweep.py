"""Sweeps: the file, the expansion, the engines, and nothing lost (issue: Monte Carlo robustness)."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import airshipsim
from airshipsim.cli import main
from airshipsim.io.errors import InputError
from airshipsim.studies.spec import SEED_KEY, base_scenario, check_runs, expand, load_sweep, sample_seed
from airshipsim.studies.store import SweepFolder

TESTS = Path(__file__).resolve().parent

SMALL = """
name = "small"
scenario = "positioning-actual"
controllers = ["bs", "bsmc"]
seed = 7
chunk_size = 3

[set]
"simulation.duration" = 10.0
"simulation.diagnostics" = false

[grid]
"controller.epsilon" = [0.05, 0.2]

[random]
count = 3

[random.keys]
"wind.speed" = { uniform = [0.0, 2.0] }
"controller.model_error.mass_scale" = { log_uniform = [0.8, 1.25] }
"controller.model_error.cg_offset.2" = { normal = [0.0, 0.05] }
"""


def write(tmp_path, text, name="sweep.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_the_runs_are_controllers_times_grid_times_samples_and_paired(tmp_path):
    spec, _ = load_sweep(write(tmp_path, SMALL))
    runs = expand(spec)
    assert len(runs) == 2 * 2 * 3
    assert [r.run_id for r in runs] == list(range(12))
    by_sample = {}
    for run in runs:  # every controller and grid point meets the same sample (values and seed)
        random_part = {k: v for k, v in run.values.items() if k != "controller.epsilon"}
        by_sample.setdefault(run.sample, []).append(random_part)
    for sample, parts in by_sample.items():
        assert all(p == parts[0] for p in parts), sample
        assert parts[0][SEED_KEY] == sample_seed(7, sample)
        assert 0.0 <= parts[0]["wind.speed"] <= 2.0
        assert 0.8 <= parts[0]["controller.model_error.mass_scale"] <= 1.25
    assert len({parts[0][SEED_KEY] for parts in by_sample.values()}) == 3


def test_another_sweep_seed_draws_other_samples(tmp_path):
    a, _ = load_sweep(write(tmp_path, SMALL))
    b, _ = load_sweep(write(tmp_path, SMALL.replace("seed = 7", "seed = 8"), "b.toml"))
    assert expand(a)[0].values["wind.speed"] != expand(b)[0].values["wind.speed"]


def test_cases_and_an_explicit_seed_grid(tmp_path):
    spec, _ = load_sweep(write(tmp_path, """
        name = "cases"
        scenario = "positioning-actual"
        controllers = ["bs"]
        [grid]
        "simulation.seed" = [1, 2]
        [[cases]]
        "wind.speed" = 1.0
        [[cases]]
        "wind.speed" = 3.0
        "wind.from_deg" = 180.0
    """))
    runs = expand(spec)
    assert [(r.values["simulation.seed"], r.values["wind.speed"]) for r in runs] == [(1, 1.0), (1, 3.0), (2, 1.0),
                                                                                     (2, 3.0)]
    assert spec.varied == ["simulation.seed", "wind.speed", "wind.from_deg"]


@pytest.mark.parametrize("change, expected", [
    ('controllers = ["bs", "bsmc"]', None),
    ('controllers = ["bs", "fuzzy"]', "controller 'fuzzy'"),
    ('"wind.speed" = { uniform = [0.0, 2.0] }', None),
    ('"wind.speed" = { uniform = [2.0, 0.0] }', "low must be below high"),
    ('"wind.speed" = { uniform = [0.0, 2.0], normal = [1.0, 1.0] }', "exactly one"),
    ('"wind.speed" = { uniform = [0.0, 200.0] }', "wind.speed"),
    ('"controller.epsilon" = [0.05, 0.2]', None),
    ('"controller.epsilon" = [0.05, -0.2]', "controller.epsilon"),
    ('"controller.epsilon" = []', "without values"),
    ('"controller.epsilon" = [0.05]', None),
])
def test_a_bad_sweep_is_refused_before_anything_flies_naming_file_and_key(tmp_path, change, expected):
    key = change.split(" = ")[0]
    text = "\n".join(change if line.startswith(key + " = ") else line for line in SMALL.splitlines())
    path = write(tmp_path, text)
    if expected is None:
        spec, source = load_sweep(path)
        check_runs(spec, base_scenario(spec, source), expand(spec), source)
        return
    with pytest.raises(InputError) as error:
        spec, source = load_sweep(path)
        check_runs(spec, base_scenario(spec, source), expand(spec), source)
    assert str(path) in str(error.value) and expected in str(error.value)


def test_an_unknown_key_is_named(tmp_path):
    path = write(tmp_path, SMALL.replace('"controller.epsilon" = [0.05, 0.2]', '"controller.epsilom" = [0.05]'))
    spec, source = load_sweep(path)
    with pytest.raises(InputError, match="epsilom") as error:
        check_runs(spec, base_scenario(spec, source), expand(spec), source)
    assert str(path) in str(error.value)


def test_the_command_line_reports_a_bad_sweep_without_a_traceback(tmp_path, capsys):
    path = write(tmp_path, SMALL.replace('"wind.speed" = { uniform = [0.0, 2.0] }',
                                         '"wind.speed" = { uniform = [0.0, 200.0] }'))
    assert main(["sweep", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "wind.speed" in err and str(path) in err


@pytest.fixture(scope="module")
def small_table(tmp_path_factory):
    folder = tmp_path_factory.mktemp("small")
    spec = write(folder, SMALL)
    return spec, airshipsim.sweep(spec, out=folder / "one", workers=1, progress=False)


def test_the_table_has_one_row_per_run_with_values_status_and_metrics(small_table):
    spec_path, table = small_table
    assert list(table.run_id) == list(range(12))
    assert list(table.columns[:9]) == ["run_id", "sample", "controller", "controller.epsilon", "wind.speed",
                                       "controller.model_error.mass_scale", "controller.model_error.cg_offset.2",
                                       SEED_KEY, "status"]
    assert set(table.status) == {"completed"}
    assert np.isfinite(table.rms_distance_m).all() and (table.rms_distance_m > 0).all()
    out = spec_path.parent / "one"
    assert (out / "runs.parquet").exists() and (out / "report.html").exists() and (out / "spec.toml").exists()
    assert not list((out / "parts").glob("*"))  # compacted
    pd.testing.assert_frame_equal(pd.read_parquet(out / "runs.parquet"), table)


def test_a_run_is_the_simulation_it_names(small_table):
    """A row's metrics are those of ``simulate`` with the row's values (the rerun command's run),
    every one value for value: a sweep computes them from the loop's record, without the labelled
    result the reproduction reads them from."""
    from airshipsim.metrics.run import run_metrics

    _, table = small_table
    row = table.iloc[7]
    keys = ["controller.epsilon", "wind.speed", "controller.model_error.mass_scale", SEED_KEY]
    overrides = {k.replace(".", "__"): row[k] for k in keys}
    ds = airshipsim.simulate("positioning-actual", controller=row.controller, simulation__duration=10.0,
                             simulation__diagnostics=False, **overrides,
                             controller__model_error__cg_offset=[0.0, 0.0, row["controller.model_error.cg_offset.2"]])
    metrics = run_metrics(ds, np.asarray(ds.attrs["wrench_limits"]))
    assert metrics["rms_distance_m"] > 0
    for name, value in metrics.items():
        assert value == row[name] or (np.isnan(value) and np.isnan(row[name])), name


def test_baseline_runs_are_the_simulations_they_name():
    """The baselines fly in a worker from the kept preparation and record, as the paper's laws do:
    every metric of their rows is that of ``simulate`` and ``run_metrics``, value for value."""
    from airshipsim.metrics.run import run_metrics
    from airshipsim.studies.flights import fly_chunk
    from airshipsim.studies.spec import Random, SweepSpec

    spec = SweepSpec(name="baselines", scenario="positioning-actual", controllers=["pid", "lqr"], seed=3,
                     set={"simulation.duration": 10.0, "simulation.diagnostics": False},
                     random=Random(count=2, keys={"wind.speed": {"uniform": [0.0, 2.0]}}))
    base = base_scenario(spec, "test")
    runs = expand(spec)
    rows = pd.DataFrame(fly_chunk(base, runs))
    assert list(rows.controller) == ["pid", "lqr", "pid", "lqr"] and rows.rms_distance_m.nunique() == 4
    for run, (_, row) in zip(runs, rows.iterrows()):
        ds = airshipsim.simulate("positioning-actual", controller=run.controller, simulation__duration=10.0,
                                 simulation__diagnostics=False, wind__speed=run.values["wind.speed"],
                                 seed=run.values[SEED_KEY])
        assert row.status == ds.attrs["status"] and row.message == ds.attrs["message"]
        for name, value in run_metrics(ds, np.asarray(ds.attrs["wrench_limits"])).items():
            assert value == row[name] or (np.isnan(value) and np.isnan(row[name])), (run.controller, name)


def test_the_table_is_the_same_on_two_workers_and_on_a_dask_cluster(small_table, tmp_path):
    spec_path, table = small_table
    two = airshipsim.sweep(spec_path, out=tmp_path / "two", workers=2, progress=False, report=False)
    pd.testing.assert_frame_equal(two, table)
    cluster = airshipsim.sweep(spec_path, out=tmp_path / "dask", workers=2, scheduler="local", progress=False,
                               report=False)
    pd.testing.assert_frame_equal(cluster, table)


def test_a_folder_holding_another_sweep_is_refused_naming_what_differs_unless_forced(small_table, tmp_path):
    spec_path, table = small_table
    out = tmp_path / "out"
    airshipsim.sweep(spec_path, out=out, workers=1, progress=False, report=False)
    other = write(tmp_path, SMALL.replace('controllers = ["bs", "bsmc"]', 'controllers = ["bs"]'), "other.toml")
    with pytest.raises(InputError, match="controllers"):
        airshipsim.sweep(other, out=out, workers=1, progress=False)
    forced = airshipsim.sweep(other, out=out, workers=1, progress=False, force=True, report=False)
    assert set(forced.controller) == {"bs"} and len(forced) == 6
    with pytest.raises(InputError, match="nothing to resume"):
        airshipsim.sweep(spec_path, out=tmp_path / "empty", resume=True, progress=False)


def test_a_run_that_raises_or_diverges_is_recorded_and_the_sweep_goes_on(tmp_path):
    path = write(tmp_path, """
        name = "failing"
        scenario = "positioning-actual"
        config = "ideal"
        controllers = ["sweep_laws:raising", "sweep_laws:pushes_hard", "bsmc"]
        chunk_size = 4
        [set]
        "simulation.duration" = 5.0
        [grid]
        "wind.speed" = [0.0, 1.0]
    """)
    table = airshipsim.sweep(path, out=tmp_path / "out", workers=1, progress=False)
    raised = table[table.controller == "sweep_laws:raising"]
    assert set(raised.status) == {"error"} and raised.message.str.contains("gives up after 1 s").all()
    assert np.isnan(raised.rms_distance_m).all()
    diverged = table[table.controller == "sweep_laws:pushes_hard"]
    assert set(diverged.status) == {"diverged"} and diverged.message.str.contains("diverged at t = ").all()
    assert len(table) == 6 and set(table[table.controller == "bsmc"].status) == {"completed"}
    page = (tmp_path / "out" / "report.html").read_text()
    assert "python -c" in page and "controller=&quot;sweep_laws:raising&quot;" in page  # a user's law: Python


def test_a_compiled_law_with_a_state_starts_each_run_afresh(tmp_path):
    """A ``CompiledLaw`` named ``module:function`` whose parameters hold a state (an integral):
    each run flies its own copy, so the same seed flown again after other runs in the same
    worker gives the same row, the law's own parameters are untouched, and a run is the
    ``simulate`` of a fresh copy of the law."""
    import sweep_laws

    path = write(tmp_path, """
        name = "stateful"
        scenario = "positioning-actual"
        controllers = ["sweep_laws:integrating"]
        chunk_size = 3
        [set]
        "simulation.duration" = 8.0
        [[cases]]
        "simulation.seed" = 1
        [[cases]]
        "simulation.seed" = 2
        [[cases]]
        "simulation.seed" = 1
    """)
    table = airshipsim.sweep(path, out=tmp_path / "out", workers=1, progress=False, report=False)
    metrics = [c for c in table.columns if c.endswith(("_m", "_s", "_index"))]
    assert list(table.status) == ["completed"] * 3 and table.rms_distance_m[0] != table.rms_distance_m[1]
    pd.testing.assert_series_equal(table.loc[0, metrics], table.loc[2, metrics], check_names=False)
    assert not sweep_laws.integrating.params.integral.any()
    law = sweep_laws.integrating._replace(params=sweep_laws.IntegralParams(np.zeros(3), np.zeros(6)))
    ds = airshipsim.simulate("positioning-actual", controller=law, seed=1, simulation__duration=8.0)
    assert law.params.integral.any()  # simulate flies the law's own parameters
    from airshipsim.metrics.run import run_metrics

    assert run_metrics(ds, np.asarray(ds.attrs["wrench_limits"]))["rms_distance_m"] == table.rms_distance_m[0]


def test_a_worker_that_dies_is_replaced_and_its_runs_redone(tmp_path, monkeypatch):
    monkeypatch.setenv("AIRSHIPSIM_TEST_KILL_MARKER", str(tmp_path / "killed"))
    path = write(tmp_path, """
        name = "killer"
        scenario = "positioning-actual"
        controllers = ["sweep_laws:kills_its_worker_once", "sweep_laws:hold"]
        chunk_size = 1
        [set]
        "simulation.duration" = 2.0
        [random]
        count = 2
    """)
    table = airshipsim.sweep(path, out=tmp_path / "out", workers=2, progress=False, report=False)
    assert (tmp_path / "killed").exists()  # a worker did die
    assert list(table.status) == ["completed"] * 4


UNGUARDED = """
import airshipsim
airshipsim.sweep(SWEEP, out=OUT, workers=2, scheduler=SCHEDULER, progress=False, report=False)
"""


@pytest.mark.parametrize("scheduler, stopped", [(None, "no worker process could start"),
                                                ("local", "the LocalCluster's workers could not start")])
def test_a_script_without_the_main_guard_stops_at_once_with_the_fix(tmp_path, scheduler, stopped):
    """Each spawned worker imports the script, which starts the sweep again there: the workers
    refuse before touching the folder, and the script stops at once, naming the guard (not, on the
    process pool, four pool restarts and every run recorded as its worker died)."""
    script = tmp_path / "unguarded.py"
    script.write_text(UNGUARDED.replace("SWEEP", repr(str(write(tmp_path, SMALL))))
                      .replace("OUT", repr(str(tmp_path / "out"))).replace("SCHEDULER", repr(scheduler)))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert done.returncode != 0
    assert stopped in done.stderr
    assert "airshipsim.sweep was called while a worker process imported the main script" in done.stderr
    assert "if __name__ == \"__main__\":" in done.stderr
    assert not (tmp_path / "out" / "runs.parquet").exists()  # no table of runs whose worker died


def test_the_report_shows_distributions_success_and_rerun_commands(small_table):
    spec_path, _ = small_table
    page = (spec_path.parent / "one" / "report.html").read_text()
    assert "data:image/png;base64," in page and "Success" in page and "Worst runs" in page
    assert "airshipsim simulate positioning-actual --controller" in page and "--set simulation.seed=" in page


def test_the_bundled_robustness_sweep_is_valid_and_has_1000_runs():
    spec, source = load_sweep("robustness")
    runs = expand(spec)
    assert len(runs) == 1000 and spec.controllers == ["bs", "smc", "bsmc", "pid", "lqr"]
    check_runs(spec, base_scenario(spec, source), runs[:50], source)
    assert {"controller.model_error.mass_scale", "wind.from_deg"} <= set(spec.varied)


def _parts(folder: Path) -> int:
    return len(list((folder / "parts").glob("chunk-*.parquet")))


def test_a_sweep_killed_by_sigkill_resumes_to_the_same_table(tmp_path):
    path = write(tmp_path, SMALL.replace("count = 3", "count = 20").replace('"simulation.duration" = 10.0',
                                                                             '"simulation.duration" = 60.0'))
    whole = airshipsim.sweep(path, out=tmp_path / "whole", workers=1, progress=False, report=False)
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "airshipsim", "sweep", str(path), "--out", str(out), "--workers", "1"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while _parts(out) < 2 and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    written = _parts(out)
    assert 0 < written < 80 / 3, "the sweep was not killed part-way"
    assert not (out / "runs.parquet").exists()
    again = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    pd.testing.assert_frame_equal(pd.read_parquet(out / "runs.parquet"), whole)


def test_a_part_is_whole_or_absent(tmp_path):
    folder = SweepFolder(tmp_path)
    folder.parts.mkdir()
    (folder.parts / ".chunk-00003.partial.parquet").write_bytes(b"half")  # a killed writer's temporary
    folder.write_part(1, [{"run_id": 3, "x": 1.0}])
    assert folder.finished_chunks() == {1}
    assert pd.read_parquet(folder.part_path(1)).x.tolist() == [1.0]


def test_keep_series_writes_each_chunks_runs_and_they_match_the_table(tmp_path):
    import xarray as xr

    path = write(tmp_path, SMALL.replace("count = 3", "count = 1"))
    table = airshipsim.sweep(path, out=tmp_path / "out", workers=1, keep_series=True, progress=False, report=False)
    files = sorted((tmp_path / "out" / "series").glob("chunk-*.nc"))
    assert len(files) == 2  # 4 runs in chunks of 3
    series = xr.concat([xr.load_dataset(f) for f in files], dim="member")
    assert list(series.run_id.values) == list(table.run_id)
    distance = np.sqrt(((series.N - series.N_ref) ** 2 + (series.E - series.E_ref) ** 2
                        + (series.D - series.D_ref) ** 2).mean("time"))
    np.testing.assert_allclose(distance.values, table.rms_distance_m.values, rtol=1e-12)


@pytest.mark.parametrize("keys", [{}, {"wind.speed": {"uniform": [0.0, 3.0]}}], ids=["seeds", "winds"])
def test_runs_flown_into_one_record_give_the_rows_of_runs_flown_alone(keys):
    """Without kept series a worker flies each run into the record of the one before (of the same
    preparation, or of another one of the same size) and reads the metrics from it; every row,
    metrics included, is the one a fresh record and its labelled result give."""
    from airshipsim.studies.flights import fly_chunk, fly_run
    from airshipsim.studies.spec import Random, SweepSpec

    spec = SweepSpec(name="reuse", scenario="positioning-actual", controllers=["smc"], seed=5,
                     set={"simulation.duration": 20.0}, random=Random(count=3, keys=keys))
    base = base_scenario(spec, "test")
    runs = expand(spec)
    chunk = pd.DataFrame(fly_chunk(base, runs))
    alone = pd.DataFrame([fly_run(base, run, keep=True)[0] for run in runs])
    assert chunk.rms_distance_m.nunique() == 3  # three different flights (seeds)
    pd.testing.assert_frame_equal(chunk, alone)



def test_every_metric_has_its_unit_and_each_box_plot_says_it(tmp_path, monkeypatch):
    """The sweep report's box plots: each panel's axis in its metric's unit (from the metric's
    name: every metric of a run has one)."""
    from types import SimpleNamespace

    import pandas as pd

    from airshipsim.metrics.run import metric_unit, run_metrics
    from airshipsim.studies import report

    ds = airshipsim.simulate("positioning-actual", simulation__duration=5.0)
    units = {name: metric_unit(name) for name in run_metrics(ds, ds.attrs["wrench_limits"])}
    assert units["rms_distance_m"] == "m" and units["rise_time_s"] == "s" and units["max_airspeed_m_s"] == "m/s"
    assert units["effort_Fy"] == "N s" and units["effort_Mz"] == "N m s"
    assert units["saturation_episodes_Fy"] == "1" and units["chattering_index"] == "1"
    table = pd.DataFrame({"controller": ["bs", "smc"] * 3, "status": ["completed"] * 6,
                          "rms_distance_m": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0], "effort_Mz": [9.0, 8, 7, 6, 5, 4]})
    saved = {}
    monkeypatch.setattr(report, "save_figure", lambda fig, path: saved.setdefault("fig", fig))
    report.distributions_figure(table, SimpleNamespace(controllers=["bs", "smc"]), ["rms_distance_m", "effort_Mz"],
                                tmp_path / "d.png")
    labels = [ax.get_ylabel() for ax in saved["fig"].axes if ax.get_visible()]
    assert labels == ["m", "N m s"]


TINY = """
name = "tiny"
scenario = "positioning-actual"
config = "ideal"
controllers = {controllers}
[set]
"simulation.duration" = 2.0
"""


@pytest.mark.parametrize("law, expected", [("sweep_laws:nothing_of_that_name", "cannot import it"),
                                           ("no_such_module_anywhere:law", "cannot import it"),
                                           ("sweep_laws:KILL_MARKER", "expected a name")])
def test_a_plug_in_law_is_imported_and_checked_before_any_run(tmp_path, law, expected):
    path = write(tmp_path, TINY.format(controllers=f'["bsmc", "{law}"]'))
    with pytest.raises(InputError, match=expected) as error:
        airshipsim.sweep(path, out=tmp_path / "out", workers=1, progress=False)
    assert f"{path}: key 'controllers'" in str(error.value)
    assert not (tmp_path / "out").exists()  # refused before the folder was made


def test_the_command_exits_1_naming_how_many_runs_failed_and_the_first_message(tmp_path, capsys):
    path = write(tmp_path, TINY.format(controllers='["bsmc", "sweep_laws:raising"]'))
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--workers", "1"]) == 1
    err = [line for line in capsys.readouterr().err.splitlines() if line.startswith("airshipsim:")]  # not the bar
    assert len(err) == 1 and "1 of 2 runs failed" in err[0] and "run 1 (sweep_laws:raising)" in err[0]
    assert "gives up after 1 s" in err[0]
    assert (tmp_path / "out" / "runs.parquet").exists() and (tmp_path / "out" / "report.html").exists()


def test_a_sweep_above_the_run_limit_is_refused_before_it_is_expanded(tmp_path, monkeypatch, capsys):
    from airshipsim.studies import engine

    monkeypatch.setattr(engine, "expand", lambda spec: pytest.fail("expanded a sweep above the limit"))
    path = write(tmp_path, SMALL)
    big = write(tmp_path, SMALL.replace("count = 3", "count = 1000000").replace(
        '"controller.epsilon" = [0.05, 0.2]', '"controller.epsilon" = [0.05, 0.1, 0.2, 0.3, 0.4]'), "big.toml")
    assert main(["sweep", str(big), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"{big}: 10,000,000 runs (2 controllers x 5 values of controller.epsilon x 1000000 random samples)" in err
    assert "above the limit of 100,000" in err and "--max-runs" in err
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--max-runs", "11"]) == 2
    assert "12 runs" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def _folder_with(tmp_path, junk) -> Path:
    out = tmp_path / "out"
    out.mkdir()
    junk(out)
    return out


@pytest.mark.parametrize("junk, named, expected", [
    (lambda out: (out / "spec.toml").write_bytes(b"\x00\xff not toml"), "spec.toml", "this folder holds another sweep"),
    (lambda out: (out / "spec.toml").mkdir(), "spec.toml", "is a folder, where a sweep keeps its file"),
    (lambda out: (out / "parts").write_text("junk"), "parts", "is a file, where a sweep keeps its folder"),
    (lambda out: (out / "runs.parquet").mkdir(), "runs.parquet", "is a folder"),
    (lambda out: ((out / "parts").mkdir(), (out / "parts" / "chunk-00000.parquet").write_bytes(b"PAR1junk")),
     "parts/chunk-00000.parquet", "not a whole Parquet table"),
    (lambda out: (out / "runs.parquet").write_bytes(b"\x00" * 64), "runs.parquet", "not a whole Parquet table"),
    (lambda out: (out / ".sweep.lock").mkdir(), ".sweep.lock", "cannot open the sweep folder's lock"),
])
def test_a_sweep_folder_holding_junk_is_refused_naming_the_file(tmp_path, capsys, junk, named, expected):
    path = write(tmp_path, TINY.format(controllers='["bsmc"]'))
    out = _folder_with(tmp_path, junk)
    before = sorted(p.name for p in out.rglob("*"))
    assert main(["sweep", str(path), "--out", str(out), "--workers", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert f"{out / named}" in err and expected in err and "Traceback" not in err
    assert sorted(p.name for p in out.rglob("*")) == before


def test_a_second_sweep_into_a_folder_in_use_is_refused(tmp_path):
    path = write(tmp_path, TINY.format(controllers='["bsmc"]'))
    (tmp_path / "out").mkdir()
    with SweepFolder(tmp_path / "out").locked():  # a sweep running there (the lock is per open file)
        with pytest.raises(InputError, match=f"another sweep is running into this folder \\(process {os.getpid()}\\)"):
            airshipsim.sweep(path, out=tmp_path / "out", workers=1, progress=False)
    assert not (tmp_path / "out" / "runs.parquet").exists()
    assert len(airshipsim.sweep(path, out=tmp_path / "out", workers=1, progress=False, report=False)) == 1
    assert not (tmp_path / "out" / ".sweep.lock").exists()  # there while a sweep runs


def test_resume_and_force_together_are_refused(tmp_path):
    with pytest.raises(InputError, match="contradict each other"):
        airshipsim.sweep(write(tmp_path, TINY.format(controllers='["bsmc"]')), out=tmp_path / "out", resume=True,
                         force=True)


def test_the_rerun_command_of_a_users_law_survives_the_shell(tmp_path):
    """A scenario path with a space and a quote: the rerun command splits back into
    ``python -c CODE`` and CODE is the Python call with the law's name."""
    import ast
    import shlex

    from airshipsim.studies.report import rerun_command

    scenario = tmp_path / "it's a scenario.toml"
    spec = load_sweep(write(tmp_path, TINY.format(controllers='["sweep_laws:hold"]')))[0]
    spec = spec.model_copy(update={"scenario": str(scenario)})
    row = pd.Series({"controller": "sweep_laws:hold", SEED_KEY: 7, "run_id": 0})
    words = shlex.split(rerun_command(spec, row))
    assert words[:2] == ["python", "-c"] and len(words) == 3
    call = ast.parse(words[2]).body[1].value
    assert ast.literal_eval(call.args[0]) == str(scenario)
    assert {k.arg: ast.literal_eval(k.value) for k in call.keywords}["controller"] == "sweep_laws:hold"
