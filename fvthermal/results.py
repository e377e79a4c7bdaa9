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
import re
import shutil
import tomllib
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .solution import EnergyLedger, Solution, SolverStats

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
_MARKER = "COMPLETE"
_FAILED = "FAILED"
#: The largest relative energy residual of a run that is not failed (issue 20; the solvers close it to ~1e-12).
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


class ResultExistsError(FileExistsError):
    """The output folder exists (and ``force`` was not given, or it is not a result folder)."""


class IncompleteResultError(ValueError):
    """A folder without the ``COMPLETE`` marker: a run that did not finish, or not a result."""


# ---------------------------------------------------------------------------------------- JSON
def jsonable(obj):
    """``obj`` as plain JSON types: numpy scalars and arrays converted, non-finite floats -> ``None``.

    >>> jsonable({"t": np.array([0.0, np.inf]), "n": np.int64(3), (1, 2): True})
    {'t': [0.0, None], 'n': 3, '(1, 2)': True}
    """
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():  # plain values as they are (a 10^5-volume ledger: one call, not 10^5)
            t = type(v)
            out[k if type(k) is str else str(k)] = v if (t is str or t is int or t is bool or v is None or
                                                         (t is float and math.isfinite(v))) else jsonable(v)
        return out
    if isinstance(obj, (list, tuple)):
        kinds = {type(v) for v in obj}
        if kinds <= _PLAIN and (float not in kinds or all(math.isfinite(v) for v in obj if type(v) is float)):
            return list(obj)  # a long list of plain numbers or names (a refined part's profile): as it is
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind == "f" and obj.size and bool(np.isfinite(obj).all()):
            return obj.tolist()
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return jsonable(obj.item())
    if isinstance(obj, bool) or obj is None or isinstance(obj, (int, str)):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Path):
        return str(obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return jsonable(dataclasses.asdict(obj))
    raise TypeError(f"cannot write {type(obj).__name__} {obj!r} to JSON")


_PLAIN = {float, int, str, bool, type(None)}
#: documents with more entries than this are written without indentation (json's C encoder: ~10x faster; an
#: indented dump of a 10^5-volume ledger or profile takes seconds in the pure-Python encoder)
JSON_INDENT_MAX_ITEMS = 20_000


def _count_items(obj, limit: int) -> int:
    """The number of entries of a JSON document, counted up to ``limit`` (the top levels' lengths)."""
    n = 0
    stack = [obj]
    while stack and n <= limit:
        o = stack.pop()
        if isinstance(o, dict):
            n += len(o)
            stack.extend(v for v in o.values() if isinstance(v, (dict, list, tuple)))
        elif isinstance(o, (list, tuple)):
            n += len(o)
            if o and isinstance(o[0], (dict, list, tuple)):
                stack.extend(v for v in o if isinstance(v, (dict, list, tuple)))
    return n


def _json_text(obj) -> str:
    data = jsonable(obj)
    if _count_items(data, JSON_INDENT_MAX_ITEMS) > JSON_INDENT_MAX_ITEMS:
        return json.dumps(data, allow_nan=False, ensure_ascii=False, separators=(",", ":")) + "\n"
    return json.dumps(data, indent=2, allow_nan=False, ensure_ascii=False) + "\n"


# ---------------------------------------------------------------------------------------- TOML
_BARE = re.compile(r"[A-Za-z0-9_-]+")
_ESC = {"\\": "\\\\", '"': '\\"', "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def _toml_str(s: str) -> str:
    out = []
    for ch in s:
        if ch in _ESC:
            out.append(_ESC[ch])
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _toml_key(k) -> str:
    if not isinstance(k, str):
        raise TypeError(f"TOML keys must be strings, not {type(k).__name__} {k!r}")
    return k if _BARE.fullmatch(k) else _toml_str(k)


def _plain(v):
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, tuple):
        return list(v)
    return v


def _toml_value(v, where: str) -> str:
    v = _plain(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _toml_str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x, f"{where}[{i}]") for i, x in enumerate(v)) + "]"
    if isinstance(v, dict):
        items = [f"{_toml_key(k)} = {_toml_value(x, f'{where}.{k}')}" for k, x in v.items() if x is not None]
        return "{" + ", ".join(items) + "}"
    if v is None:
        raise ValueError(f"{where}: None cannot be written to TOML (it has no null) inside an array")
    raise TypeError(f"{where}: cannot write {type(v).__name__} {v!r} to TOML")


