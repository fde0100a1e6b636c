"""The command line: help, version, the modes job."""

import csv
import subprocess
import sys
from pathlib import Path

import pytest

import airshipsim
from airshipsim.cli import main


def test_help_and_version(capsys):
    assert main(["--help"]) == 0 and "modes" in capsys.readouterr().out
    assert main(["--version"]) == 0 and airshipsim.__version__ in capsys.readouterr().out


def test_the_installed_command_answers(tmp_path):
    script = Path(sys.executable).with_name("airshipsim")  # the console script of pyproject's [project.scripts]
    for command in ([sys.executable, "-m", "airshipsim"], *([[str(script)]] if script.exists() else [])):
        run = subprocess.run([*command, "--version"], capture_output=True, text=True)
        assert run.returncode == 0 and airshipsim.__version__ in run.stdout, command


def test_simulate_ends_with_the_numbers_a_user_compares(tmp_path, capsys):
    """Status, RMS and largest distance to the reference, when the target's circle is reached, and
    each saturated axis's time and episodes: a line each, as run_metrics computes them."""
    out = tmp_path / "run.nc"
    assert main(["simulate", "positioning-actual", "--controller", "smc", "--set", "simulation.duration=60",
                 "--out", str(out), "--precision", "float64"]) == 0
    text = capsys.readouterr().out
    from airshipsim.metrics.run import run_metrics
    from airshipsim.sim.files import open_result

    metrics = run_metrics(open_result(out), open_result(out).attrs["wrench_limits"])
    assert f"distance to the reference: RMS {metrics['rms_distance_m']:.2f} m, largest " in text
    assert "reaches the 2.5 m circle at" in text or "never reaches the 2.5 m circle" in text
    assert f"Fy {metrics['saturated_Fy_s']:.1f} s in {metrics['saturation_episodes_Fy']} episodes" in text


def test_modes_writes_a_table_and_a_plot(tmp_path):
    assert main(["modes", "--out", str(tmp_path), "--step", "7.5"]) == 0
    rows = list(csv.DictReader(open(tmp_path / "modes.csv")))
    assert {r["airspeed_m_s"] for r in rows} == {"0.0", "7.5", "15.0"}
    assert any(r["mode"] == "roll pendulum" for r in rows)
    assert (tmp_path / "modes.png").stat().st_size > 10_000


def test_coefficient_table_csv_has_every_part_and_angle_and_the_symmetries(tmp_path, capsys):
    """``airship --coefficients --out``: hull, fins and total at every (alpha, beta) of -20..20 deg
    every 2 deg; the '+' airship is symmetric (C_Y odd in beta, C_Z odd in alpha) and total = hull + fins."""
    from airshipsim.cli import main

    out = tmp_path / "coefficients.csv"
    assert main(["airship", "--coefficients", "--airspeed", "8", "--out", str(out)]) == 0
    assert "forces on qbar V^(2/3)" in capsys.readouterr().out
    rows = list(csv.DictReader(open(out)))
    assert list(rows[0]) == ["part", "alpha_deg", "beta_deg", "CX", "CY", "CZ", "Cl", "Cm", "Cn"]
    assert len(rows) == 3 * 21 * 21
    table = {(r["part"], float(r["alpha_deg"]), float(r["beta_deg"])): r for r in rows}
    for a in (4.0, 12.0):
        assert float(table["total", a, 0.0]["CZ"]) == -float(table["total", -a, 0.0]["CZ"])
        assert float(table["total", 0.0, a]["CY"]) == -float(table["total", 0.0, -a]["CY"])
        for c in ("CX", "CY", "CZ", "Cm", "Cn"):
            hull, fins = float(table["hull", a, 6.0][c]), float(table["fins", a, 6.0][c])
            assert float(table["total", a, 6.0][c]) == pytest.approx(hull + fins, abs=1e-12)
    assert main(["airship", "--coefficients", "--airspeed", "0"]) == 2


def test_the_package_and_the_command_line_import_lazily():
    """``import airshipsim`` and the CLI's parser load no Numba, SciPy or python-control (so
    ``airshipsim --help`` answers at once); using a public name loads what it needs."""
    code = ("import sys, airshipsim, airshipsim.cli; airshipsim.cli.build_parser(); "
            "heavy = {'numba', 'scipy', 'control', 'xarray', 'matplotlib'} & set(sys.modules); "
            "assert not heavy, heavy; airshipsim.simulate; assert 'numba' in sys.modules; "
            "assert airshipsim.sim.scenario.bundled_scenarios()")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_plot_all_writes_every_kind_beside_the_result(tmp_path, capsys):
    from airshipsim.plots.run import FIGURES
    from airshipsim.sim.files import save_result

    result = tmp_path / "run.nc"
    save_result(airshipsim.simulate("positioning-actual", simulation__duration=5.0), result)
    assert main(["plot", str(result), "--kind", "all"]) == 0
    for kind in FIGURES:
        assert (tmp_path / f"run-{kind}.png").stat().st_size > 5_000, kind
    assert main(["plot", str(result), "--kind", "all", "--out", str(tmp_path / "fig.pdf")]) == 0
    assert all((tmp_path / f"fig-{kind}.pdf").exists() for kind in FIGURES)


def test_airship_envelope_prints_and_writes_the_reach_beside_the_papers_limits(tmp_path, capsys):
    """``airship --envelope``: one row per airspeed and axis, Fy zero at hover, the CSV equal to
    the library's envelope."""
    from airshipsim.analysis.envelope import wrench_envelope

    out = tmp_path / "envelope.csv"
    assert main(["airship", "--envelope", "--airspeed", "0", "5", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "lateral thrust source" in text and "Fy" in text
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 12 and rows[1]["axis"] == "Fy" and float(rows[1]["alone"]) == 0.0
    expected = wrench_envelope([0.0, 5.0])
    assert [float(r["allocation"]) for r in rows] == pytest.approx([r["allocation"] for r in expected], rel=1e-12)


def test_the_scenario_list_cuts_descriptions_at_a_word(capsys):
    from airshipsim.sim.scenario import bundled_scenarios, load_scenario

    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.splitlines()
    for name, path in bundled_scenarios().items():
        line = next(text for text in lines if text.startswith(name))
        summary = line[28:]
        words = " ".join(load_scenario(path).description.split()).split()
        shown = summary.removesuffix(" ...").split()
        assert len(summary) <= 100 and shown == words[:len(shown)], (name, summary)


def test_a_reader_that_closes_the_pipe_ends_the_command_quietly():
    """``airshipsim scenarios | head -1``: the command's next write finds the pipe closed; exit 141
    (128 + SIGPIPE, as the shell reports it), and no traceback."""
    process = subprocess.Popen([sys.executable, "-m", "airshipsim", "scenarios"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    process.stdout.close()  # before the command writes a line
    err = process.stderr.read()
    assert process.wait(timeout=60) == 141 and err == ""
