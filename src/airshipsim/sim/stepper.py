"""The step API: a control period at a time from Python, for your own law, Gymnasium or a co-simulation.

    sim = Simulator("positioning-actual")
    m = sim.reset(seed=3)                 # the first measurement
    while True:
        m, status = sim.step(my_law(m.t, m))  # Fx, Fy, Fz (N), Mx, My, Mz (N m), body axes at the CV
        if status != "running":
            break
    ds = sim.result()                     # the same labelled dataset as airshipsim.simulate

The wrench a law returns goes through the scenario's actuation (saturation, attitude priority,
lag, or allocation to the actuators) like the paper's law's.  Sensors, wind estimator and
reference are the scenario's.  A law from outside is sampled: each wrench is held over one step.
"""

import weakref
from typing import NamedTuple

import numba
from numba.core.registry import CPUDispatcher
import numpy as np
import xarray as xr

from airshipsim.io.errors import InputError
from airshipsim.jit import block
from airshipsim.sim import closed_loop as cl
from airshipsim.sim.blocks.own_law import SIGNATURE
from airshipsim.model.inputs import MODES
from airshipsim.sim.open_loop import divergence_message
from airshipsim.sim.result import ExitStatus, labelled_result
from airshipsim.sim.scenario import Scenario

RUNNING = "running"
COMPLETED, DIVERGED, STOPPED = ExitStatus.COMPLETED.value, ExitStatus.DIVERGED.value, ExitStatus.STOPPED.value


class Measurement(NamedTuple):
    """What a law sees at time ``t`` (s); the arrays are the loop's own, valid until the next step."""

    t: float
    x_hat: np.ndarray  # (6,) u_a, v_a, w_a (m/s), p, q, r (rad/s): body axes, air-relative velocity
    eta_hat: np.ndarray  # (7,) N, E, D (m), q0, q1, q2, q3
    wind_hat: np.ndarray  # (3,) estimated wind, NED (m/s)
    eta_d: np.ndarray  # (7,) reference position and attitude
    eta_d_dot: np.ndarray  # (7,)
    eta_d_ddot: np.ndarray  # (7,)


class CompiledLaw(NamedTuple):
    """A Numba-compiled law with parameters, flown inside the compiled loop like a compiled
    ``law(t, m)``: ``function(t, m, params)`` returns the wrench (6,) and may keep its state in
    ``params``' arrays (an integrator, say).  One compiled ``function`` serves every ``params`` of
    the same types: gains designed per run (the LQR baseline's) cost no compilation."""

    function: object  # a numba.njit function
    params: tuple  # a named tuple of numbers and arrays
    name: str  # the result's controller attribute
    loop: object = None  # a cached loop(params, s, X, heading, t) flying ``function`` (see fly_to_the_end)


