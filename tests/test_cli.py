"""The command line: help, version, the modes job."""

import csv
import subprocess
import sys

import pytest

import airshipsim
from airshipsim.cli import main


def test_help_and_version(capsys):
    assert main(["--help"]) == 0 and "modes" in capsys.readouterr().out
    assert main(["--version"]) == 0 and airshipsim.__version__ in capsys.readouterr().out


def test_the_installed_command_answers(tmp_path):
    run = subprocess.run([sys.executable, "-m", "airshipsim.cli", "--version"], capture_output=True, text=True)
    assert run.returncode == 0 and airshipsim.__version__ in run.stdout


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
