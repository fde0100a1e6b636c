"""Run the cases in parallel over the cores, with a progress bar; results go to ``DIR/runs``."""

import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path

import xarray as xr
from tqdm import tqdm

from airshipsim.reproduce.cases import Case


def run_case(case: Case, runs_dir: str) -> str:
    """Fly one case and write its NetCDF file; returns the file's path."""
    from airshipsim.sim.scenario import load_scenario
    from airshipsim.sim.simulate import run

    result = run(load_scenario(case.scenario, case.overrides), case.controller)
    result.attrs["case"] = case.name
    result.attrs["group"] = case.group
    result.attrs["label"] = case.label
    path = Path(runs_dir) / f"{case.name}.nc"
    result.to_netcdf(path, engine="scipy")
    return str(path)


def compile_once() -> float:
    """Compile (or load from the disk cache) every kernel with a short flight; returns seconds."""
    from airshipsim.sim.scenario import load_scenario
    from airshipsim.sim.simulate import run

    start = time.perf_counter()
    for name, overrides in (("positioning-ideal", {}), ("positioning-actual", {}),
                            ("velocity-tracking", {"actuation.mode": "actuator"})):
        run(load_scenario(name, {**overrides, "simulation.duration": 0.05}), "bsmc")
    return time.perf_counter() - start


def run_all(cases: list[Case], out_dir: Path, workers: int | None = None, progress: bool = True) -> dict:
    """Fly every case (``workers`` processes, default: every core); returns ``{name: Dataset}``."""
    runs_dir = Path(out_dir) / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    workers = workers or os.cpu_count() or 1
    paths = {}
    bar = tqdm(total=len(cases), desc="simulations", unit="run", disable=not progress)
    if workers == 1:
        for case in cases:
            paths[case.name] = run_case(case, str(runs_dir))
            bar.update()
    else:
        with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
            futures = {pool.submit(run_case, case, str(runs_dir)): case for case in cases}
            for future in as_completed(futures):
                paths[futures[future].name] = future.result()
                bar.update()
    bar.close()
    return {name: xr.load_dataset(path) for name, path in sorted(paths.items())}