class Simulator:
    """One scenario flown a step at a time (see the module docstring).

    ``label`` names the law in the result (``controller`` attribute); the scenario's gains of
    ``gains_of`` (default ``bsmc``) define the recorded ``z2`` and ``sigma`` and the Lyapunov
    diagnostics, which are the paper's quantities whatever law flies."""

    def __init__(self, scenario: Scenario, label: str = "user", gains_of: str = "bsmc"):
        self.scenario, self.label, self.gains_of = scenario, label, gains_of
        self.loop = None

    def reset(self, seed: int | None = None) -> Measurement:
        """Draw the wind, turbulence and noise of ``seed`` (default the scenario's) and return the
        first measurement."""
        from airshipsim.sim.simulate import build_loop

        scenario = self.scenario
        if seed is not None:
            data = scenario.model_dump(exclude_none=True)
            data["simulation"]["seed"] = int(seed)
            scenario = Scenario.model_validate(data)
        return self.start(build_loop(scenario, self.gains_of))

    def start(self, loop) -> Measurement:
        """Start flying ``loop``, drawn for this simulator's scenario with the gains of ``gains_of``
        (:func:`airshipsim.sim.simulate.draw`); returns the first measurement."""
        spec = loop.spec
        if spec.act.continuous:
            raise InputError(f"scenario {loop.scenario.name}: key 'configuration.control' = 'continuous': a law "
                             "from outside the loop is sampled; set it to 'sampled' (or use config = 'actual')")
        self.loop = loop
        self.X = self.loop.X0.copy()
        self.k, self.status = 0, RUNNING
        self._step = _compiled(cl.fly_steps, (spec, self.X, cl.OUTSIDE, -1, -1, 0.0))
        _, _, self.heading = self._step(spec, self.X, cl.OUTSIDE, -1, -1, 0.0)  # observe step 0
        return self._measurement()

    def step(self, command) -> tuple[Measurement, str]:
        """Hold ``command`` over one step: the wrench (6 values, N and N m, through the scenario's
        actuation), or in actuator mode the ten actuator commands (``delta_e, delta_r`` rad,
        ``delta_1..4`` N, ``delta_v1..4`` rad: saturation and lag, no allocation).  Returns the next
        measurement and the status: ``running``, ``completed`` (the scenario's duration is flown)
        or ``diverged``."""
        if self.loop is None or self.status != RUNNING:
            raise RuntimeError("call reset() first (and again after the run ended)")
        spec = self.loop.spec
        try:
            values = np.asarray(command, dtype=float).ravel()
        except (ValueError, TypeError):
            values = np.empty(0)
        if values.size == 10 and self.loop.mode == MODES["actuator"]:
            spec.AWk.u_cmd[:], spec.AWk.direct[0] = values, 1.0
        elif values.size == 6:
            spec.bus.f_cmd[:], spec.AWk.direct[0] = values, 0.0
        else:
            raise ValueError(f"a law must return 6 values Fx, Fy, Fz, Mx, My, Mz{self._or_actuators}; got {command!r}")
        _, code, self.heading = self._step(spec, self.X, cl.OUTSIDE, self.k, self.k, self.heading)
        if code == cl.NOT_FINITE:
            raise ValueError(f"a law must return finite values; got {command!r}")
        if code == cl.DIVERGED:
            self.status = DIVERGED
            self.k += 1
        elif self.k == spec.n:
            self.status = COMPLETED
        else:
            self.k += 1
        return self._measurement(), self.status

    @property
    def _or_actuators(self) -> str:
        return " (or the 10 actuator commands)" if self.loop.mode == MODES["actuator"] else ""

    def _measurement(self) -> Measurement:
        bus = self.loop.spec.bus
        return Measurement(float(self.loop.t[self.k]), bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot,
                           bus.eta_d_ddot)

    def outcome(self) -> tuple[str, ExitStatus]:
        """The message and exit status of what was flown so far (the last step is ``self.k``)."""
        loop, done = self.loop, self.k
        message = divergence_message(loop.t[done], loop.record.X[done]) if self.status == DIVERGED else (
            "completed" if self.status == COMPLETED else f"stopped at t = {loop.t[done]:.2f} s by the caller")
        return message, ExitStatus.STOPPED if self.status == RUNNING else ExitStatus(self.status)

    def result(self) -> xr.Dataset:
        """The labelled result of what was flown so far (as :func:`airshipsim.simulate`)."""
        loop, done = self.loop, self.k
        message, status = self.outcome()
        return labelled_result(loop.scenario, self.label, loop.airship, loop.t[: done + 1], loop.wind[: done + 1, 0:3],
                               loop.record, done, loop.mode, message, status)


def _compiled(dispatcher, args):
    """The compiled entry point of ``dispatcher`` for these arguments (compiled or loaded from the
    cache once): calling it skips Numba's per-call type dispatch, which would type the whole
    LoopSpec (a hundred arrays) at every step (it cost 24 us of a step's 42 when measured)."""
    return dispatcher.compile(tuple(numba.typeof(a) for a in args))


def fly_law(scenario: Scenario, law) -> xr.Dataset:
    """Fly ``law(t, m)`` returning the 6 wrench values: a Numba function (or a :class:`CompiledLaw`)
    inside the compiled loop (:func:`fly_compiled_law`), any other callable through the step API,
    one call per period."""
    if isinstance(law, (CPUDispatcher, CompiledLaw)):
        return fly_compiled_law(scenario, law)
    sim = Simulator(scenario, label=getattr(law, "__name__", "user"))
    m = sim.reset()
    status = RUNNING
    while status == RUNNING:
        m, status = sim.step(law(m.t, m))
    return sim.result()


def fly_compiled_law(scenario: Scenario, law) -> xr.Dataset:
    """Fly a Numba-compiled ``law(t, m)`` or a :class:`CompiledLaw` with no Python per step: a
    ``law(t, m)`` is called back from the paper's own compiled loop (:func:`fly_callback`), a
    :class:`CompiledLaw` flies in its own loop or in the step API's loop compiled around it
    (once per law and process)."""
    if isinstance(law, CPUDispatcher):
        return fly_callback(scenario, law)
    sim = Simulator(scenario, label=law_name(law))
    sim.reset()
    fly_to_the_end(sim, law)
    return sim.result()


def fly_callback(scenario: Scenario, law) -> xr.Dataset:
    """Fly the Numba ``law(t, m)`` inside the paper's compiled loop, called back at each step
    through :func:`c_callback` (:mod:`airshipsim.sim.blocks.own_law`); the recorded errors and
    diagnostics are those of the scenario's BSMC gains, as with the step API.  A law that raises
    raises here, with its own exception; one that returns a wrench that is not finite raises a
    ``ValueError`` naming the time."""
    from airshipsim.sim.simulate import build_loop, flight_message

    loop = build_loop(scenario, "bsmc")
    done, code = loop.fly_with(c_callback(law).address)
    if code == cl.NOT_FINITE:
        t = float(loop.t[done])
        bus = loop.spec.bus
        law(t, Measurement(t, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, bus.eta_d_ddot))
        raise ValueError(f"the law {law_name(law)} returned a wrench that is not finite at t = {t:.2f} s")
    return labelled_result(loop.scenario, law_name(law), loop.airship, loop.t[: done + 1], loop.wind[: done + 1, 0:3],
                           loop.record, done, loop.mode, flight_message(loop, done))


