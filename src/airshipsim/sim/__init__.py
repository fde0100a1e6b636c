"""Simulation: the compiled integrator and the Python facades around it."""