def _is_table_array(v) -> bool:
    v = _plain(v)
    return isinstance(v, list) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _emit(table: dict, path: list, lines: list) -> None:
    subs = []
    for k, v in table.items():
        v = _plain(v)
        if v is None:
            continue  # TOML has no null: a missing key stands for "not given"
        if isinstance(v, dict) or _is_table_array(v):
            subs.append((k, v))
        else:
            lines.append(f"{_toml_key(k)} = {_toml_value(v, '.'.join([*path, str(k)]))}")
    for k, v in subs:
        sub = [*path, k]
        header = ".".join(_toml_key(p) for p in sub)
        if isinstance(v, dict):
            plain = any(_plain(x) is not None and not (isinstance(_plain(x), dict) or _is_table_array(x)) for x in v.values())
            if plain or not v:  # a table of tables only needs no header of its own
                lines.extend(["", f"[{header}]"])
            _emit(v, sub, lines)
        else:
            for item in v:
                lines.extend(["", f"[[{header}]]"])
                _emit(item, sub, lines)


def toml_dumps(data: dict) -> str:
    """A nested dict as TOML text that :func:`tomllib.loads` reads back equal.

    Values: str, int, float (``inf``/``nan`` included), bool, lists of those,
    nested dicts (tables) and lists of dicts (arrays of tables); numpy scalars
    and arrays are converted. TOML has no null: keys whose value is ``None``
    are left out (a ``None`` inside an array is refused). Within each table the
    plain keys come before its sub-tables (dict order otherwise kept).
    """
    if not isinstance(data, dict):
        raise TypeError(f"a TOML document is a table (dict), not {type(data).__name__}")
    lines: list = []
    _emit(data, [], lines)
    while lines and lines[0] == "":
        lines.pop(0)
    return "\n".join(lines) + "\n"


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


def _is_result_dir(p: Path) -> bool:
    return (p / _MARKER).is_file()


def check_output_dir(out_dir, force: bool = False) -> Path:
    """Refuse ``out_dir`` early (before a long run) if :func:`write_result` would refuse it.

    Raises :class:`ResultExistsError` if it exists and ``force`` is false, or
    if it exists and is neither an earlier result folder nor empty.
    Returns the path.
    """
    out = Path(out_dir)
    if str(out_dir) == "" or out.name in ("", ".", ".."):
        raise ResultExistsError(f"result folder {str(out_dir)!r}: allowed: a folder name (e.g. --out results/run1), "
                                "not empty, '.' or '..'")
    check_writable(out)
    if out.exists() or out.is_symlink():
        if not force:
            raise ResultExistsError(f"result folder {str(out)!r} already exists; choose another folder or use --force to replace it")
        if out.is_symlink() or not out.is_dir():
            raise ResultExistsError(f"{str(out)!r} exists and is not a folder; --force replaces only an earlier result folder")
        if not _is_result_dir(out) and any(out.iterdir()):
            raise ResultExistsError(f"{str(out)!r} exists and is not an fvthermal result folder (no {_MARKER} marker); "
                                    f"--force replaces only an earlier result: remove it yourself or choose another folder")
    return out


class OutputNotWritableError(PermissionError):
    """The result folder cannot be created where asked (a read-only or missing-permission parent)."""


