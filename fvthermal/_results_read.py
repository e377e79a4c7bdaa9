"""Reading a result folder back: :func:`load_result`, each damaged file one :class:`CorruptResultError` naming it.

Part of :mod:`fvthermal.results` (which re-exports the public names; the module docstring there describes the
folder's files).
"""

from __future__ import annotations

import csv
import json
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ._results_folder import _MARKER, _is_result_dir
from .solution import EnergyLedger, Solution, SolverStats

__all__ = ["CorruptResultError", "IncompleteResultError", "LoadedResult", "load_result"]


class IncompleteResultError(ValueError):
    """A folder without the ``COMPLETE`` marker: a run that did not finish, or not a result."""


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
