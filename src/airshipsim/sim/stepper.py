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

import numba
import numpy as np
import xarray as xr

from airshipsim.callbacks import pack_params
from airshipsim.control.law_callback import law_callback
from airshipsim.control.law_contract import CompiledLaw, Measurement, as_compiled, law_name, with_own_state
from airshipsim.io.errors import InputError
from airshipsim.io.tables import integer
from airshipsim.model.inputs import MODES
from airshipsim.sim import closed_loop as cl
from airshipsim.sim.build import build_loop
from airshipsim.sim.ending import flight_message
from airshipsim.sim.result import ExitStatus, exit_status, labelled_result
from airshipsim.sim.scenario import Scenario, resolve_scenario

RUNNING = "running"
COMPLETED, DIVERGED, STOPPED = ExitStatus.COMPLETED.value, ExitStatus.DIVERGED.value, ExitStatus.STOPPED.value
TOUCHED_DOWN, CRASHED = ExitStatus.TOUCHED_DOWN.value, ExitStatus.CRASHED.value


class Simulator:
    """One scenario flown a step at a time (see the module docstring).

    Parameters
    ----------
    scenario : str, path or Scenario
        The scenario to fly: a bundled name, a TOML file or a ``Scenario``.
    label : str, default ``"user"``
        The law's name in the result (its ``controller`` attribute).
    gains_of : str, default ``"bsmc"``
        The law of the framework whose gains define the recorded ``z2`` and ``sigma`` and the
        Lyapunov diagnostics, the paper's quantities whatever law flies.
    """

    def __init__(self, scenario, label: str = "user", gains_of: str = "bsmc"):
        self.scenario, self.label, self.gains_of = resolve_scenario(scenario), label, gains_of
        self.loop = None

    def reset(self, seed: int | None = None) -> Measurement:
        """Draw the wind, turbulence and noise of a seed and start the flight.

        Parameters
        ----------
        seed : int, optional
            The seed (default: the scenario's).

        Returns
        -------
        Measurement
            What the law sees at ``t = 0``.
        """
        scenario = self.scenario
        if seed is not None:
            data = scenario.model_dump(exclude_none=True)
            data["simulation"]["seed"] = integer("reset: seed", seed)
            scenario = Scenario.model_validate(data)
        return self.start(build_loop(scenario, self.gains_of))

    def start(self, loop) -> Measurement:
        """Start flying a drawn loop (a batch's member, a sweep's run).

        Parameters
        ----------
        loop : Loop
            Drawn for this simulator's scenario with the gains of ``gains_of``
            (``airshipsim.sim.build.draw``).

        Returns
        -------
        Measurement
            What the law sees at its first step.
        """
        spec = loop.spec
        if spec.actuation.params.continuous:
            raise InputError(f"scenario {loop.scenario.name}: key 'configuration.control' = 'continuous': a law "
                             "from outside the loop is sampled; set it to 'sampled' (or use config = 'actual')")
        self.loop = loop
        self.X = self.loop.X0.copy()
        self.k, self.status = 0, RUNNING
        self._step = None  # the kernel's entry for these types, at the first step (_compiled)
        _, _, self.heading = cl.fly_steps(spec, self.X, cl.OUTSIDE, 0, -1, -1, 0.0)  # observe step 0
        return self._measurement()

    def step(self, command) -> tuple[Measurement, str]:
        """Hold a command over one step.

        Parameters
        ----------
        command : array_like
            The wrench (6 values: ``Fx, Fy, Fz`` in N, ``Mx, My, Mz`` in N m, body axes, through
            the scenario's actuation), or in actuator mode the ten actuator commands
            (``delta_e, delta_r`` rad, ``delta_1..4`` N, ``delta_v1..4`` rad: saturation and
            lag, no allocation).

        Returns
        -------
        measurement : Measurement
            What the law sees at the next step.
        status : str
            ``running``, ``completed`` (the scenario's duration is flown), ``touched down`` or
            ``crashed`` (on the ground, sim/blocks/ground.py) or ``diverged``.
        """
        if self.loop is None or self.status != RUNNING:
            raise RuntimeError("call reset() first (and again after the run ended)")
        spec = self.loop.spec
        values = self._checked_command(command, self.label)
        if values.size == 10:
            spec.actuation.work.u_cmd[:], spec.actuation.work.direct[0] = values, 1.0
        else:
            spec.bus.f_cmd[:], spec.actuation.work.direct[0] = values, 0.0
        if self._step is None:
            self._step = _compiled(cl.loop_kernel(cl.shape_of(spec)), (spec, self.X, cl.OUTSIDE, 0, self.k, self.k, self.heading))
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

    def _checked_command(self, command, law: str, actuators: bool = True) -> np.ndarray:
        """``command`` as the float array a step takes: 6 real values (the wrench), or 10 in
        actuator mode (if ``actuators``); else a ``ValueError`` naming the law ``law``, what it
        gave and what is expected (a 2x3 array, a complex or a text value is refused, not reshaped
        or cast)."""
        sizes = (6, 10) if actuators and self.loop.mode == MODES["actuator"] else (6,)
        expected = "6 values Fx, Fy, Fz, Mx, My, Mz" + (" (or the 10 actuator commands)" if len(sizes) == 2 else "")
        try:
            values = np.asarray(command)
        except (ValueError, TypeError):
            values = np.empty(0, dtype=object)
        if values.ndim != 1 or values.size not in sizes or values.dtype.kind not in "iuf":
            shown = " ".join(repr(command).split())  # one line
            raise ValueError(f"the law {law} must return {expected} as real numbers; got {shown} (shape "
                             f"{values.shape}, {values.dtype})")
        return values.astype(float)

    def _measurement(self) -> Measurement:
        bus = self.loop.spec.bus
        return Measurement(float(self.loop.t[self.k]), bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot,
                           bus.eta_d_ddot)

    def outcome(self) -> tuple[str, ExitStatus]:
        """How what was flown so far (its last step ``self.k``) ended.

        Returns
        -------
        message : str
            What happened, with the time.
        status : ExitStatus
            ``stopped`` while the flight is still running.
        """
        loop, done = self.loop, self.k
        if self.status == RUNNING:
            return f"stopped at t = {loop.t[done]:.2f} s by the caller", ExitStatus.STOPPED
        message = flight_message(loop, done)
        return message, exit_status(message)

    def result(self) -> xr.Dataset:
        """The labelled result of what was flown so far.

        Returns
        -------
        xarray.Dataset
            As ``airshipsim.simulate``'s, up to the last step flown.
        """
        if self.loop is None:
            raise RuntimeError("call reset() first: nothing has been flown")
        loop, done = self.loop, self.k
        message, status = self.outcome()
        return labelled_result(loop.scenario, self.label, loop.airship, loop.t[: done + 1], loop.wind[: done + 1, 0:3],
                               loop.record, done, loop.mode, message, status)


