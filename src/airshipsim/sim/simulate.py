"""The front door: ``simulate(scenario, controller=...)`` returns a labelled ``xarray.Dataset``.

Everything that does not depend on the state (wind, turbulence, sensor noise, sampled
references) is drawn here, before the compiled loop, from one seeded generator split into
independent streams; the loop itself (``sim/closed_loop.py``) allocates nothing.
"""

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import lru_cache
from importlib import import_module

import numpy as np
import xarray as xr

from airshipsim.control.framework import Gains, SwitchingLaw, law_gains
from airshipsim.control.airship_law import make_law_work
from airshipsim.io.errors import InputError, validate
from airshipsim.model.airship import load_airship, model_params
from airshipsim.model.dynamics import make_workspace
from airshipsim.model.inputs import MODES
from airshipsim.sim import closed_loop as cl
from airshipsim.sim.blocks.actuation import make_actuation, make_actuation_work
from airshipsim.sim.blocks.ground import make_ground, make_ground_work
from airshipsim.sim.blocks.estimator import make_estimator
from airshipsim.sim.blocks.own_law import PAPER_LAW
from airshipsim.sim.blocks.reference import ReferenceWork, make_reference, reference_velocity
from airshipsim.sim.blocks.sensors import make_sensor_work, make_sensors
from airshipsim.sim.blocks.signals import make_signals
from airshipsim.sim.ending import flight_message
from airshipsim.sim.integrate import wind_table
from airshipsim.sim.open_loop import MAX_AIRSPEED, MAX_RATE, initial_state
from airshipsim.sim.record import Record, make_record, make_record_stack, member_record, record_bytes_per_step
from airshipsim.sim.result import labelled_result, stacked_result
from airshipsim.sim.scenario import ResolvedConfiguration, Scenario, apply_overrides, load_scenario
from airshipsim.wind import DrydenTurbulence, MeanWind, WindShift

BASELINES = {  # name -> "module:factory" of a baseline (airshipsim.baselines), imported when flown
    "pid": "airshipsim.baselines.pid:law",
    "lqr": "airshipsim.baselines.lqr:law",
}


def simulate(scenario, controller="bsmc", config: str | None = None, seed: int | None = None,
             **overrides) -> xr.Dataset:
    """Fly a scenario (bundled name, TOML path or :class:`Scenario`) with a controller of the
    unified framework (``bs``, ``smc``, ``bsmc``, ``bsmc1``), a baseline (``pid``, ``lqr``) or your
    own law: a callable ``law(t, m)`` returning the 6 wrench values (N, N m) from the measurement
    ``m`` (:class:`airshipsim.sim.stepper.Measurement`), flown through the step API (inside the
    compiled loop if it is a Numba function), or a :class:`airshipsim.sim.stepper.CompiledLaw`.

    ``config`` (``ideal`` or ``actual``) and ``seed`` override the scenario's; further keyword
    overrides use ``__`` for the dots of a key path: ``wind__speed=3.0``.
    """
    scenario = resolve_scenario(scenario, config, seed, overrides)
    if isinstance(controller, str) and controller not in BASELINES:
        return run(scenario, controller)
    from airshipsim.sim.stepper import fly_law

    scenario = sampled(scenario)
    return fly_law(scenario, baseline(controller, scenario) if isinstance(controller, str) else controller)


def baseline(name: str, scenario: Scenario):
    """The law of the baseline ``name`` (:data:`BASELINES`) for ``scenario``."""
    module, _, factory = BASELINES[name].partition(":")
    return getattr(import_module(module), factory)(scenario)


def sampled(scenario: Scenario) -> Scenario:
    """The scenario with a law from outside the loop: sampled (the ideal preset's continuous law is
    the paper's, evaluated at each RK4 stage); the recorded scenario says so."""
    if scenario.resolved_configuration().control != "continuous":
        return scenario
    configuration = scenario.configuration.model_copy(update={"control": "sampled"})
    return scenario.model_copy(update={"configuration": configuration})


