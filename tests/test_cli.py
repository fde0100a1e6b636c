"""The command line: help, version, the modes job."""

import csv
import subprocess
import sys

import airshipsim


def _run(*args):
    return subprocess.run([sys.executable, "-m", "airshipsim.cli", *args], capture_output=True, text=True)


def test_help_and_version():
    assert "modes" in _run("--help").stdout
    version = _run("--version")
    assert version.returncode == 0 and airshipsim.__version__ in version.stdout


def test_modes_writes_a_table_and_a_plot(tmp_path):
    run = _run("modes", "--out", str(tmp_path), "--step", "7.5")
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader(open(tmp_path / "modes.csv")))
    assert {r["airspeed_m_s"] for r in rows} == {"0.0", "7.5", "15.0"}
    assert any(r["mode"] == "roll pendulum" for r in rows)
    assert (tmp_path / "modes.png").stat().st_size > 10_000
