"""The build of a flight: what no seed changes, once (``prepare``), then each seed's draws and
arrays (``draw``), into the ``Loop`` the compiled closed loop flies.

Everything that does not depend on the state (wind, turbulence, sensor noise, sampled
references) is drawn here, before the compiled loop, from one seeded generator split into
independent streams; the loop itself (``sim/closed_loop.py``) allocates nothing.
"""

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

import airshipsim.interrupts as interrupts
from airshipsim.control.airship_law import make_law_work
from airshipsim.control.framework import Gains, SwitchingLaw, law_gains
from airshipsim.io.errors import InputError
from airshipsim.model.airship import law_model, load_airship
from airshipsim.model.dynamics import make_workspace
from airshipsim.model.inputs import MODES
from airshipsim.sensors.registry import added_sensors, readings_width
from airshipsim.sensors.sampling import named_stream
from airshipsim.sim import closed_loop as cl
from airshipsim.sim.blocks.actuation import make_actuation, make_actuation_work
from airshipsim.sim.blocks.estimator import make_estimator
from airshipsim.sim.blocks.ground import make_ground, make_ground_work
from airshipsim.sim.blocks.navigation import KINDS as NAVIGATION_KINDS
from airshipsim.sim.blocks.navigation import make_navigation
from airshipsim.sim.blocks.own_law import PAPER_LAW
from airshipsim.sim.blocks.reference import ReferenceWork, make_reference, reference_velocity
from airshipsim.sim.blocks.sensors import added_tables, make_sensor_work, make_sensors
from airshipsim.sim.blocks.signals import make_signals
from airshipsim.sim.integrate import wind_table
from airshipsim.sim.open_loop import MAX_AIRSPEED, MAX_RATE, initial_state
from airshipsim.sim.record import Record, make_record, record_bytes_per_step
from airshipsim.sim.scenario import ResolvedConfiguration, Scenario
from airshipsim.wind import DrydenTurbulence, MeanWind, WindShift
from airshipsim.wind.registry import WIND_MODELS, added_wind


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

    def record_kind(self) -> tuple[bool, bool, bool, int]:
        """What the record's arrays depend on besides the steps: ``(diagnostics, actuator mode,
        a barometer flies, the added sensors' columns)``."""
        barometer = self.scenario.sensors.barometer is not None and self.cfg.sensing == "measured"
        readings = readings_width(added_tables(self.scenario, self.cfg.sensing))
        return self.scenario.simulation.diagnostics, self.act.mode == MODES["actuator"], barometer, readings


def shape_of_scenario(scenario: Scenario) -> cl.Shape:
    """The shape of the loop ``scenario`` flies (``closed_loop.Shape``), as ``make_actuation`` and
    the sensors and navigation blocks make it."""
    cfg = scenario.resolved_configuration()
    added = cfg.sensing == "measured" and (bool(scenario.sensors.added)
                                           or scenario.estimator.navigation not in NAVIGATION_KINDS)
    return cl.Shape(cfg.control == "continuous", MODES[scenario.actuation.mode], added)


def prepare(scenario: Scenario, controller: str) -> Prepared:
    """Build, once, everything of the scenario that no seed changes (see ``draw``)."""
    airship = load_airship(scenario.airship, scenario.airship_changes)
    P = airship.plant()
    cfg = scenario.resolved_configuration()
    dt = scenario.simulation.dt
    n = int(round(scenario.simulation.duration / dt))
    check_size(scenario, n)
    G = law_gains(_gains(scenario, cfg), controller, scenario.controller.reference_acceleration)
    t = dt * np.arange(n + 1)
    reference = make_reference(scenario, dt, n, airship)
    return Prepared(scenario, controller, airship, P, law_model(airship, scenario), cfg, dt, n, t, reference, G,
                    make_actuation(P, scenario, cfg, dt), wind_plan(scenario, reference, t, dt), make_ground(scenario))


