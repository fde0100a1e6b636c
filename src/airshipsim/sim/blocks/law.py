"""The law block: the unified framework's law (Table 2, eq. ``imple:13``) on what the loop
measured, or, continuous, on the true state at each RK4 stage.

Kinds (the controller, ``airshipsim.control.framework.VARIANTS``): ``bs``, ``smc``, ``bsmc``
and ``bsmc1``, which differ by their gains alone (``law_gains``); a law from outside the paper's
is the block's other variant (``airshipsim.sim.blocks.own_law``).

Contract: ``unified_law`` reads ``x_hat``, ``eta_hat``, ``wind_hat`` and the reference of the
``Signals`` and writes the wrench ``f_cmd`` and the paper's errors ``z1``, ``z1_dot``, ``z2``,
``sigma``; its state is ``LawWork`` (the density anchor, its scratch).  Records ``f_cmd``,
``z1``, ``z2`` and ``sigma`` (``record_law``).
"""

from typing import NamedTuple

import numpy as np

from airshipsim.control.airship_law import LawWork, airship_law, make_law_work
from airshipsim.control.framework import Gains, LawGains, SwitchingLaw, law_gains
from airshipsim.control.tables import Controller
from airshipsim.jit import block
from airshipsim.model.airship import PlantParams, law_model
from airshipsim.model.atmosphere import isa_density_anchored
from airshipsim.model.dynamics import air_density
from airshipsim.model.state import POSE, VELOCITY
from airshipsim.sim.blocks.context import BuildContext
from airshipsim.sim.integrate import copy_into

SWITCHING = {"sign": SwitchingLaw.SIGN, "sat": SwitchingLaw.SAT, "none": SwitchingLaw.NONE}  # configuration.switching


class LawParams(NamedTuple):
    gains: LawGains  # the gains of the controller's variant
    plant: PlantParams  # the plant as the law believes it (controller.model_error)


def make(table: Controller, context: BuildContext) -> tuple[LawParams, LawWork]:
    """The law ``context.controller`` with the gains of the ``[controller]`` ``table``, the
    switching of ``context.configuration``, and the airship's model with the table's
    ``model_error`` (the block's contract, ``sim/blocks/context.py``)."""
    gains = Gains(K1=np.array(table.K1), Lambda1=np.array(table.Lambda1), Lambda2=np.array(table.Lambda2),
                  Lambda_s=np.array(table.Lambda_s), switching=SWITCHING[context.configuration.switching],
                  epsilon=table.epsilon, variable_gain=table.variable_gain, rho0=table.rho0)
    law = LawParams(law_gains(gains, context.controller, table.reference_acceleration),
                    law_model(context.airship, context.scenario))
    return law, make_law_work()


@block
def unified_law(law_params, bus, law_work):
    """The paper's law (Table 2) on what the loop measured: the wrench into ``bus.f_cmd``."""
    Pc = law_params.plant
    rho = isa_density_anchored(-bus.eta_hat[2], Pc.temperature_offset, law_work.anchor)
    airship_law(Pc, law_params.gains, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, bus.eta_d_ddot,
                rho, bus.f_cmd, bus.z1, bus.z1_dot, bus.z2, bus.sigma, law_work)


@block
def law_on_true_state(law_params, X, wind, bus, law_work):
    """The law evaluated on the true state and wind (ideal sensing); wrench into ``bus.f_cmd``."""
    Pc = law_params.plant
    airship_law(Pc, law_params.gains, X[VELOCITY], X[POSE], wind, bus.eta_d, bus.eta_d_dot, bus.eta_d_ddot,
                air_density(Pc, X), bus.f_cmd, bus.z1, bus.z1_dot, bus.z2, bus.sigma, law_work)


@block
def record_law(k, bus, rec):
    """The law's record fields at step ``k``: its wrench and the paper's errors (``z2`` if kept)."""
    copy_into(bus.f_cmd, rec.f_cmd[k])
    copy_into(bus.z1, rec.z1[k])
    if rec.z2.shape[0] > 0:
        copy_into(bus.z2, rec.z2[k])
    copy_into(bus.sigma, rec.sigma[k])
