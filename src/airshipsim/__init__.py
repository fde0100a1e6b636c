"""airshipsim: 6-DOF robotic-airship simulation and the unified BS/SMC/BSMC control framework.

The plant follows section II of Vieira, de Paiva, Moriguchi & Carvalho, "Unified Backstepping
Sliding Mode Framework for Airship Control Design" (eq. ``dinamica:airship:reformulada`` and
``final:aceleracao``); see ``docs/model.md`` for the map from each term to the code.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("airshipsim")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

from airshipsim.model.airship import Airship, load_airship  # noqa: E402
from airshipsim.analysis.trim import trim  # noqa: E402
from airshipsim.analysis.linearize import linearize  # noqa: E402
from airshipsim.sim.scenario import load_scenario  # noqa: E402
from airshipsim.sim.simulate import batch, simulate  # noqa: E402
from airshipsim.sim.stepper import Simulator  # noqa: E402

__all__ = ["Airship", "load_airship", "trim", "linearize", "load_scenario", "simulate", "batch", "Simulator", "__version__"]