def resolve_scenario(scenario, config=None, seed=None, overrides=None) -> Scenario:
    """A bundled name, TOML path or :class:`Scenario` with ``config``, ``seed`` and ``__``-keyed overrides."""
    dotted = {key.replace("__", "."): value for key, value in (overrides or {}).items()}
    if config is not None:
        dotted["config"] = config
    if seed is not None:
        dotted["simulation.seed"] = seed
    if isinstance(scenario, Scenario):
        data = apply_overrides(scenario.model_dump(exclude_none=True), dotted, scenario.name)
        return validate(Scenario, data, scenario.name)
    return load_scenario(scenario, dotted)


def batch(scenario, controller="bsmc", seeds=range(1, 11), config: str | None = None,
          workers: int | None = None, **overrides) -> xr.Dataset:
    """Fly the scenario once per seed: what no seed changes (airship, gains, reference, actuation,
    the wind's mean and forming filters) is prepared once, then each member draws its wind,
    turbulence and noise and flies into its own rows of one stacked record, labelled once for all
    members at the end.  ``controller`` is any of :func:`simulate`'s (a law of the framework, a
    baseline, your own law); each member flies its own copy of a ``CompiledLaw``'s parameters.
    The members fly on ``workers`` threads (default: one per core; the compiled code releases
    the GIL), each from its own seed: the result is the same for any number.  The results are
    stacked on a ``member`` dimension (coordinate ``seed``) over the scenario's time; ``status``
    and ``message`` are per member, and a member that diverged is NaN after its end."""
    scenario = resolve_scenario(scenario, config, None, overrides)
    seeds = [int(s) for s in seeds]
    if not seeds:
        raise ValueError("batch: no seeds to fly (seeds is empty)")
    own = not isinstance(controller, str) or controller in BASELINES  # a law from outside the paper's
    law, name = None, controller
    if own:
        from airshipsim.sim.stepper import fly_drawn, law_name

        scenario = sampled(scenario)
        law = baseline(controller, scenario) if isinstance(controller, str) else controller
        name = law_name(law)
    prep = prepare(scenario, "bsmc" if own else controller)
    _check_size(prep.scenario, prep.n, len(seeds))
    records = make_record_stack(len(seeds), prep.n, *prep.record_kind())
    winds = np.empty((len(seeds), prep.n + 1, 3))

    def fly_member(i: int) -> tuple[str, int]:
        loop = draw(prep, seeds[i], member_record(records, i))
        if own:
            sim = fly_drawn(loop, law, name)
            message, done = sim.outcome()[0], sim.k
        else:
            done = loop.fly()
            message = flight_message(loop, done)
        winds[i] = loop.wind[:, 0:3]
        return message, done + 1

    messages, ends = zip(*on_threads(fly_member, len(seeds), workers or os.cpu_count() or 1))
    return stacked_result(prep.scenario, name, prep.airship, prep.t, winds, records, prep.act.mode, "seed",
                          seeds, list(messages), list(ends))


def on_threads(function, count: int, workers: int) -> list:
    """``[function(i) for i in range(count)]`` on ``workers`` threads; on an exception (or Ctrl-C)
    the calls not started are cancelled and it is raised once those running have returned."""
    if workers <= 1 or count <= 1:
        return [function(i) for i in range(count)]
    pool = ThreadPoolExecutor(min(workers, count))
    try:
        return [future.result() for future in [pool.submit(function, i) for i in range(count)]]
    finally:
        pool.shutdown(cancel_futures=True)


def _same(a, b) -> bool:
    return bool(np.array_equal(a, b)) if isinstance(a, np.ndarray) or isinstance(b, np.ndarray) else a == b