def build_loop(scenario: Scenario, controller: str) -> Loop:
    """The loop of a scenario with its own seed: ``prepare``, then ``draw``."""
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
    wind = prep.wind.table(streams[0], seed)
    ini = scenario.initial
    X0 = initial_state(ini.north, ini.east, ini.altitude, math.radians(ini.roll_deg), math.radians(ini.pitch_deg),
                       math.radians(ini.yaw_deg), ini.ground_velocity, wind_ned=wind[0, 0:3])
    rec = record if record is not None else make_record(n, *prep.record_kind())
    added = added_sensors(added_tables(scenario, cfg.sensing), dt, n, seed)
    sensors = make_sensors(scenario, cfg.sensing, dt, n, streams[1], seed, added)
    navigation, navigation_work, navigation_held = make_navigation(scenario, sensors, dt, n, seed)
    estimator, estimator_work = make_estimator(scenario, cfg.estimator, sensors.kind, dt, prep.wind.dryden,
                                               prep.wind.convection)
    reference_work = ReferenceWork(estimator_work.w_est.copy() if cfg.estimator else wind[0, 0:3].copy())
    spec = cl.LoopSpec(
        plant=cl.Block(P, make_workspace()), sensors=cl.Block(sensors, make_sensor_work(added.width)),
        navigation=cl.Block(navigation, navigation_work), estimator=cl.Block(estimator, estimator_work),
        reference=cl.Block(reference, reference_work), law=cl.LawBlock(prep.G, prep.Pc, make_law_work()),
        actuation=cl.Block(act, make_actuation_work(act.mode)), ground=cl.Block(prep.ground, make_ground_work()),
        wind=wind, dt=dt, n=n, record=rec, bus=make_signals(), max_airspeed=MAX_AIRSPEED, max_rate=MAX_RATE)
    return Loop(scenario, prep.controller, cfg, airship, t, wind, spec, X0, rec, act.mode, (*added.held,
                                                                                         *navigation_held))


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


def wind_plan(scenario, reference, t, dt) -> WindPlan:
    """The ``WindPlan`` of ``scenario`` over the times ``t`` (s)."""
    w = scenario.wind
    shift = WindShift(w.shift.time, w.shift.speed, w.shift.from_deg, w.shift.duration) if w.shift else None
    mean = MeanWind(w.speed, w.from_deg, shift).sample(t)
    air_mass = None if w.shift is not None and w.shift.form == "frozen" else mean
    if w.turbulence is None or not w.turbulence.sigma > 0:
        return WindPlan(mean, air_mass, None, (), np.zeros(1), w.from_deg, dt, w.added)
    tb = w.turbulence
    dryden = DrydenTurbulence.at_altitude(tb.altitude, sigma=tb.sigma, convection_speed=tb.convection_speed)
    airspeed = np.linalg.norm(reference_velocity(reference, len(t)) - mean, axis=1)
    return WindPlan(mean, air_mass, dryden, _forming_filters(dryden, len(t), dt, airspeed.tobytes()),
                    dryden.speeds(len(t), airspeed), w.from_deg, dt, w.added)


@lru_cache(maxsize=2)
def _forming_filters(dryden: DrydenTurbulence, n: int, dt: float, airspeed: bytes) -> tuple:
    """``dryden.forming_filters`` over the ``airspeed`` history (float64 bytes), kept for the next
    preparation in the same wind: a sweep's controllers of one sample share them (a large share of
    a 3-D mission's preparation).  Nothing writes into them: each draw only reads."""
    return dryden.forming_filters(n, dt, np.frombuffer(airspeed))


def _gains(scenario, cfg):
    c = scenario.controller
    switching = {"sign": SwitchingLaw.SIGN, "sat": SwitchingLaw.SAT, "none": SwitchingLaw.NONE}[cfg.switching]
    return Gains(K1=np.array(c.K1), Lambda1=np.array(c.Lambda1), Lambda2=np.array(c.Lambda2),
                 Lambda_s=np.array(c.Lambda_s), switching=switching, epsilon=c.epsilon,
                 variable_gain=c.variable_gain, rho0=c.rho0)
