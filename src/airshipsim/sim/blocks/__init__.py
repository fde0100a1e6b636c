"""The blocks of the closed loop, one module each (docs/architecture.md, "The loop as blocks").

Every block has the same contract:

* a ``Params`` named tuple (what no step changes, the seed's noise tables included) whose
  ``kind`` field selects the variant, and a ``Work`` named tuple of preallocated scratch and
  state (nothing is allocated per step), both made by the module's
  ``make(table, context) -> (Params, Work)`` from its scenario table and the ``BuildContext``
  (``sim/blocks/context.py``: what it reads of the flight and of the blocks made before it);
* one compiled function that dispatches on ``kind`` (an ``if`` per variant: the registry line of a
  new variant), reads its inputs from and writes its outputs to the loop's
  ``Signals``;
* its record fields (the ``block`` column of ``airshipsim.sim.record.RECORD_FIELDS``).

The blocks are compiled with ``inline="always"`` into the loop's step, so the split costs no
time per step.
"""
