"""Baseline controllers beside the paper's laws, flown through the law contract ``law(t, m)``.

Each is one module with a factory ``law(scenario)`` and one line of the registry
``airshipsim.control.registry.CONTROLLERS`` (a ``module:function`` name, imported when flown, so that
the simulation core does not depend on what the baselines use, such as the linearisation)."""