def check_writable(out, what: str = "result folder") -> None:
    """Refuse (before a long run) an ``out`` whose first existing ancestor is not a folder we can create in."""
    out = Path(out)
    a = out.parent
    while not (a.exists() or a.is_symlink()) and a != a.parent:
        a = a.parent
    if not a.is_dir():
        raise OutputNotWritableError(f"{what} {str(out)!r}: {str(a)!r} is not a folder; allowed: a path under a folder")
    probe = a / f".fvthermal-write-test-{os.getpid()}-{uuid.uuid4().hex[:8]}"
    try:
        os.mkdir(probe)
        os.rmdir(probe)
    except OSError as exc:
        raise OutputNotWritableError(f"{what} {str(out)!r}: cannot create it in {str(a)!r} "
                                     f"({exc.strerror or exc}); allowed: a folder you can write to") from None


_TMP_RE = re.compile(r"^\.(?P<name>.+)\.(?P<pid>\d+)-[0-9a-f]{12}\.tmp$")


def _remove_stale_temporaries(out: Path) -> list:
    """Delete the hidden temporary folders a killed run left next to ``out`` (their process is gone)."""
    removed = []
    try:
        entries = list(out.parent.iterdir())
    except OSError:
        return removed
    for e in entries:
        m = _TMP_RE.match(e.name)
        if not m or m["name"] != out.name or not e.is_dir() or e.is_symlink():
            continue
        pid = int(m["pid"])
        if pid == os.getpid():
            continue
        try:
            os.kill(pid, 0)
            continue  # still running (a concurrent writer)
        except ProcessLookupError:
            pass
        except OSError:
            continue  # alive, another user's
        shutil.rmtree(e, ignore_errors=True)
        removed.append(e)
    return removed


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


# ---------------------------------------------------------------------------------------- reading
@dataclass
class LoadedResult:
    """A result folder read back.

    Attributes
    ----------
    path : Path
    solution : Solution
        Rebuilt from ``solution.npz``: the same numbers, bit for bit.
    summary : dict
        ``summary.json`` (non-finite numbers read back as ``None``).
    config : dict
        ``config.toml``.
    probes : dict of str -> ndarray
        Probe histories [K] from ``probes.csv`` ({} if none).
    profiles : dict
        ``profiles.json`` ({} if none).
    """

    path: Path
    solution: Solution
    summary: dict
    config: dict
    probes: dict = field(default_factory=dict)
    profiles: dict = field(default_factory=dict)

    @property
    def probes_C(self) -> dict:
        """Probe histories [°C]."""
        return {k: v - 273.15 for k, v in self.probes.items()}

    @property
    def failed(self) -> str | None:
        """Why the run failed (``"failed"`` of ``summary.json``), or None for a sound result."""
        return self.summary.get("failed") if isinstance(self.summary, dict) else None


def _names(arr) -> list:
    return [str(x) for x in arr.tolist()]


class CorruptResultError(IncompleteResultError):
    """A file of a result folder cannot be read back (truncated, empty, bit-flipped, not what it should be)."""


def _corrupt(path: Path, what: str) -> CorruptResultError:
    return CorruptResultError(f"result file {str(path)!r} is corrupt ({what}); allowed: the file as 'fvthermal run' "
                              "wrote it: run the case again")