class MemberStack:
    """Results written one after another into arrays on a ``member`` dimension, over the time
    ``t`` (s; default the template's), NaN after a shorter member's end; the attributes kept are
    those every member shares, ``status`` and ``message`` become per-member variables."""

    def __init__(self, template: xr.Dataset, count: int, t=None):
        t = template["time"].values if t is None else np.asarray(t)
        # not filled: each member's rows are written by add (a NaN fill first cost 50 ms a member)
        self.data = {name: (("member", *var.dims), np.empty((count, len(t), *var.shape[1:])), var.attrs)
                     for name, var in template.data_vars.items()}
        self.coords = {**template.coords, "time": ("time", t, template["time"].attrs)}
        self.attrs = dict(template.attrs)
        self.status, self.message = [""] * count, [""] * count
        self.added = np.zeros(count, dtype=bool)

    def add(self, i: int, member: xr.Dataset):
        for name, (_, values, _) in self.data.items():
            values[i, : member.sizes["time"]] = member[name].values
            values[i, member.sizes["time"]:] = np.nan
        self.attrs = {k: v for k, v in self.attrs.items() if _same(member.attrs.get(k), v)}
        self.status[i], self.message[i] = member.attrs["status"], member.attrs["message"]
        self.added[i] = True

    def dataset(self, label: str, labels: list) -> xr.Dataset:
        for _, values, _ in self.data.values():
            values[~self.added] = np.nan
        stacked = xr.Dataset(self.data, coords={**self.coords, label: ("member", labels)}, attrs=self.attrs)
        return stacked.assign(status=("member", self.status), message=("member", self.message))


def stack_members(members: list, label: str, labels: list) -> xr.Dataset:
    """Members on a ``member`` dimension labelled by the coordinate ``label`` (``labels``), on the
    longest member's time (:class:`MemberStack`)."""
    stack = MemberStack(max(members, key=lambda m: m.sizes["time"]), len(members))
    for i, member in enumerate(members):
        stack.add(i, member)
    return stack.dataset(label, labels)


@dataclass
class Loop:
    """Everything the compiled loop needs, built from a scenario (see :func:`build_loop`)."""

    scenario: Scenario
    controller: str
    config: ResolvedConfiguration
    airship: object
    t: np.ndarray
    wind: np.ndarray
    spec: cl.LoopSpec  # what closed_loop.fly_steps reads besides the state
    X0: np.ndarray
    record: Record
    mode: int

    def fly(self) -> int:
        """Run the compiled loop from ``X0`` with the paper's law (fills ``record``); returns the
        steps completed (all of them, or up to the divergence or the ground, whose state is the
        last row).  The
        rows the loop did not reach are NaN (a record may be reused, :func:`draw`)."""
        k, code, _ = cl.fly_steps(self.spec, self.X0.copy(), PAPER_LAW, 0, -1, self.spec.n, 0.0)
        done = k + 1 if code == cl.DIVERGED else k
        if done < len(self.t) - 1:  # a diverged flight's last row holds its state alone
            for name, values in zip(self.record._fields, self.record):
                values[done + (name == "X" or code != cl.DIVERGED):] = np.nan
        return done


@dataclass
class Prepared:
    """What a scenario flown with a controller needs that does not depend on the seed: the airship,
    the law's model and gains, the configuration, the sampled reference, the actuation, the wind's
    mean and forming filters."""

    scenario: Scenario
    controller: str
    airship: object
    P: object
    Pc: object
    cfg: ResolvedConfiguration
    dt: float
    n: int
    t: np.ndarray
    reference: object  # ReferenceParams
    G: object
    act: object  # ActuationParams
    wind: "WindPlan"
    ground: object  # GroundParams

    def record_kind(self) -> tuple[bool, bool]:
        """What the record's arrays depend on besides the steps: ``(diagnostics, actuator mode)``."""
        return self.scenario.simulation.diagnostics, self.act.mode == MODES["actuator"]


def prepare(scenario: Scenario, controller: str) -> Prepared:
    """Build, once, everything of the scenario that no seed changes (see :func:`draw`)."""
    airship = load_airship(scenario.airship, scenario.airship_changes)
    P = airship.plant()
    cfg = scenario.resolved_configuration()
    dt = scenario.simulation.dt
    n = int(round(scenario.simulation.duration / dt))
    _check_size(scenario, n)
    G = law_gains(_gains(scenario, cfg), controller, scenario.controller.reference_acceleration)
    t = dt * np.arange(n + 1)
    reference = make_reference(scenario, dt, n, airship)
    return Prepared(scenario, controller, airship, P, law_model(airship, scenario), cfg, dt, n, t, reference, G,
                    make_actuation(P, scenario, cfg, dt), wind_plan(scenario, reference, t, dt), make_ground(scenario))


