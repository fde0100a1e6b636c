"""The build of a flight: what no seed changes, once (``prepare``), then each seed's draws and
arrays (``draw``), into the ``Loop`` the compiled closed loop flies.

Everything that does not depend on the state (wind, turbulence, sensor noise, sampled
references) is drawn here, before the compiled loop, from one seeded generator split into
independent streams; the loop itself (``sim/closed_loop.py``) allocates nothing.
"""

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

import airshipsim.interrupts as interrupts
from airshipsim.io.errors import InputError
from airshipsim.model.airship import load_airship
from airshipsim.model.dynamics import make_workspace
from airshipsim.model.inputs import MODES
from airshipsim.sensors.registry import readings_width
from airshipsim.sensors.sampling import named_stream
from airshipsim.sim import closed_loop as cl
from airshipsim.sim.blocks import actuation, estimator, ground, law, navigation, reference, sensors
from airshipsim.sim.blocks.context import Block, BuildContext, fresh
from airshipsim.sim.blocks.own_law import PAPER_LAW
from airshipsim.sim.blocks.reference import reference_velocity
from airshipsim.sim.blocks.signals import make_signals
from airshipsim.sim.integrate import wind_table
from airshipsim.sim.open_loop import MAX_AIRSPEED, MAX_RATE, initial_state
from airshipsim.sim.record import Record, make_record, record_bytes_per_step
from airshipsim.sim.scenario import ResolvedConfiguration, Scenario
from airshipsim.wind import DrydenTurbulence, MeanWind, WindShift
from airshipsim.wind.registry import WIND_MODELS, added_wind
from airshipsim.wind.tables import Wind


@dataclass
class Loop:
    """Everything the compiled loop needs, built from a scenario (see ``build_loop``)."""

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
    held: tuple = ()  # what the loop reads at the addresses of added blocks (sensors, an estimator): kept with it

    def fly(self) -> int:
        """Run the compiled loop from ``X0`` with the paper's law (fills ``record``); returns the
        steps completed (all of them, or up to the divergence or the ground, whose state is the
        last row).  The
        rows the loop did not reach are NaN (a record may be reused, ``draw``)."""
        k, code, _ = cl.fly_steps(self.spec, self.X0.copy(), PAPER_LAW, 0, -1, self.spec.n, 0.0)
        interrupts.check()  # a safe point: a Ctrl-C that came during the flight stops the command here
        done = k + 1 if code == cl.DIVERGED else k
        if done < len(self.t) - 1:  # a diverged flight's last row holds its state alone
            for name, values in zip(self.record._fields, self.record):
                values[done + (name == "X" or code != cl.DIVERGED):] = np.nan
        return done


@dataclass
class Prepared:
    """What a scenario flown with a controller needs that does not depend on the seed: the
    context its blocks are made in, the blocks that draw nothing (their work a template each seed
    copies, ``blocks/context.py::fresh``) and the wind's plan."""

    scenario: Scenario
    controller: str
    context: BuildContext  # the flight's: the configuration, the airship and its plant, dt, n, the wind's plan
    t: np.ndarray  # the step boundaries (s)
    plant: Block  # PlantParams, Workspace
    reference: Block  # ReferenceParams, ReferenceWork
    estimator: Block  # EstimatorParams, EstimatorWork (the wind estimator)
    law: Block  # LawParams, LawWork
    actuation: Block  # ActuationParams, ActuationWork
    ground: Block  # GroundParams, GroundWork

    @property
    def n(self) -> int:
        """The steps of the flight."""
        return self.context.n

    @property
    def airship(self):
        """The airship (``airships.Airship``)."""
        return self.context.airship

    def record_kind(self) -> tuple[bool, bool, bool, int]:
        """What the record's arrays depend on besides the steps: ``(diagnostics, actuator mode,
        a barometer flies, the added sensors' columns)``."""
        measured = self.context.configuration.sensing == "measured"
        readings = readings_width(sensors.added_tables(self.scenario.sensors, self.context.configuration.sensing))
        return (self.scenario.simulation.diagnostics, self.actuation.params.mode == MODES["actuator"],
                self.scenario.sensors.barometer is not None and measured, readings)