def _read_bytes(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except OSError as exc:
        raise _corrupt(path, f"cannot be read: {exc.strerror or exc}") from None


def _read_text(path: Path) -> str:
    data = _read_bytes(path)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise _corrupt(path, f"byte {data[exc.start]:#04x} at offset {exc.start} is not UTF-8") from None


def _read_json(path: Path):
    try:
        return json.loads(_read_text(path))
    except json.JSONDecodeError as exc:
        raise _corrupt(path, f"not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None


def _read_solution(path: Path) -> Solution:
    import io
    import zipfile

    data = _read_bytes(path)
    if not data:
        raise _corrupt(path, "empty")
    if not zipfile.is_zipfile(io.BytesIO(data)):
        raise _corrupt(path, f"{len(data)} bytes that are not a numpy .npz archive (truncated or overwritten)")
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            led = json.loads(str(z["ledger"][()]))
            st = json.loads(str(z["stats"][()]))
            meta = json.loads(str(z["meta"][()]))
            sol = Solution(
                t=z["t"], T=z["T"], names=_names(z["names"]), M=z["M"], path_names=_names(z["path_names"]),
                Q=z["Q"] if "Q" in z.files else None, source_names=_names(z["source_names"]),
                source_Q=z["source_Q"] if "source_Q" in z.files else None,
                ledger=EnergyLedger(**led), stats=SolverStats(**st), boundary_names=_names(z["boundary_names"]), meta=meta,
            )
    except (zipfile.BadZipFile, EOFError, KeyError, ValueError, TypeError, OSError, AttributeError) as exc:
        msg = str(exc).split("\n")[0]
        if "pickle" in msg:
            msg = "an array stored as a Python object"
        raise _corrupt(path, f"{type(exc).__name__}: {msg}") from None
    except Exception as exc:  # zlib.error and the like: a damaged archive, never a traceback
        raise _corrupt(path, f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}") from None
    T = np.asarray(sol.T)
    if T.ndim != 2 or T.shape != (len(sol.t), len(sol.names)):
        raise _corrupt(path, f"temperatures of shape {T.shape} for {len(sol.t)} times and {len(sol.names)} volumes")
    return sol


def _read_probes(path: Path) -> dict:
    rows = list(csv.reader(_read_text(path).splitlines()))
    if not rows or len(rows[0]) < 1 or rows[0][0] != "time_s":
        raise _corrupt(path, "no header time_s,<probe>_K,...")
    header, data = rows[0], rows[1:]
    n = (len(header) - 1) // 2
    try:
        cols = np.array([[float(v) for v in r] for r in data], dtype=float).reshape(len(data), len(header))
    except ValueError as exc:
        raise _corrupt(path, str(exc).splitlines()[0]) from None
    return {header[1 + j][:-2]: cols[:, 1 + j].copy() for j in range(n)}


def _load_files(p: Path) -> LoadedResult:
    """The folder's files read (each failure one :class:`CorruptResultError` naming the file), without the marker."""
    solution = _read_solution(p / "solution.npz")
    summary = _read_json(p / "summary.json")
    if not isinstance(summary, dict):
        raise _corrupt(p / "summary.json", f"a JSON {type(summary).__name__}, not an object")
    try:
        config = tomllib.loads(_read_text(p / "config.toml"))
    except tomllib.TOMLDecodeError as exc:
        raise _corrupt(p / "config.toml", f"not valid TOML: {exc}") from None
    probes = _read_probes(p / "probes.csv") if (p / "probes.csv").is_file() else {}
    profiles = _read_json(p / "profiles.json") if (p / "profiles.json").is_file() else {}
    if not isinstance(profiles, dict):
        raise _corrupt(p / "profiles.json", f"a JSON {type(profiles).__name__}, not an object")
    return LoadedResult(p, solution, summary, config, probes, profiles)


def load_result(path) -> LoadedResult:
    """Read a result folder written by :func:`write_result`.

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    IncompleteResultError
        ``path`` has no ``COMPLETE`` marker (a run that did not finish, or not a
        result folder) or misses a file the marker lists; :class:`CorruptResultError` (a subclass) when a
        file cannot be read back (truncated, empty, damaged), naming the file.
    """
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"result folder {str(p)!r} does not exist")
    if not p.is_dir():
        raise NotADirectoryError(f"{str(p)!r} is not a result folder (it is a file)")
    if not _is_result_dir(p):
        raise IncompleteResultError(f"{str(p)!r} is not a complete fvthermal result: it has no {_MARKER} marker "
                                    f"(the run that wrote it did not finish, or it is not a result folder); run it again")
    try:
        marker = _read_json(p / _MARKER)
        listed = list(marker["files"])
    except (KeyError, TypeError) as exc:
        raise IncompleteResultError(f"{str(p)!r}: unreadable {_MARKER} marker ({exc})") from None
    missing = [f for f in listed if not (p / f).is_file()]
    if missing:
        raise IncompleteResultError(f"{str(p)!r}: file(s) {', '.join(missing)} listed in {_MARKER} are missing")
    return _load_files(p)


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
