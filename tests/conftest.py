import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from airshipsim.model.airship import load_airship


@pytest.fixture(scope="session")
def airship():
    return load_airship()


@pytest.fixture(scope="session")
def P(airship):
    return airship.plant()


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


@pytest.fixture(scope="session")
def quick(tmp_path_factory):
    """``airshipsim reproduce --quick`` run once: ``(folder, stdout, {case: dataset})``."""
    out = tmp_path_factory.mktemp("reproduce")
    run = subprocess.run([sys.executable, "-m", "airshipsim", "reproduce", "--quick", "--out", str(out),
                          "--workers", "2"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    runs = {p.stem: xr.load_dataset(p) for p in (out / "runs").glob("*.nc")}
    return out, run.stdout, _lowest_figure_seed(runs)


def _lowest_figure_seed(runs):
    """``{case: Dataset}``: the deterministic runs, and each turbulent group's at the lowest of the
    figures' seeds it was flown with (files ``CASE-seedN.nc``)."""
    seeded = [(name.rsplit("-seed", 1)[0], int(name.rsplit("-seed", 1)[1]), ds) for name, ds in runs.items()
              if "-seed" in name]
    lowest = {}
    for case, seed, _ in seeded:
        group = case.split("-")[0]
        lowest[group] = min(seed, lowest.get(group, seed))
    chosen = {name: ds for name, ds in runs.items() if "-seed" not in name}
    chosen.update({case: ds for case, seed, ds in seeded if seed == lowest[case.split("-")[0]]})
    return chosen