def shape_of_scenario(scenario: Scenario) -> cl.Shape:
    """The shape of the loop ``scenario`` flies (``closed_loop.Shape``), as the actuation, sensors
    and navigation blocks make it."""
    cfg = scenario.resolved_configuration()
    added = cfg.sensing == "measured" and (bool(scenario.sensors.added)
                                           or scenario.estimator.navigation not in navigation.KINDS)
    return cl.Shape(cfg.control == "continuous", MODES[scenario.actuation.mode], added)


def flight_context(scenario: Scenario, controller: str) -> BuildContext:
    """The context the blocks of ``scenario`` flown with ``controller`` are made in, before any
    is made: its configuration, its airship and plant, its steps (refused if too many)."""
    airship = load_airship(scenario.airship, scenario.airship_changes)
    dt = scenario.simulation.dt
    n = int(round(scenario.simulation.duration / dt))
    check_size(scenario, n)
    return BuildContext(scenario, controller, scenario.resolved_configuration(), airship, airship.plant(), dt, n)


def prepare(scenario: Scenario, controller: str) -> Prepared:
    """Build, once, everything of the scenario that no seed changes (see ``draw``): the blocks
    that draw nothing, in the order of what each reads of the others (``blocks/context.py``)."""
    context = flight_context(scenario, controller)
    t = context.dt * np.arange(context.n + 1)
    made_reference = Block(*reference.make(scenario.mission, context))
    context = replace(context, reference=made_reference.params)
    context = replace(context, wind=wind_plan(scenario.wind, context, t))
    return Prepared(scenario, controller, context, t, Block(context.plant, make_workspace()), made_reference,
                    Block(*estimator.make(scenario.estimator, context)), Block(*law.make(scenario.controller, context)),
                    Block(*actuation.make(scenario.actuation, context)), Block(*ground.make(scenario.ground, context)))


def build_loop(scenario: Scenario, controller: str) -> Loop:
    """The loop of a scenario with its own seed: ``prepare``, then ``draw``."""
    return draw(prepare(scenario, controller), scenario.simulation.seed)


def draw(prep: Prepared, seed: int, record: Record | None = None) -> Loop:
    """Draw the seed's wind, turbulence and sensor noise, make the blocks that draw (the sensors,
    then the navigation on them) and give every block its own work (the ``record`` of an earlier
    member of ``prep`` is flown into again if given: the loop writes every row it reaches)."""
    scenario = prep.scenario
    if seed != scenario.simulation.seed:
        scenario = scenario.model_copy(update={"simulation": scenario.simulation.model_copy(update={"seed": seed})})
    gusts, noise = np.random.default_rng(seed).spawn(2)
    wind = prep.context.wind.table(gusts, seed)
    ini = scenario.initial
    X0 = initial_state(ini.north, ini.east, ini.altitude, math.radians(ini.roll_deg), math.radians(ini.pitch_deg),
                       math.radians(ini.yaw_deg), ini.ground_velocity, wind_ned=wind[0, 0:3])
    rec = record if record is not None else make_record(prep.n, *prep.record_kind())
    context = replace(prep.context, scenario=scenario, seed=seed, noise=noise, held=[])
    made_sensors = Block(*sensors.make(scenario.sensors, context))
    context = replace(context, sensors=made_sensors.params)
    made_navigation = Block(*navigation.make(scenario.estimator, context))
    spec = cl.LoopSpec(
        plant=fresh(prep.plant), sensors=made_sensors, navigation=made_navigation, estimator=fresh(prep.estimator),
        reference=fresh(prep.reference), law=fresh(prep.law), actuation=fresh(prep.actuation),
        ground=fresh(prep.ground), wind=wind, dt=context.dt, n=context.n, record=rec, bus=make_signals(),
        max_airspeed=MAX_AIRSPEED, max_rate=MAX_RATE)
    return Loop(scenario, prep.controller, context.configuration, prep.airship, prep.t, wind, spec, X0, rec,
                prep.actuation.params.mode, tuple(context.held))


