"""Where a result folder goes: the checks of the target folder (before a long run) and the clean-up of the
hidden temporaries a killed run left behind.

Part of :mod:`fvthermal.results` (which re-exports the public names; the module docstring there describes the
folder and its atomic write).
"""

from __future__ import annotations

import os
import re
import shutil
import uuid
from pathlib import Path

__all__ = ["OutputNotWritableError", "ResultExistsError", "check_output_dir", "check_writable"]

_MARKER = "COMPLETE"
_FAILED = "FAILED"


class ResultExistsError(FileExistsError):
    """The output folder exists (and ``force`` was not given, or it is not a result folder)."""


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
