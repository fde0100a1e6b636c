"""airshipsim: 6-DOF robotic-airship simulation and the unified BS/SMC/BSMC control framework.

The plant follows section II of Vieira, de Paiva, Moriguchi & Carvalho, "Unified Backstepping
Sliding Mode Framework for Airship Control Design" (eq. ``dinamica:airship:reformulada`` and
``final:aceleracao``); see ``docs/model.md`` for the map from each term to the code.

The public names import lazily (PEP 562): ``import airshipsim`` or the command line's ``--help``
costs no Numba, SciPy or python-control import until a name that needs them is used.
"""

import sys
from importlib import import_module

_PUBLIC = {
    "__version__": "airshipsim.version",  # importlib.metadata costs 50 ms: the command's first moments are Ctrl-C's
    "Airship": "airshipsim.model.airship",
    "load_airship": "airshipsim.model.airship",
    "trim": "airshipsim.analysis.trim",
    "linearize": "airshipsim.analysis.linearize",
    "to_nlsys": "airshipsim.analysis.nlsys",
    "operating_point": "airshipsim.analysis.nlsys",
    "open_result": "airshipsim.sim.files",
    "load_scenario": "airshipsim.sim.scenario",
    "simulate": "airshipsim.sim.simulate",
    "batch": "airshipsim.sim.batch",
    "Simulator": "airshipsim.sim.stepper",
    "CompiledLaw": "airshipsim.control.law_contract",
    "Measurement": "airshipsim.control.law_contract",
    "CONTROLLERS": "airshipsim.control.registry",
    "sweep": "airshipsim.studies.engine",
    "tune": "airshipsim.studies.tune",
}

__all__ = list(_PUBLIC)


_SUBPACKAGES = {"analysis", "control", "examples", "guidance", "io", "model", "plots", "reproduce", "sim", "studies",
                "wind", "cli", "jit", "envs"}


def __getattr__(name):
    if name in _PUBLIC:
        value = getattr(import_module(_PUBLIC[name]), name)
    elif name in _SUBPACKAGES:
        value = import_module(f"airshipsim.{name}")
    else:
        raise AttributeError(f"module 'airshipsim' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)


if "gymnasium" in sys.modules:  # a Gymnasium user: the environments' ids, at no import cost to others
    import_module("airshipsim.envs")
