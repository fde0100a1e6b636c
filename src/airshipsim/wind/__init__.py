"""Wind: mean wind, wind shifts and Dryden turbulence, sampled before the simulation loop."""

from airshipsim.wind.dryden import DrydenTurbulence, mil_8785c_intensities, mil_8785c_scale_lengths
from airshipsim.wind.mean import MeanWind, WindShift, wind_vector

__all__ = ["DrydenTurbulence", "MeanWind", "WindShift", "wind_vector",
           "mil_8785c_intensities", "mil_8785c_scale_lengths"]
