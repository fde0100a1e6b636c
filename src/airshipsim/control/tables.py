"""The law's tables of a scenario: ``[controller]``, the unified law's gains and the errors of the
law's model (``[controller.model_error]``), and under each registered controller's name its own
gains table (``control/registry.py``: ``Controller.table``)."""

from pydantic import field_validator

from airshipsim.control.framework import PAPER_GAINS
from airshipsim.control.registry import CONTROLLERS
from airshipsim.io.tables import Strict, WithAdded, key, within
from airshipsim.model.ranges import MAX_GAIN
from airshipsim.plugin import import_named


def _seven(value):
    """A scalar gain becomes seven equal diagonal entries."""
    if isinstance(value, (int, float)):
        return [float(value)] * 7
    return value


class ModelError(Strict):
    """What the law's model gets wrong (0 and 1: the exact model); see
    ``airshipsim.model.airship.model_params``.  The framework's laws use this model; the LQR
    baseline is designed on it; the PID has none."""

    weighting_mass: float = key(0.0, "kg", "added to the law's weighting mass m_w (buoyancy error; within 100 kg, "
                                "twice the airship's displaced air)", ge=-100, le=100)
    aerodynamics_scale: float = key(1.0, "1", "factor on the law's F_a1 coefficients", gt=0, le=10)
    mass_scale: float = key(1.0, "1", "factor on the law's rigid-body mass (an inertia error: the static "
                            "balance keeps weighting_mass)", gt=0, le=10)
    inertia_scale: float = key(1.0, "1", "factor on the law's inertia J_CV", gt=0, le=10)
    added_mass_scale: float = key(1.0, "1", "factor on the law's added masses (hull and fins)", ge=0, le=10)
    cg_offset: list[float] = key([0.0, 0.0, 0.0], "m", "added to the law's centre of gravity (body x, y, z)",
                                 min_length=3, max_length=3)

    @field_validator("cg_offset")
    @classmethod
    def _within_the_hull(cls, value):
        if any(abs(v) > 5.0 for v in value):
            raise ValueError("a CG offset beyond 5 m is outside any airship of this kind")
        return value


SEVEN = "diagonal over N, E, D, q0..q3 (a number: all seven; each from 0 to 1e4)"
GAINS = list[within(0, MAX_GAIN)]


class Controller(WithAdded):
    """``[controller]``: the unified law's gains and the law's model; a registered controller's
    gains table (``control/registry.py``: ``Controller.table``) sits under its name,
    ``[controller.pid]``, ``[controller.lqr]``."""

    added_what, registered_by = "controller's gains table", "airshipsim.control.registry.register"
    K1: GAINS = key(PAPER_GAINS["K1"], "1/s", f"K1 of eq. ganha:padrao, {SEVEN}", min_length=7, max_length=7)
    Lambda1: GAINS = key(PAPER_GAINS["Lambda1"], "1/s^2", f"Lambda1, {SEVEN}", min_length=7, max_length=7)
    Lambda2: GAINS = key(PAPER_GAINS["Lambda2"], "1/s", f"Lambda2, {SEVEN}", min_length=7, max_length=7)
    Lambda_s: GAINS = key(PAPER_GAINS["Lambda_s"], "m/s^2 or 1/s^2", f"switching gain Lambda_s, {SEVEN}",
                          min_length=7, max_length=7)
    epsilon: float = key(PAPER_GAINS["epsilon"], "m/s or 1/s", "boundary layer of the sat smoothing (eq. suavizacao)",
                         gt=0, le=10)
    variable_gain: bool = key(False, "", "the variable switching gain rho(z) = max|Lambda1 z1| + rho0")
    rho0: float = key(PAPER_GAINS["rho0"], "m/s^2", "rho0 of the variable switching gain", ge=0, le=MAX_GAIN)
    reference_acceleration: bool = key(True, "", "feed the reference acceleration eta_d'' forward")
    model_error: ModelError = ModelError()

    _broadcast = field_validator("K1", "Lambda1", "Lambda2", "Lambda_s", mode="before")(_seven)

    @classmethod
    def added_tables(cls):
        return {name: import_named(c.table) for name, c in CONTROLLERS.items() if c.table is not None}

    def gains_of(self, name: str):
        """The ``[controller.NAME]`` table of the registered controller ``name``: the scenario's, or
        its table's defaults."""
        given = self.added.get(name)
        return given if given is not None else import_named(CONTROLLERS[name].table)()
