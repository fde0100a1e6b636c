"""Worked examples; each is a function ``run(plot=False)`` that the tests call."""
