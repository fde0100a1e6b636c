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

import copy
import weakref
from typing import NamedTuple

import numba
from numba.core.registry import CPUDispatcher
import numpy as np
import xarray as xr

from airshipsim.io.errors import InputError
from airshipsim.jit import block
from airshipsim.sim import closed_loop as cl
from airshipsim.sim.blocks.own_law import SIGNATURE, pack_params, signal, unpack_params
from airshipsim.model.inputs import MODES
from airshipsim.sim.ending import flight_message
from airshipsim.sim.result import ExitStatus, exit_status, labelled_result
from airshipsim.sim.scenario import Scenario

RUNNING = "running"
COMPLETED, DIVERGED, STOPPED = ExitStatus.COMPLETED.value, ExitStatus.DIVERGED.value, ExitStatus.STOPPED.value
TOUCHED_DOWN, CRASHED = ExitStatus.TOUCHED_DOWN.value, ExitStatus.CRASHED.value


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
    params: tuple  # a named tuple of numbers, arrays and tuples of them
    name: str  # the result's controller attribute
    callback: object = None  # a LawCallback of its own (a baseline's, cached on disk); else law_callback compiles one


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
        self._step = None  # the kernel's entry for these types, at the first step (_compiled)
        _, _, self.heading = cl.fly_steps(spec, self.X, cl.OUTSIDE, 0, -1, -1, 0.0)  # observe step 0
        return self._measurement()

    def step(self, command) -> tuple[Measurement, str]:
        """Hold ``command`` over one step: the wrench (6 values, N and N m, through the scenario's
        actuation), or in actuator mode the ten actuator commands (``delta_e, delta_r`` rad,
        ``delta_1..4`` N, ``delta_v1..4`` rad: saturation and lag, no allocation).  Returns the next
        measurement and the status: ``running``, ``completed`` (the scenario's duration is flown),
        ``touched down`` or ``crashed`` (on the ground, sim/blocks/ground.py) or ``diverged``."""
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
        if self._step is None:
            self._step = _compiled(cl.fly_steps, (spec, self.X, cl.OUTSIDE, 0, self.k, self.k, self.heading))
        _, code, self.heading = self._step(spec, self.X, cl.OUTSIDE, 0, self.k, self.k, self.heading)
        if code == cl.NOT_FINITE:
            raise ValueError(f"a law must return finite values; got {command!r}")
        if code in (cl.DIVERGED, cl.GROUNDED):
            self.k += 1
            self.status = exit_status(flight_message(self.loop, self.k)).value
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
        if self.status == RUNNING:
            return f"stopped at t = {loop.t[done]:.2f} s by the caller", ExitStatus.STOPPED
        message = flight_message(loop, done)
        return message, exit_status(message)

    def result(self) -> xr.Dataset:
        """The labelled result of what was flown so far (as :func:`airshipsim.simulate`)."""
        loop, done = self.loop, self.k
        message, status = self.outcome()
        return labelled_result(loop.scenario, self.label, loop.airship, loop.t[: done + 1], loop.wind[: done + 1, 0:3],
                               loop.record, done, loop.mode, message, status)


def _compiled(dispatcher, args):
    """The compiled entry point of ``dispatcher`` for these arguments (compiled or loaded from the
    cache once): calling it skips Numba's per-call type dispatch, which would type the whole
    LoopSpec (a hundred arrays) at every step (it cost 24 us of a step's 42 when measured).  With
    ``NUMBA_DISABLE_JIT=1`` (plain Python, :mod:`airshipsim.jit`) the function itself."""
    if numba.config.DISABLE_JIT:
        return dispatcher
    return dispatcher.compile(tuple(numba.typeof(a) for a in args))


def fly_law(scenario: Scenario, law) -> xr.Dataset:
    """Fly ``law(t, m)`` returning the 6 wrench values (:func:`fly_rest`); the recorded errors and
    diagnostics are those of the scenario's BSMC gains, as with the step API."""
    sim = Simulator(scenario, label=law_name(law))
    sim.reset()
    fly_rest(sim, law)
    return sim.result()


def fly_rest(sim: Simulator, law):
    """Fly the started ``sim`` to its end (or divergence) with ``law``: a Numba function or a
    :class:`CompiledLaw` called back from inside the paper's compiled loop (:func:`fly_to_the_end`;
    in plain Python, ``NUMBA_DISABLE_JIT=1``, the loop cannot call a C function and it is stepped
    from Python), any other callable ``law(t, m)`` through the step API, one call per period."""
    compiled = as_compiled(law)
    if compiled is not None and not numba.config.DISABLE_JIT:
        fly_to_the_end(sim, compiled)
        return
    step = law if compiled is None else (lambda t, m: compiled.function(t, m, compiled.params))
    m = sim._measurement()
    while sim.status == RUNNING:
        m, _ = sim.step(step(m.t, m))


