"""Result folders: what a run leaves behind for people (and programs) to look at.

A result folder holds

========================  ================================================================
``config.toml``           the resolved configuration (every default filled in)
``summary.json``          the run's summary (as ``fvthermal run --json``) plus ``"version"``
``solution.npz``          the full :class:`~fvthermal.solution.Solution`, binary, bit-exact
``history.csv``           ``time_s,<volume>_K,...``: every volume's temperature [K] (see below)
``probes.csv``            ``time_s,<probe>_K,...,<probe>_C,...`` (if the run has probes)
``reservoir.csv``         ``time_s,oil_volume_m3,oil_level_m,...,gas_pressure_Pa,...``: the oil's volume m/rho(T), the
                          free surface, the gas volume, pressure and force (if the damper has a gas space;
                          :func:`fvthermal.damper.expansion.reservoir_state`)
``profiles.json``         axial profiles: ``{part: {"z_m": [...], "names": [...], "extent_m": ...}}`` (if given)
``ledger.json``           the energy ledger [J]
``solver.json``           the solver statistics
``FAILED``                only in a failed run's folder: why (one line), e.g. an energy ledger that does not close
``COMPLETE``              written last: the folder is complete (JSON: format, version, files, ``failed``)
========================  ================================================================

A failed run (:func:`ledger_failure`: a relative energy residual above :data:`LEDGER_TOLERANCE`) still
writes its folder for inspection, marked: the ``FAILED`` file, ``"failed": "<reason>"`` in ``summary.json``
and ``COMPLETE``. It never replaces an earlier result: if the folder exists, it goes to a sibling
``<name>.failed`` (replacing only an earlier failed folder of that name).

What people read is always written: the probes, the temperatures of every volume at the output times (the
profiles, in ``solution.npz``), the final state (``summary.json``), the ledger. The full history, the text
``history.csv`` and the path heat rates ``Q`` in ``solution.npz``, is written when asked for
(``full_history=True``, ``fvthermal run --full-history``) or when it is small (by default, at most
:data:`HISTORY_AUTO_VALUES` temperatures, ~40 MB of text: every network of a few thousand volumes); a refined run
(10^5 volumes: 186 MB of text, 12 s to write) leaves it out unless asked, and says so in ``COMPLETE``
(``"history": "omitted"``) and in ``summary.json`` (``"history"``).

Temperatures are kelvin everywhere except the ``_C`` columns of ``probes.csv``.
Numbers in the CSV files are written with the shortest representation that
reads back to the same double (``repr``), so the CSV files are exact too.
JSON files are strict JSON: a non-finite number (the ``inf`` end time of a
steady-state result, ``t = [0, inf]``) is written as ``null``; the binary
``solution.npz`` keeps it exactly.

A write is atomic: everything goes into a hidden temporary sibling folder
(same parent, name starting with ``"."``) that is renamed to its final name
when complete. An existing folder is refused (:class:`ResultExistsError`)
unless ``force=True``; then the old folder is moved aside, the new one moved
in, and only then the old one deleted, so a failed run never loses an earlier
result. ``force`` replaces only an earlier result folder (or an empty one),
never an arbitrary directory.

This module writes; the folder checks live in :mod:`fvthermal._results_folder`, the reading back in
:mod:`fvthermal._results_read`, the JSON and TOML text in :mod:`fvthermal._results_text`; every name is
imported from here.

>>> text = toml_dumps({"title": "a", "geometry": {"rod": {"d_m": 0.022}}, "probe": [{"name": "T_top"}]})
>>> print(text)
title = "a"
<BLANKLINE>
[geometry.rod]
d_m = 0.022
<BLANKLINE>
[[probe]]
name = "T_top"
<BLANKLINE>
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import shutil
import uuid
from pathlib import Path

import numpy as np

from ._results_folder import (
    _FAILED,
    _MARKER,
    OutputNotWritableError,
    ResultExistsError,
    _is_result_dir,  # noqa: F401 (re-exported: this module's name before the split)
    _remove_stale_temporaries,
    check_output_dir,
    check_writable,
)
from ._results_read import CorruptResultError, IncompleteResultError, LoadedResult, _load_files, load_result
from ._results_text import JSON_INDENT_MAX_ITEMS, _json_text, jsonable, toml_dumps  # noqa: F401 (re-exported)
from .solution import Solution, SolverStats

__all__ = [
    "FORMAT",
    "HISTORY_AUTO_VALUES",
    "IncompleteResultError",
    "history_note",
    "history_written",
    "LoadedResult",
    "CorruptResultError",
    "OutputNotWritableError",
    "ResultExistsError",
    "check_output_dir",
    "check_writable",
    "damper_profiles",
    "jsonable",
    "LEDGER_TOLERANCE",
    "ledger_failure",
    "load_result",
    "toml_dumps",
    "write_damper_result",
    "write_result",
]

#: Version of the result folder's layout (recorded in ``COMPLETE``).
FORMAT = 1
#: Without ``full_history``, the full history is written when it holds at most this many temperatures.
HISTORY_AUTO_VALUES = 2_000_000
#: The largest relative energy residual of a run that is not failed (the solvers close it to ~1e-12).
LEDGER_TOLERANCE = 1e-6


def ledger_failure(solution, tolerance: float = LEDGER_TOLERANCE) -> str | None:
    """Why ``solution`` is failed (its energy ledger does not close: ``|residual| > tolerance``, or not finite), or None."""
    led = getattr(solution, "ledger", None)
    if led is None or (solution.meta or {}).get("steady"):
        return None
    r = float(led.residual)
    if math.isfinite(r) and abs(r) <= tolerance:
        return None
    return (f"the energy ledger does not close: relative residual {r:.3g}; allowed: |residual| <= {tolerance:g} "
            "(the numbers of this run are not trustworthy: refine the model or the step, or report it)")


# ---------------------------------------------------------------------------------------- checks
def _check_solution(solution: Solution, probes: dict | None) -> None:
    t = np.asarray(solution.t, dtype=float)
    T = np.asarray(solution.T, dtype=float)
    nt, n = len(t), len(solution.names)
    if T.shape != (nt, n):
        raise ValueError(f"solution.T has shape {T.shape}, expected ({nt}, {n}) = (times, volumes)")
    if np.any(np.isnan(t)) or np.any(np.isneginf(t)):
        raise ValueError("solution.t contains NaN or -inf; refusing to write the result")
    bad = ~np.isfinite(T)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise ValueError(f"volume {solution.names[j]!r} has a non-finite temperature ({T[i, j]!r} K at t = {t[i]!r} s); "
                         f"refusing to write a result with NaN or inf temperatures")
    M = np.asarray(solution.M, dtype=float)
    if M.shape != (nt, n) or not np.all(np.isfinite(M)):
        raise ValueError(f"solution.M must be finite with shape ({nt}, {n})")
    for arr, names, what in ((solution.Q, solution.path_names, "path"), (solution.source_Q, solution.source_names, "source")):
        if arr is None:
            continue
        arr = np.asarray(arr, dtype=float)
        if arr.shape != (nt, len(names)):
            raise ValueError(f"{what} heat rates have shape {arr.shape}, expected ({nt}, {len(names)})")
        bad = ~np.isfinite(arr)
        if bad.any():
            i, j = np.argwhere(bad)[0]
            raise ValueError(f"{what} {names[j]!r} has a non-finite heat rate at t = {t[i]!r} s; refusing to write the result")
    for name, v in (probes or {}).items():
        v = np.asarray(v, dtype=float)
        if v.shape != (nt,):
            raise ValueError(f"probe {name!r}: {v.shape} values, expected ({nt},) (one per output time)")
        if not np.all(np.isfinite(v)):
            raise ValueError(f"probe {name!r} has non-finite temperatures; refusing to write the result")



# ---------------------------------------------------------------------------------------- writer steps
def _write_text(path: Path, text: str) -> None:
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())


def _write_config(d: Path, config_resolved: dict) -> str:
    _write_text(d / "config.toml", "# resolved fvthermal configuration (every default filled in); temperatures in K\n"
                + toml_dumps(config_resolved))
    return "config.toml"


def _write_summary(d: Path, summary: dict) -> str:
    from . import __version__

    _write_text(d / "summary.json", _json_text({**summary, "version": __version__}))
    return "summary.json"


def _stats_dict(stats: SolverStats) -> dict:
    return dataclasses.asdict(stats)


def _write_npz(d: Path, solution: Solution, full_history: bool = True) -> str:
    arrays = {
        "t": np.asarray(solution.t, dtype=float),
        "T": np.asarray(solution.T, dtype=float),
        "M": np.asarray(solution.M, dtype=float),
        "names": np.array([str(n) for n in solution.names], dtype=str),
        "path_names": np.array([str(n) for n in solution.path_names], dtype=str),
        "source_names": np.array([str(n) for n in solution.source_names], dtype=str),
        "boundary_names": np.array([str(n) for n in solution.boundary_names], dtype=str),
        "ledger": np.array(json.dumps(jsonable(solution.ledger.as_dict()), allow_nan=False)),
        "stats": np.array(json.dumps(jsonable(_stats_dict(solution.stats)), allow_nan=False)),
        "meta": np.array(json.dumps(jsonable(solution.meta), allow_nan=False)),
        "format": np.array(FORMAT),
    }
    if solution.Q is not None and full_history:
        arrays["Q"] = np.asarray(solution.Q, dtype=float)
    if solution.source_Q is not None:
        arrays["source_Q"] = np.asarray(solution.source_Q, dtype=float)
    # doubles of temperatures compress about 2:1 at ~40 MB/s: worth it for a small result, not for a refined one
    # (rod 1e4: 46 MB stored in 0.06 s against 21 MB compressed in 1.0 s); np.load reads either
    save = np.savez_compressed if sum(a.nbytes for a in arrays.values()) < 16e6 else np.savez
    with open(d / "solution.npz", "wb") as f:
        save(f, **arrays)
        f.flush()
        os.fsync(f.fileno())
    return "solution.npz"


def _write_csv(path: Path, header: list, columns: list) -> None:
    """Numbers as ``repr(float)`` (shortest round-trip), one row per output time; rows formatted from Python floats
    in bulk (``tolist``): the same text as ``repr(float(v))`` of each value."""
    rows = np.column_stack([np.asarray(c, dtype=float) for c in columns]).tolist() if columns else []
    with open(path, "w", encoding="utf-8", newline="") as f:
        csv.writer(f, lineterminator="\n").writerow(header)
        f.write("".join(",".join(map(repr, r)) + "\n" for r in rows))
        f.flush()
        os.fsync(f.fileno())


def _write_history_csv(d: Path, solution: Solution) -> str:
    T = np.asarray(solution.T, dtype=float)
    _write_csv(d / "history.csv", ["time_s", *(f"{n}_K" for n in solution.names)],
               [np.asarray(solution.t, dtype=float), *T.T])
    return "history.csv"


def _write_probes_csv(d: Path, solution: Solution, probes: dict) -> str:
    names = list(probes)
    K = [np.asarray(probes[n], dtype=float) for n in names]
    _write_csv(d / "probes.csv", ["time_s", *(f"{n}_K" for n in names), *(f"{n}_C" for n in names)],
               [np.asarray(solution.t, dtype=float), *K, *(k - 273.15 for k in K)])
    return "probes.csv"


def _write_profiles(d: Path, profiles: dict) -> str:
    _write_text(d / "profiles.json", _json_text(profiles))
    return "profiles.json"


def _write_ledger(d: Path, solution: Solution) -> str:
    _write_text(d / "ledger.json", _json_text(solution.ledger.as_dict()))
    return "ledger.json"


def _write_solver(d: Path, solution: Solution) -> str:
    _write_text(d / "solver.json", _json_text(solution.stats.as_dict()))
    return "solver.json"


def _write_marker(d: Path, files: list, failed: str | None = None, history: str = "written") -> str:
    from . import __version__

    extra = {"failed": failed} if failed else {}
    _write_text(d / _MARKER, _json_text({"format": FORMAT, "version": __version__, "files": files, "history": history,
                                         **extra}))
    return _MARKER


def _temp_sibling(out: Path) -> Path:
    """Create the hidden temporary folder next to ``out`` (mode from the umask, as a plain mkdir)."""
    _remove_stale_temporaries(out)
    tmp = out.parent / f".{out.name}.{os.getpid()}-{uuid.uuid4().hex[:12]}.tmp"
    os.mkdir(tmp)
    return tmp


def _rename(src: Path, dst: Path) -> None:
    os.rename(src, dst)


def history_written(solution: Solution, full_history: bool | None) -> bool:
    """Whether the full history goes into the folder: asked for (True/False), or by default when it is small."""
    if full_history is not None:
        return bool(full_history)
    return np.asarray(solution.T).size <= HISTORY_AUTO_VALUES


def history_note(solution: Solution, full_history: bool | None) -> str:
    """``"written"``, or the line that says what was left out and how to get it."""
    if history_written(solution, full_history):
        return "written"
    nt, n = np.asarray(solution.T).shape
    return (f"omitted: history.csv and the path heat rates ({n} volumes x {nt} output times); the temperatures at the "
            f"output times are in solution.npz; --full-history (full_history=True) writes them")


def write_result(out_dir, *, solution: Solution, summary: dict, config_resolved: dict, probes: dict | None = None,
                 profiles: dict | None = None, force: bool = False, failed: str | None = None,
                 before_marker=None, full_history: bool | None = None,
                 tables: dict | None = None) -> Path:
    """Write a result folder atomically (see the module's docstring for its files).

    Parameters
    ----------
    out_dir : str or Path
        The folder to create (its parent is created if needed).
    solution : Solution
        Temperatures [K] at the output times [s]; must be finite.
    summary : dict
        The run's summary (``DamperResult.summary()``); ``"version"`` is added.
    config_resolved : dict
        The resolved configuration (``DamperConfig.resolved()``), written as TOML.
    probes : dict of str -> ndarray, optional
        Probe temperature histories [K], one value per output time.
    profiles : dict, optional
        ``{part: {"z_m": [...], "names": [...], ...}}`` (see :func:`damper_profiles`).
    force : bool, optional
        Replace an existing result folder (only once the new one is complete).
    failed : str, optional
        Why the run failed: the folder is marked (``FAILED``, ``"failed"`` in ``summary.json`` and ``COMPLETE``)
        and never replaces an existing folder (it goes to ``<name>.failed`` then).
    before_marker : callable, optional
        ``before_marker(loaded)`` with the :class:`LoadedResult` of the temporary folder, once its data files are
        written and before ``COMPLETE``: it writes more files there (the plots of ``--plot``) and returns their
        names; they are part of the result (listed in ``COMPLETE``, and lost with it if the run is killed).
    full_history : bool, optional
        Write ``history.csv`` and the path heat rates (True), or not (False); default (None): when the history
        holds at most :data:`HISTORY_AUTO_VALUES` temperatures (module docstring).
    tables : dict, optional
        ``{file name: {column: values per output time}}``: further CSV files, with a leading ``time_s``.

    Returns
    -------
    Path
        ``out_dir`` (or ``<out_dir>.failed``).

    Raises
    ------
    ResultExistsError
        ``out_dir`` exists and ``force`` is false (or it is not a result folder).
    ValueError
        The solution (or a probe) has non-finite values; nothing is written.
    """
    out = check_output_dir(out_dir, force)
    _check_solution(solution, probes)
    if failed:
        summary = {**summary, "failed": failed}
        if out.exists() or out.is_symlink():  # an earlier result is never replaced by a failed one
            out = out.with_name(out.name + ".failed")
            if out.exists() and not (out / _FAILED).is_file():
                raise ResultExistsError(f"{str(out)!r} exists and is not a failed fvthermal result; the failed run's "
                                        "folder was not written")
            force = True
    parent = out.parent
    parent.mkdir(parents=True, exist_ok=True)
    full = history_written(solution, full_history)
    note = history_note(solution, full_history)
    tmp = _temp_sibling(out)
    try:
        files = []
        if failed:
            _write_text(tmp / _FAILED, failed + "\n")
            files.append(_FAILED)
        files += [
            _write_config(tmp, config_resolved),
            _write_summary(tmp, summary if full else {**summary, "history": note}),
            _write_npz(tmp, solution, full),
        ]
        if full:
            files.append(_write_history_csv(tmp, solution))
        if probes:
            files.append(_write_probes_csv(tmp, solution, probes))
        if profiles:
            files.append(_write_profiles(tmp, profiles))
        for name, cols in (tables or {}).items():
            _write_csv(tmp / name, ["time_s", *cols], [np.asarray(solution.t, dtype=float), *cols.values()])
            files.append(name)
        files.append(_write_ledger(tmp, solution))
        files.append(_write_solver(tmp, solution))
        if before_marker is not None:
            files += [str(Path(f).relative_to(tmp)) if Path(f).is_absolute() else str(f)
                      for f in before_marker(_load_files(tmp))]
        _write_marker(tmp, files, failed, "written" if full else "omitted")
        _install(tmp, out, force)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def _install(tmp: Path, out: Path, force: bool) -> None:
    """Move the complete folder ``tmp`` to ``out``; an old ``out`` is deleted only after the new one is in place."""
    if not (out.exists() or out.is_symlink()):
        _rename(tmp, out)
        return
    check_output_dir(out, force)  # again: it may have appeared during the run
    old = out.parent / f".{out.name}.old-{uuid.uuid4().hex[:12]}"
    _rename(out, old)
    try:
        _rename(tmp, out)
    except BaseException:
        _rename(old, out)
        raise
    shutil.rmtree(old, ignore_errors=True)


# ---------------------------------------------------------------------------------------- damper convenience
_PROFILE_PARTS = ("rod", "pressure_tube", "reserve_tube", "rod_guide")


def damper_profiles(model) -> dict:
    """The axial profiles of a damper model, for ``write_result(profiles=...)``.

    ``{part: {"z_m": [...], "names": [...], "extent_m": [[lo, hi], ...]}}`` for
    the rod, the pressure tube, the reserve tube (its base ``rt1`` first, at
    half the base thickness) and the rod guide: the volume at each segment
    centre and the segment's extent. ``z_m`` is the body frame [m] (from the
    outer bottom of the base); the rod's is at mid-stroke, its own frame
    (from the piston's top) in ``"s_m"`` and ``"s_extent_m"``. ``model`` is a
    :class:`~fvthermal.damper.model.DamperModel` (its ``part_profile``,
    ``segments`` and ``volume_names``, and ``body_z`` or
    ``geometry.z_rod0_mid`` for the rod's body-frame position).
    """
    zeros = np.zeros(len(model.volume_names))
    extents = {}
    for segs in (getattr(model, "segments", None) or {}).values():
        e = np.asarray(getattr(segs, "edges", ()), dtype=float)
        for i, name in enumerate(getattr(segs, "names", ())):
            if i + 1 < len(e):
                extents.setdefault(name, [float(e[i]), float(e[i + 1])])
    parts = [p for p in _PROFILE_PARTS if p in (getattr(model, "segments", None) or _PROFILE_PARTS)]
    out = {}
    for part in parts:
        z, _, names = model.part_profile(part, zeros)
        z = np.asarray(z, dtype=float)
        entry = {"names": list(names)}
        ext = [extents[n] for n in names] if all(n in extents for n in names) else None
        if part == "rod":
            if hasattr(model, "body_z"):
                entry["z_m"] = np.asarray(model.body_z("rod", z), dtype=float).tolist()
            else:
                entry["z_m"] = (model.geometry.z_rod0_mid + z).tolist()
            entry["s_m"] = z.tolist()
            if ext is not None:
                entry["s_extent_m"] = ext
        else:
            entry["z_m"] = z.tolist()
            if ext is not None:
                entry["extent_m"] = ext
        out[part] = entry
    return out


def write_damper_result(out_dir, result, *, force: bool = False, failed: str | None = None, before_marker=None,
                        full_history: bool | None = None) -> Path:
    """:func:`write_result` for a :class:`~fvthermal.damper.run.DamperResult`.

    Writes its solution, ``summary()``, the model's resolved configuration, the
    probe histories and :func:`damper_profiles`; ``failed`` marks a failed run, the full history as
    ``full_history`` says (see :func:`write_result`).
    """
    check_output_dir(out_dir, force)
    model = result.model
    state = result.reservoir_history()
    tables = {"reservoir.csv": state} if state else None
    return write_result(out_dir, solution=result.solution, summary=result.summary(), config_resolved=model.config.resolved(),
                        probes=dict(result.probe_history_K) or None, profiles=damper_profiles(model), force=force,
                        failed=failed, before_marker=before_marker, full_history=full_history, tables=tables)
