"""Sweep files: a base scenario, the controllers, and what varies; expanded into runs.

A sweep file (TOML) names a base scenario and the controllers, fixes keys with ``[set]``, and
varies any scenario key by its dotted path in three ways, combined as a product:

* ``[grid]``: each key a list of values, every combination (Cartesian product);
* ``[[cases]]``: a list of tables, each one case (its keys set together);
* ``[random]``: ``count`` samples, each key drawn from ``uniform = [low, high]``,
  ``normal = [mean, standard_deviation]`` or ``log_uniform = [low, high]``.

Runs are ``controllers x grid points x cases x samples``.  Each sample's values and its
turbulence and noise seed (``simulation.seed``, unless the sweep varies it) are derived from the
sweep's ``seed`` and the sample's index alone, so every controller, grid point and case meets the
same realisations (a paired comparison), and a run's randomness does not depend on which worker
flies it or when.
"""

import itertools
import json
import math
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from pydantic import Field, field_validator, model_validator

from airshipsim.control.registry import CONTROLLERS
from airshipsim.io.errors import InputError, read_toml, validate
from airshipsim.io.tables import integer
from airshipsim.model.ranges import MAX_RUNS
from airshipsim.sim.scenario import Scenario, Strict, apply_overrides, bundled_scenarios, load_scenario

BUNDLED_FOLDER = Path(str(resources.files("airshipsim") / "sweeps"))
SEED_KEY = "simulation.seed"


class Distribution(Strict):
    """One random key: exactly one of ``uniform``, ``normal`` or ``log_uniform``."""

    uniform: list[float] | None = Field(default=None, min_length=2, max_length=2)  # low, high
    normal: list[float] | None = Field(default=None, min_length=2, max_length=2)  # mean, standard deviation
    log_uniform: list[float] | None = Field(default=None, min_length=2, max_length=2)  # low, high

    @model_validator(mode="after")
    def _exactly_one(self):
        given = [k for k in ("uniform", "normal", "log_uniform") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of uniform = [low, high], normal = [mean, sd], "
                             f"log_uniform = [low, high] (got {given or 'none'})")
        a, b = getattr(self, given[0])
        if given[0] == "normal" and not b > 0:
            raise ValueError(f"normal = [{a}, {b}]: the standard deviation must be positive")
        if given[0] != "normal" and not a < b:
            raise ValueError(f"{given[0]} = [{a}, {b}]: low must be below high")
        if given[0] == "log_uniform" and not a > 0:
            raise ValueError(f"log_uniform = [{a}, {b}]: the bounds must be positive")
        return self

    def draw(self, rng: np.random.Generator) -> float:
        if self.uniform is not None:
            return float(rng.uniform(*self.uniform))
        if self.normal is not None:
            return float(rng.normal(*self.normal))
        low, high = self.log_uniform
        return float(math.exp(rng.uniform(math.log(low), math.log(high))))


class Random(Strict):
    count: int = Field(ge=1, le=1_000_000, description="number of samples")
    keys: dict[str, Distribution] = Field(default_factory=dict, description="dotted scenario key -> distribution")


class SweepSpec(Strict):
    name: str
    description: str = ""
    scenario: str = Field(description="bundled scenario name, or a scenario file (relative to the sweep file)")
    config: str | None = Field(default=None, description="'ideal' or 'actual' over the scenario's")
    controllers: list[str] = Field(min_length=1, description="registered controllers (airshipsim.CONTROLLERS) or module:function")
    seed: int = Field(default=0, ge=0, description="the sweep seed every sample derives from")
    chunk_size: int = Field(default=10, ge=1, le=10_000, description="runs per task (and per part file)")
    set: dict[str, Any] = Field(default_factory=dict, description="dotted keys fixed for every run")
    grid: dict[str, list[Any]] = Field(default_factory=dict, description="dotted key -> values (product)")
    cases: list[dict[str, Any]] = Field(default_factory=list, description="tables of keys set together")
    random: Random | None = None

    @field_validator("controllers")
    @classmethod
    def _known(cls, value):
        for name in value:
            if name not in CONTROLLERS and ":" not in name:
                raise ValueError(f"controller {name!r}: expected one of {', '.join(CONTROLLERS)} or a law "
                                 "'module:function'")
        if len(set(value)) != len(value):
            raise ValueError("a controller is listed twice")
        return value

    @field_validator("grid")
    @classmethod
    def _non_empty(cls, value):
        empty = [k for k, v in value.items() if not v]
        if empty:
            raise ValueError(f"grid keys without values: {', '.join(empty)}")
        return value

    @property
    def varied(self) -> list[str]:
        """The varied keys, in the table's column order."""
        keys = list(self.grid)
        for case in self.cases:
            keys += [k for k in case if k not in keys]
        keys += [k for k in (self.random.keys if self.random else {}) if k not in keys]
        return keys


