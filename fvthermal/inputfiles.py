"""Input files checked before they are read: that they exist, are regular files, are not too large, are UTF-8.

Every reader of a user's file (configuration, layout, vehicle, recorded and measured CSV) goes through
:func:`check_input_file` / :func:`read_input_text`, so that a folder or a FIFO given as a file says so (a FIFO
would block a plain ``open``), a file of gigabytes is refused from its size alone (not after seconds of
parsing and a traceback), and invalid UTF-8 is reported with the file's name and the byte's offset.

The size limits are far above any real input (a recorded signal of 10^7 samples at 1 kHz, almost three hours,
is about 250 MB) and are module constants: :data:`MAX_TEXT_BYTES` for TOML files, :data:`MAX_CSV_BYTES` for CSV.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from .errors import ConfigError

__all__ = ["MAX_TEXT_BYTES", "MAX_CSV_BYTES", "MissingInputError", "check_input_file", "read_input_text"]

MAX_TEXT_BYTES = 16 * 2**20  # a configuration, layout or vehicle TOML file
MAX_CSV_BYTES = 512 * 2**20  # a recorded signal or measured-data CSV file


class MissingInputError(ConfigError, FileNotFoundError):
    """An input file that does not exist (a :class:`ConfigError` and a :class:`FileNotFoundError`)."""


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def check_input_file(path, what: str, max_bytes: int = MAX_TEXT_BYTES, missing: str = "does not exist") -> Path:
    """``path`` as a Path once it is known to be a regular file of at most ``max_bytes`` bytes.

    ``what`` names the input in the error (``"configuration file"``, ``"test.signal_csv"``...); ``missing`` is
    the phrase for a path that does not exist. Raises :class:`ConfigError` otherwise (one line: the input,
    the path, what it is, what is allowed).
    """
    p = Path(path)
    where = f"{what} {str(p)!r}"
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise MissingInputError(f"{where}{'' if missing.startswith(':') else ' '}{missing}") from None
    except OSError as exc:
        raise ConfigError(f"{where}: cannot be read ({exc.strerror or exc})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ConfigError(f"{where} is {_kind(st.st_mode)}, not a file; allowed: a regular file")
    if st.st_size > max_bytes:
        raise ConfigError(f"{where} has {st.st_size / 2**20:.1f} MiB; allowed: at most {max_bytes / 2**20:.0f} MiB "
                          "for this input")
    return p


def read_input_text(path, what: str, max_bytes: int = MAX_TEXT_BYTES, missing: str = "does not exist") -> str:
    """The text of ``path`` after :func:`check_input_file`; invalid UTF-8 is refused with the file's name."""
    p = check_input_file(path, what, max_bytes, missing)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise ConfigError(f"{what} {str(p)!r}: cannot be read ({exc.strerror or exc})") from None
    if len(data) > max_bytes:  # grew since the check
        raise ConfigError(f"{what} {str(p)!r} has more than {max_bytes / 2**20:.0f} MiB; allowed: at most that")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise ConfigError(f"{what} {str(p)!r}, line {line}: byte {data[exc.start]:#04x} at offset {exc.start} is not "
                          "UTF-8; allowed: a UTF-8 (or ASCII) text file") from None
