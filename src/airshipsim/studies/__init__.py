"""Monte Carlo robustness studies and parameter sweeps (``airshipsim sweep``, ``airshipsim.sweep``)."""

from airshipsim.studies.engine import sweep

__all__ = ["sweep"]