def as_compiled(law) -> "CompiledLaw | None":
    """A :class:`CompiledLaw` as it is, a Numba ``law(t, m)`` as one without parameters, any other
    law None."""
    if isinstance(law, CompiledLaw):
        return law
    return CompiledLaw(_with_params(law), (), law.__name__) if isinstance(law, CPUDispatcher) else None


def fly_drawn(loop, law, label: str) -> Simulator:
    """Fly a drawn loop (:func:`airshipsim.sim.simulate.draw`, the gains of BSMC) with a law from
    outside the paper's, with its own copy of a :class:`CompiledLaw`'s parameters, through a
    :class:`Simulator` started on it (:func:`fly_rest`); returns that simulator, flown: a batch's
    member and a sweep's run."""
    sim = Simulator(loop.scenario, label=label)
    sim.start(loop)
    fly_rest(sim, with_own_state(law))
    return sim


def with_own_state(law):
    """``law`` with its own copy of a :class:`CompiledLaw`'s parameters (a batch's members each
    start from them, and members flown on threads share no state); any other law as it is."""
    return law._replace(params=copy.deepcopy(law.params)) if isinstance(law, CompiledLaw) else law


_WITH_PARAMS = weakref.WeakKeyDictionary()  # Numba law(t, m) -> the function(t, m, params) that calls it


def _with_params(law):
    """The Numba ``function(t, m, params)`` of a ``law(t, m)`` (its parameters the empty tuple)."""
    function = _WITH_PARAMS.get(law)
    if function is None:
        function = _WITH_PARAMS[law] = numba.njit(lambda t, m, params: law(t, m))
    return function


class LawCallback(NamedTuple):
    """A compiled law's C callback (:data:`~airshipsim.sim.blocks.own_law.SIGNATURE`) and the Numba
    type of the parameters it unpacks."""

    cfunc: object  # a numba.cfunc
    params_type: object


_CALLBACKS = {}  # (function, parameters' Numba type) -> LawCallback, compiled once per process


def law_callback(law: CompiledLaw) -> LawCallback:
    """The C callback of ``law``: its own (a baseline's, cached on disk), or one that calls
    ``law.function`` with the measurement and the parameters it unpacks and writes its 6 values;
    a law that raises leaves NaN (the exception is not lost: :func:`fly_to_the_end` calls the law
    again from Python at that step).  Compiled once per function, parameters' type and process
    (not cached on disk: the cache's index would name the user's module)."""
    if law.callback is not None:
        return law.callback
    kind = numba.typeof(law.params)
    key = (law.function, kind)
    if key not in _CALLBACKS:
        _CALLBACKS[key] = LawCallback(_compile_callback(law.function, kind), kind)
    return _CALLBACKS[key]


def _compile_callback(function, kind):
    @numba.cfunc(SIGNATURE)
    def callback(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params):
        signal(f_cmd, 6)[:] = np.nan
        try:
            wrench = function(t, measured(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot),
                              unpack_params(params, kind))
        except Exception:  # noqa: BLE001 - the NaN tells the loop; fly_to_the_end raises it again
            return
        give_wrench(wrench, f_cmd)

    return callback


@block
def measured(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot):
    """The :class:`Measurement` at time ``t`` (s) of a law's C callback, from the pointers to the
    loop's signals it is given (:data:`~airshipsim.sim.blocks.own_law.SIGNATURE`)."""
    return Measurement(t, signal(x_hat, 6), signal(eta_hat, 7), signal(wind_hat, 3), signal(eta_d, 7),
                       signal(eta_d_dot, 7), signal(eta_d_ddot, 7))


@block
def give_wrench(wrench, f_cmd):
    """The 6 values of ``wrench`` into the callback's ``f_cmd`` pointer."""
    f = signal(f_cmd, 6)
    for i in range(6):
        f[i] = wrench[i]


def law_name(law) -> str:
    """The name a law gives its results."""
    return law.name if isinstance(law, CompiledLaw) else getattr(law, "__name__", "user")


def fly_to_the_end(sim: Simulator, law: CompiledLaw):
    """Fly the started ``sim`` to its end (or divergence) with a :class:`CompiledLaw`, called
    back from inside the paper's compiled loop (:func:`law_callback`, its parameters passed as
    :func:`~airshipsim.sim.blocks.own_law.pack_params` words); a law that raised raises its own
    exception, and a wrench that is not finite a ``ValueError`` naming the time."""
    spec = sim.loop.spec
    words = pack_params(law.params, law.callback.params_type if law.callback is not None else None)  # checked first
    callback = law_callback(law)
    done, code, sim.heading = cl.fly_steps(spec, sim.X, callback.cfunc.address, words.ctypes.data, sim.k, spec.n,
                                           sim.heading)
    if code == cl.NOT_FINITE:
        t = float(sim.loop.t[done])
        sim.k = done
        law.function(t, sim._measurement(), law.params)
        raise ValueError(f"the law {law_name(law)} returned a wrench that is not finite at t = {t:.2f} s")
    sim.k = done + 1 if code == cl.DIVERGED else done
    sim.status = exit_status(flight_message(sim.loop, sim.k)).value
