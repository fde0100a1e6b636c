"""The blocks of the closed loop, one module each (docs/architecture.md, "The loop as blocks").

Every block has the same contract:

* a ``Params`` named tuple (built once per run by the module's ``make_*`` function from the
  scenario: what no step changes, the seed's noise tables included) whose ``kind`` field selects
  the variant;
* a ``Work`` named tuple of preallocated scratch and state (nothing is allocated per step);
* one compiled function that dispatches on ``kind`` (an ``if`` per variant: the registry line of a
  new variant), reads its inputs from and writes its outputs to the loop's
  ``Signals``;
* its record fields (the ``block`` column of ``airshipsim.sim.record.RECORD_FIELDS``).

The blocks are compiled with ``inline="always"`` into the loop's step, so the split costs no
time per step.
"""
