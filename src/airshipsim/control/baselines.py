"""The registry of baseline controllers flown through the law contract (not the paper's laws,
which are compiled into the loop): a name and a factory ``(scenario) -> law(t, m)``, one line each."""

from airshipsim.control.lqr import LQRLaw, schedule
from airshipsim.control.pid import PIDLaw
from airshipsim.model.airship import load_airship

BASELINES = {
    "pid": lambda scenario: PIDLaw(scenario.controller.pid, scenario.simulation.dt),
    "lqr": lambda scenario: LQRLaw(*schedule(load_airship(scenario.airship, scenario.airship_changes),
                                             scenario.controller.lqr)),
}
