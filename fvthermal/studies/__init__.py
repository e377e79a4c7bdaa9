"""Design studies on the damper model (README, "Design studies"): sweeps, uncertainty bands, temperature limits.

* :mod:`fvthermal.studies.params` — ``KEY=SPEC`` parameters (lists, ranges,
  distributions), their designs (grid, Latin hypercube) and how a point's
  values are written into a configuration (:func:`~fvthermal.studies.params.apply_values`);
* :mod:`fvthermal.studies.executor` — the points run on a local process pool
  or on a Dask distributed cluster (``dask.distributed``, the ``dist`` extra);
* :mod:`fvthermal.studies.sweep` — ``fvthermal sweep``: one table of inputs
  and results, each point written as it finishes (``--resume``);
* :mod:`fvthermal.studies.uncertainty` — ``fvthermal uncertainty``: every
  probe's history as a mean and a 5–95 % band, and which input drives it;
* :mod:`fvthermal.studies.limits` — ``[limits]`` of parts and fluids, the
  margin to each and the time it is first crossed, and ``fvthermal limit``:
  the largest scale of the test wave that keeps every limit;
* :mod:`fvthermal.studies.bench` — a 100-point sweep, local pool against a
  Dask ``LocalCluster`` on the same cores (for ``benchmarks/run.py``).

Importing this package imports none of its modules (no numpy, scipy or dask).
"""

__all__ = ["params", "executor", "sweep", "uncertainty", "limits", "bench"]