_CALLBACKS = weakref.WeakKeyDictionary()  # Numba law -> its C callback (compiled once per law and process)


def c_callback(law):
    """The C callback of :data:`airshipsim.sim.blocks.own_law.SIGNATURE` that calls the Numba
    ``law(t, m)`` with the loop's signals as a :class:`Measurement` and writes its 6 values; a
    law that raises leaves NaN (the exception is not lost: :func:`fly_callback` calls the law
    again from Python at that step).  Compiled once per law and process (not cached on disk: the
    cache's index would name the user's module)."""
    callback = _CALLBACKS.get(law)
    if callback is None:
        @numba.cfunc(SIGNATURE)
        def callback(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd):
            f = numba.carray(f_cmd, 6)
            f[:] = np.nan
            try:
                wrench = law(t, Measurement(t, numba.carray(x_hat, 6), numba.carray(eta_hat, 7),
                                            numba.carray(wind_hat, 3), numba.carray(eta_d, 7),
                                            numba.carray(eta_d_dot, 7), numba.carray(eta_d_ddot, 7)))
            except Exception:  # noqa: BLE001 - the NaN tells the loop; fly_callback raises it again
                return
            for i in range(6):
                f[i] = wrench[i]

        _CALLBACKS[law] = callback
    return callback


def law_name(law) -> str:
    """The name a compiled law gives its results."""
    return law.name if isinstance(law, CompiledLaw) else law.__name__


def fly_to_the_end(sim: Simulator, law: CompiledLaw):
    """Fly the started ``sim`` to its end (or divergence) with a :class:`CompiledLaw`, inside the
    compiled loop (its own, or :func:`_fly_with_law`); a wrench that is not finite raises."""
    spec = sim.loop.spec
    if law.loop is not None:
        done, code = law.loop(law.params, spec, sim.X, sim.heading, sim.loop.t)
    else:
        done, code = _fly_with_law(law.function, law.params, spec, sim.X, sim.heading, sim.loop.t,
                                   sim._measurement(), spec.bus.f_cmd)
    if code == cl.NOT_FINITE:
        raise ValueError(f"the law {law_name(law)} returned a wrench that is not finite at "
                         f"t = {sim.loop.t[done]:.2f} s")
    sim.k, sim.status = (done + 1, DIVERGED) if code == cl.DIVERGED else (done, COMPLETED)


@numba.njit  # not cached: the cache's index would name the user's module, unimportable in another program
def _fly_with_law(law, params, s, X, heading, t, m, f_cmd):
    """Steps 0..n with the wrench of ``law(t, m, params)`` held in ``f_cmd`` (``s.bus.f_cmd``);
    returns the last step and its code.  ``m`` is the loop's measurement: its arrays and ``f_cmd``
    come alone because this loop counts references (a user's law may allocate), and reading them
    through ``s.bus`` would count those of the whole bus every step.  A law of this package has
    its own cached loop, a kernel (:attr:`CompiledLaw.loop`, :func:`law_step`); a ``law(t, m)``
    without parameters is called back from the paper's loop instead (:func:`fly_callback`)."""
    for k in range(s.n + 1):
        f = law(t[k], Measurement(t[k], m.x_hat, m.eta_hat, m.wind_hat, m.eta_d, m.eta_d_dot, m.eta_d_ddot), params)
        for i in range(6):
            f_cmd[i] = f[i]
        code, heading = step_from_outside(s, X, k, heading)
        if code != cl.RUNNING:
            return k, code
    return s.n, cl.RUNNING


@block
def measurement(s, t):
    """What the law sees at time ``t`` (s), from the loop's signals."""
    bus = s.bus
    return Measurement(t, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, bus.eta_d_ddot)


@block
def step_from_outside(s, X, k, heading):
    """Step ``k`` with the command a law outside the loop put in the signals, in a compiled loop:
    the loop's kernel (:func:`cl.fly_steps`) called for one step, not inlined, so that each such
    loop does not compile the plant and the blocks again (a minute each, in every worker of a first
    reproduction); returns the code and the heading.  ``np.int64`` keeps the law's code from being
    typed as a literal, which would compile the kernel a second time."""
    _, code, heading = cl.fly_steps(s, X, np.int64(cl.OUTSIDE), k, k, heading)
    return code, heading


@block
def law_step(s, X, k, heading, f):
    """Step ``k`` with the law's wrench ``f`` (6,), in a kernel's loop (a package's cached law
    loop, :func:`step_from_outside`); returns the heading and its code."""
    for i in range(6):
        s.bus.f_cmd[i] = f[i]
    code, heading = step_from_outside(s, X, k, heading)
    return heading, code