MAX_MEMORY_BYTES = 2 * 1024**3  # the arrays of one run (records, wind, noise, references)
MAX_BATCH_BYTES = 8 * 1024**3  # the stacked records of a batch's members


def check_size(scenario, n, runs: int = 1):
    """Refuse, before allocating, ``runs`` runs (a batch's members) whose arrays would pass
    ``MAX_MEMORY_BYTES`` each or together."""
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


@dataclass
class WindPlan:
    """What a scenario's wind table needs besides the seed: the mean wind (an air mass: its shift
    accelerates the air as a whole unless ``form = 'frozen'``) and the Dryden gusts' forming
    filters, convected at the reference airspeed ``|v_d - v_w|`` (``airshipsim.wind.dryden``)."""

    mean: np.ndarray  # (n + 1, 3) NED, m/s
    air_mass: np.ndarray | None  # (n + 1, 3) the part that is an air mass accelerating as a whole
    dryden: DrydenTurbulence | None
    filters: tuple  # DrydenTurbulence.forming_filters
    convection: np.ndarray  # (n + 1,) the gusts' convection speed per step, m/s (zeros(1): no gusts)
    from_deg: float
    dt: float
    added: dict  # name: [wind.NAME] table of each wind model added with wind/registry.py, in the order of the names

    def table(self, rng, seed: int) -> np.ndarray:
        """The wind table (``airshipsim.sim.integrate.wind_table``) with the gusts of ``rng`` and
        the added models' winds, each drawn from its own stream of ``seed``."""
        wind, air_mass = self.mean, self.air_mass
        if self.dryden is not None:
            wind = self.mean + self.dryden.sample(len(self.mean), self.dt, rng, mean_from_deg=self.from_deg,
                                                  filters=self.filters)
        t = self.dt * np.arange(len(self.mean))
        for name, table in self.added.items():
            added = added_wind(name, table, t, named_stream(seed, f"wind.{name}"))
            wind = wind + added
            if WIND_MODELS[name].air_mass:
                air_mass = added if air_mass is None else air_mass + added
        return wind_table(wind, air_mass)


def wind_plan(table: Wind, context: BuildContext, t: np.ndarray) -> WindPlan:
    """The ``WindPlan`` of the ``[wind]`` ``table`` over the times ``t`` (s), its gusts convected
    at the airspeed of ``context.reference``."""
    w, dt = table, context.dt
    shift = WindShift(w.shift.time, w.shift.speed, w.shift.from_deg, w.shift.duration) if w.shift else None
    mean = MeanWind(w.speed, w.from_deg, shift).sample(t)
    air_mass = None if w.shift is not None and w.shift.form == "frozen" else mean
    if w.turbulence is None or not w.turbulence.sigma > 0:
        return WindPlan(mean, air_mass, None, (), np.zeros(1), w.from_deg, dt, w.added)
    tb = w.turbulence
    dryden = DrydenTurbulence.at_altitude(tb.altitude, sigma=tb.sigma, convection_speed=tb.convection_speed)
    airspeed = np.linalg.norm(reference_velocity(context.reference, len(t)) - mean, axis=1)
    return WindPlan(mean, air_mass, dryden, _forming_filters(dryden, len(t), dt, airspeed.tobytes()),
                    dryden.speeds(len(t), airspeed), w.from_deg, dt, w.added)


@lru_cache(maxsize=2)
def _forming_filters(dryden: DrydenTurbulence, n: int, dt: float, airspeed: bytes) -> tuple:
    """``dryden.forming_filters`` over the ``airspeed`` history (float64 bytes), kept for the next
    preparation in the same wind: a sweep's controllers of one sample share them (a large share of
    a 3-D mission's preparation).  Nothing writes into them: each draw only reads."""
    return dryden.forming_filters(n, dt, np.frombuffer(airspeed))
