"""The paper's law (Table 2, eq. ``imple:13``) as a law of the step API's contract ``law(t, m)``.

The same compiled ``airshipsim.control.airship_law.airship_law`` the loop runs, called from
Python on the measurement: a policy for the Gymnasium environments (``airshipsim.envs``), a
reference for your own laws, and a check of the contract (flown through the step API it gives the
built-in loop's flight bit for bit).
"""

import numpy as np

from airshipsim.control.airship_law import airship_law
from airshipsim.model.atmosphere import isa_density_anchored
from airshipsim.sim.blocks import law
from airshipsim.sim.build import flight_context


class PaperLaw:
    """The paper's law as a law of the contract: ``law(t, m)`` returns the wrench (6,).

    Parameters
    ----------
    scenario : Scenario
        Its gains and the law's model (``controller.model_error``).
    controller : {"bs", "smc", "bsmc", "bsmc1"}, default ``"bsmc"``
        The law of the unified framework.
    """

    def __init__(self, scenario, controller: str = "bsmc"):
        law_params, self.law_work = law.make(scenario.controller, flight_context(scenario, controller))
        self.__name__ = controller
        self.law_plant, self.gains = law_params.plant, law_params.gains
        self.f = np.zeros(6)
        self.errors = [np.zeros(7) for _ in range(4)]  # z1, z1_dot, z2, sigma

    def __call__(self, t, m) -> np.ndarray:
        rho = isa_density_anchored(-m.eta_hat[2], self.law_plant.temperature_offset, self.law_work.anchor)
        airship_law(self.law_plant, self.gains, m.x_hat, m.eta_hat, m.wind_hat, m.eta_d, m.eta_d_dot, m.eta_d_ddot, rho, self.f,
                    *self.errors, self.law_work)
        return self.f