def build_loop(scenario: Scenario, controller: str) -> Loop:
    """The loop of a scenario with its own seed: :func:`prepare`, then :func:`draw`."""
    return draw(prepare(scenario, controller), scenario.simulation.seed)


def draw(prep: Prepared, seed: int, record: Record | None = None) -> Loop:
    """Draw the seed's wind, turbulence and sensor noise and allocate the loop's arrays (the
    ``record`` of an earlier member of ``prep`` is flown into again if given: the loop writes every
    row it reaches)."""
    scenario = prep.scenario
    if seed != scenario.simulation.seed:
        scenario = scenario.model_copy(update={"simulation": scenario.simulation.model_copy(update={"seed": seed})})
    airship, P, cfg, dt, n, t, reference, act = (prep.airship, prep.P, prep.cfg, prep.dt, prep.n, prep.t, prep.reference,
                                                 prep.act)
    streams = np.random.default_rng(seed).spawn(2)
    wind = prep.wind.table(streams[0])
    ini = scenario.initial
    X0 = initial_state(ini.north, ini.east, ini.altitude, math.radians(ini.roll_deg), math.radians(ini.pitch_deg),
                       math.radians(ini.yaw_deg), ini.ground_velocity, wind_ned=wind[0, 0:3])
    rec = record if record is not None else make_record(n, *prep.record_kind())
    sensors = make_sensors(scenario, cfg.sensing, dt, n, streams[1])
    estimator, EW = make_estimator(scenario, cfg.estimator, sensors.kind, dt, prep.wind.dryden, prep.wind.convection)
    RW = ReferenceWork(EW.w_est.copy() if cfg.estimator else wind[0, 0:3].copy())
    spec = cl.LoopSpec(P, prep.Pc, prep.G, reference, sensors, estimator, act, wind, dt, n, rec, make_signals(),
                       make_workspace(), make_sensor_work(), EW, RW, make_actuation_work(act.mode), make_law_work(),
                       MAX_AIRSPEED, MAX_RATE, prep.ground, make_ground_work())
    return Loop(scenario, prep.controller, cfg, airship, t, wind, spec, X0, rec, act.mode)


def run(scenario: Scenario, controller: str) -> xr.Dataset:
    """Fly a validated scenario with a controller and label the result."""
    return fly_loop(build_loop(scenario, controller))


def fly_loop(loop: Loop) -> xr.Dataset:
    """Fly a drawn loop and label the result."""
    done = loop.fly()
    return label(loop, done, flight_message(loop, done))


def label(loop: Loop, done: int, message: str) -> xr.Dataset:
    """The labelled result of the first ``done`` steps of ``loop``'s flight."""
    return labelled_result(loop.scenario, loop.controller, loop.airship, loop.t[: done + 1],
                           loop.wind[: done + 1, 0:3], loop.record, done, loop.mode, message)


MAX_MEMORY_BYTES = 2 * 1024**3  # the arrays of one run (records, wind, noise, references)
MAX_BATCH_BYTES = 8 * 1024**3  # the stacked records of a batch's members


def _check_size(scenario, n, runs: int = 1):
    """Refuse, before allocating, ``runs`` runs (a batch's members) whose arrays would pass
    :data:`MAX_MEMORY_BYTES` each or together."""
    per_step = record_bytes_per_step() + 8 * (6 + 15 + 2 * 21 + 1)
    if (n + 1) * per_step > MAX_MEMORY_BYTES:
        s = scenario.simulation
        raise InputError(f"scenario {scenario.name}: keys 'simulation.duration' = {s.duration:g} s and "
                         f"'simulation.dt' = {s.dt:g} s make {n} steps, about {(n + 1) * per_step / 1e9:.1f} GB of "
                         f"arrays; at most {MAX_MEMORY_BYTES // per_step} steps ({MAX_MEMORY_BYTES / 1e9:.1f} GB) fit")
    stacked = runs * (n + 1) * record_bytes_per_step()
    if runs > 1 and stacked > MAX_BATCH_BYTES:
        raise InputError(f"scenario {scenario.name}: {runs} members of {n} steps stack about {stacked / 1e9:.1f} GB "
                         f"of records; at most {MAX_BATCH_BYTES // ((n + 1) * record_bytes_per_step())} members "
                         f"({MAX_BATCH_BYTES / 1e9:.1f} GB) fit: fewer seeds, or airshipsim.sweep, which keeps "
                         f"each run's metrics and not its series")