def _compiled(dispatcher, args):
    """The compiled entry point of ``dispatcher`` for these arguments (compiled or loaded from the
    cache once): calling it skips Numba's per-call type dispatch, which would type the whole
    LoopSpec (a hundred arrays) at every step, half the step API's cost per step.  With
    ``NUMBA_DISABLE_JIT=1`` (plain Python, ``airshipsim.jit``) the function itself."""
    if numba.config.DISABLE_JIT:
        return dispatcher
    return dispatcher.compile(tuple(numba.typeof(a) for a in args))


def fly_law(scenario: Scenario, law) -> xr.Dataset:
    """Fly ``law(t, m)`` returning the 6 wrench values (``fly_rest``); the recorded errors and
    diagnostics are those of the scenario's BSMC gains, as with the step API."""
    sim = Simulator(scenario, label=law_name(law))
    sim.reset()
    fly_rest(sim, law)
    return sim.result()


def fly_rest(sim: Simulator, law):
    """Fly the started ``sim`` to its end (or divergence) with ``law``: a Numba function or a
    ``CompiledLaw`` called back from inside the paper's compiled loop (``fly_to_the_end``;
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


def fly_drawn(loop, law, label: str) -> Simulator:
    """Fly a drawn loop (``airshipsim.sim.build.draw``, the gains of BSMC) with a law from
    outside the paper's, with its own copy of a ``CompiledLaw``'s parameters, through a
    ``Simulator`` started on it (``fly_rest``); returns that simulator, flown: a batch's
    member and a sweep's run."""
    sim = Simulator(loop.scenario, label=label)
    sim.start(loop)
    fly_rest(sim, with_own_state(law))
    return sim


def fly_to_the_end(sim: Simulator, law: CompiledLaw):
    """Fly the started ``sim`` to its end (or divergence) with a ``CompiledLaw``, called
    back from inside the paper's compiled loop (``law_callback``, its parameters passed as
    ``pack_params`` words); a law that raised raises its own
    exception, and a wrench that is not finite a ``ValueError`` naming the time.  The law is called
    once from Python first, on a copy of its parameters, to check what it returns: the callback
    reads 6 values and cannot tell a shorter array."""
    spec = sim.loop.spec
    words = pack_params(law.params, law.callback.params_type if law.callback is not None else None)  # checked first
    trial = law.function(float(sim.loop.t[sim.k]), sim._measurement(), copy.deepcopy(law.params))  # its own state
    sim._checked_command(trial, law.name, actuators=False)  # the callback reads 6 values, whatever it returns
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
