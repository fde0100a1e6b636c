"""The metrics room: what a flight is measured by (``run``, its compiled sweeps ``elements``) and
the intervals their means and shares over seeds are given (``intervals``), for the reproduction,
the sweeps and the tuning studies alike."""
