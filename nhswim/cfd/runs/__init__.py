"""Run control: the case registry, run folders, checkpoints, series and snapshots.

- :mod:`~nhswim.cfd.runs.registry` -- the case names and option ranges,
  without the solver (the command line builds its parser from them);
- :mod:`~nhswim.cfd.runs.cases` -- the named flow cases and their
  configurations;
- :mod:`~nhswim.cfd.runs.stepper` -- the contract of what the run loop
  drives (:class:`~nhswim.cfd.runs.stepper.Stepper`): the bare solver, a flow
  with bodies, the slot car;
- :mod:`~nhswim.cfd.runs.run` -- running a case into a run folder, resuming
  it from its newest valid checkpoint, and its status;
- :mod:`~nhswim.cfd.runs.table` -- several slot-car cases, one folder each,
  serially or on an executor.
"""
