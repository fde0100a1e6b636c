"""The control room: the unified BS / SMC / BSMC framework (section III of the paper) and the
airship law (``framework``, ``airship_law``, ``siso``), the contract of a law from outside
(``law_contract``, ``law_callback``) and the registry of every controller by name (``registry``).

Nothing is imported here: the command line reads the registry without loading the compiled law.
"""
