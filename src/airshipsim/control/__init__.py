"""The unified BS / SMC / BSMC framework (section III of the paper) and the airship law."""

from airshipsim.control.framework import VARIANTS, Gains, LawGains, SwitchingLaw, TwoBlockLaw, law_gains
from airshipsim.control.siso import SISOChain

__all__ = ["VARIANTS", "Gains", "LawGains", "SwitchingLaw", "TwoBlockLaw", "law_gains", "SISOChain"]