class Run(NamedTuple):
    run_id: int
    sample: int  # index of the random sample (0 without [random])
    controller: str
    values: dict  # varied key -> value (with the derived simulation.seed)


def sample_seed(sweep_seed: int, sample: int) -> int:
    """The turbulence and noise seed of a sample (``simulation.seed``)."""
    return int(np.random.SeedSequence([sweep_seed, sample]).generate_state(1)[0])


def sample_values(spec: SweepSpec, sample: int) -> dict:
    """The random keys' values of one sample (its own stream of the sweep seed)."""
    if spec.random is None:
        return {}
    rng = np.random.default_rng([spec.seed, sample, 1])
    return {key: dist.draw(rng) for key, dist in spec.random.keys.items()}


def run_count(spec: SweepSpec) -> int:
    """The number of runs of ``spec`` (``expand``'s length), computed without expanding them."""
    points = math.prod(len(values) for values in spec.grid.values())
    return len(spec.controllers) * points * max(len(spec.cases), 1) * (spec.random.count if spec.random else 1)


def check_run_count(spec: SweepSpec, source, max_runs: int = MAX_RUNS) -> int:
    """``run_count(spec)``, or an ``InputError`` naming the sweep file if it exceeds
    ``max_runs``, before anything is expanded or validated."""
    max_runs = integer("max_runs", max_runs, low=1)
    count = run_count(spec)
    if count > max_runs:
        sizes = [f"{len(spec.controllers)} controllers", *(f"{len(v)} values of {k}" for k, v in spec.grid.items()),
                 *([f"{len(spec.cases)} cases"] if spec.cases else []),
                 *([f"{spec.random.count} random samples"] if spec.random else [])]
        raise InputError(f"{source}: {count:,} runs ({' x '.join(sizes)}), above the limit of {max_runs:,}; "
                         "expected a smaller sweep, or raise the limit (--max-runs, sweep(max_runs=...))")
    return count


def expand(spec: SweepSpec) -> list[Run]:
    """Every run of the sweep, in ``run_id`` order (the controller varies fastest)."""
    points = [dict(zip(spec.grid, combo)) for combo in itertools.product(*spec.grid.values())] or [{}]
    cases = spec.cases or [{}]
    samples = range(spec.random.count if spec.random else 1)
    seeds_varied = SEED_KEY in spec.varied or SEED_KEY in spec.set
    runs = []
    for point, case, sample in itertools.product(points, cases, samples):
        values = {**point, **case, **sample_values(spec, sample)}
        if not seeds_varied:
            values[SEED_KEY] = sample_seed(spec.seed, sample)
        for controller in spec.controllers:
            runs.append(Run(len(runs), sample, controller, values))
    return runs


def base_scenario(spec: SweepSpec, source: Path | str) -> Scenario:
    """The sweep's base scenario with its ``config`` and ``[set]`` keys."""
    name = spec.scenario
    if name not in bundled_scenarios() and isinstance(source, Path):
        candidate = source.parent / name
        name = str(candidate) if candidate.exists() else name
    overrides = dict(spec.set)
    if spec.config is not None:
        overrides["config"] = spec.config
    try:
        return load_scenario(name, overrides)
    except InputError as exc:
        raise InputError(f"{source}: key 'scenario' or 'set': {exc}") from None


def run_scenario(base: Scenario, run: Run) -> Scenario:
    """The validated scenario of one run."""
    data = apply_overrides(base.model_dump(exclude_none=True), run.values, base.name)
    return validate(Scenario, data, f"{base.name} (run {run.run_id})")


def check_runs(spec: SweepSpec, base: Scenario, runs: list[Run], source) -> None:
    """Validate every distinct set of values before anything flies; the error names the sweep
    file, the key that gave the bad value and what was expected."""
    seen = set()
    for run in runs:
        key = json.dumps(run.values, sort_keys=True, default=str)
        if key in seen:
            continue
        seen.add(key)
        try:
            run_scenario(base, run)
        except InputError as exc:
            varied = ", ".join(f"{k} = {v!r}" for k, v in run.values.items() if k != SEED_KEY or SEED_KEY in spec.varied)
            raise InputError(f"{source}: run {run.run_id} ({varied or 'the base scenario'}): {exc}") from None


def bundled_sweeps() -> dict[str, Path]:
    return {p.stem: p for p in sorted(BUNDLED_FOLDER.glob("*.toml"))}


def load_sweep(name_or_path) -> tuple[SweepSpec, Path]:
    """The validated sweep of a bundled name or a TOML path, and its file."""
    bundled = bundled_sweeps()
    path = bundled.get(str(name_or_path), Path(name_or_path))
    if str(name_or_path) not in bundled and not path.exists():
        raise InputError(f"{name_or_path}: no such sweep file, and not a bundled sweep "
                         f"(bundled: {', '.join(bundled) or 'none'})")
    return validate(SweepSpec, read_toml(path), path), path
