"""Fidelity tools: the paper's sensitivity study, calibration against measurements, and the validation report.

* :mod:`~fvthermal.calibration.sensitivity` — each correlation group's coefficient
  multiplied by a factor in turn (Ramos et al. 2005 §5, docs/model.md §7), and
  local derivatives d(T_probe)/d(p) of any numeric parameter;
* :mod:`~fvthermal.calibration.calibrate` — bounded least squares of chosen
  parameters on measured final values or histories, with standard errors and
  correlations from the Jacobian, log-space coefficients, priors, identification
  and fits across several configurations;
* :mod:`~fvthermal.calibration.discretisation` — the mesh's discretisation error
  from one refinement level finer (``fvthermal run --mesh-error``, ``calibrate``);
* :mod:`~fvthermal.calibration.validation` — docs/validation.md: damper A of
  Table 1 against this model and the paper's (``python -m fvthermal.calibration.validation``).

The commands ``fvthermal sensitivity`` and ``fvthermal calibrate`` are thin
wrappers (:mod:`fvthermal.commands.sensitivity`, :mod:`fvthermal.commands.calibrate`).
"""

__all__ = ["calibrate", "discretisation", "sensitivity", "validation"]