def law_model(airship, scenario):
    """The plant parameters as the law believes them (``controller.model_error``,
    :func:`airshipsim.model.airship.model_params`)."""
    try:
        return model_params(airship, **scenario.controller.model_error.model_dump())
    except ValueError as exc:
        raise InputError(f"scenario {scenario.name}: key 'controller.model_error': {exc}") from None


@dataclass
class WindPlan:
    """What a scenario's wind table needs besides the seed: the mean wind (an air mass: its shift
    accelerates the air as a whole unless ``form = 'frozen'``) and the Dryden gusts' forming
    filters, convected at the reference airspeed ``|v_d - v_w|`` (:mod:`airshipsim.wind.dryden`)."""

    mean: np.ndarray  # (n + 1, 3) NED, m/s
    air_mass: np.ndarray | None  # (n + 1, 3) the part that is an air mass accelerating as a whole
    dryden: DrydenTurbulence | None
    filters: tuple  # DrydenTurbulence.forming_filters
    convection: np.ndarray  # (n + 1,) the gusts' convection speed per step, m/s (zeros(1): no gusts)
    from_deg: float
    dt: float

    def table(self, rng) -> np.ndarray:
        """The wind table (:func:`airshipsim.sim.integrate.wind_table`) with the gusts of ``rng``."""
        wind = self.mean
        if self.dryden is not None:
            wind = self.mean + self.dryden.sample(len(self.mean), self.dt, rng, mean_from_deg=self.from_deg,
                                                  filters=self.filters)
        return wind_table(wind, self.air_mass)


def wind_plan(scenario, reference, t, dt) -> WindPlan:
    """The :class:`WindPlan` of ``scenario`` over the times ``t`` (s)."""
    w = scenario.wind
    shift = WindShift(w.shift.time, w.shift.speed, w.shift.from_deg, w.shift.duration) if w.shift else None
    mean = MeanWind(w.speed, w.from_deg, shift).sample(t)
    air_mass = None if w.shift is not None and w.shift.form == "frozen" else mean
    if w.turbulence is None or not w.turbulence.sigma > 0:
        return WindPlan(mean, air_mass, None, (), np.zeros(1), w.from_deg, dt)
    tb = w.turbulence
    dryden = DrydenTurbulence.at_altitude(tb.altitude, sigma=tb.sigma, convection_speed=tb.convection_speed)
    airspeed = np.linalg.norm(reference_velocity(reference, len(t)) - mean, axis=1)
    return WindPlan(mean, air_mass, dryden, _forming_filters(dryden, len(t), dt, airspeed.tobytes()),
                    dryden.speeds(len(t), airspeed), w.from_deg, dt)


@lru_cache(maxsize=2)
def _forming_filters(dryden: DrydenTurbulence, n: int, dt: float, airspeed: bytes) -> tuple:
    """``dryden.forming_filters`` over the ``airspeed`` history (float64 bytes), kept for the next
    preparation in the same wind: a sweep's controllers of one sample share them (about 17 ms of a
    3-D mission's preparation).  Nothing writes into them: each draw only reads."""
    return dryden.forming_filters(n, dt, np.frombuffer(airspeed))


def _gains(scenario, cfg):
    c = scenario.controller
    switching = {"sign": SwitchingLaw.SIGN, "sat": SwitchingLaw.SAT, "none": SwitchingLaw.NONE}[cfg.switching]
    return Gains(K1=np.array(c.K1), Lambda1=np.array(c.Lambda1), Lambda2=np.array(c.Lambda2),
                 Lambda_s=np.array(c.Lambda_s), switching=switching, epsilon=c.epsilon,
                 variable_gain=c.variable_gain, rho0=c.rho0)
