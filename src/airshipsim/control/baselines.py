"""The registry of baseline controllers flown through the law contract (not the paper's laws,
which are compiled into the loop): a name and a factory ``(scenario) -> law(t, m)``, one line each."""

from airshipsim.control.pid import PIDLaw

BASELINES = {
    "pid": lambda scenario: PIDLaw(scenario.controller.pid, scenario.simulation.dt),
}
