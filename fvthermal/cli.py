"""The ``fvthermal`` command: a thin dispatcher over the modules of :mod:`fvthermal.commands`.

Every module of ``fvthermal/commands/`` is a subcommand (``run``, ``equations``,
``connections``, ``refine``, ``compare-clamps``, ``plot``, ``layouts`` and any
other a module adds); see :mod:`fvthermal.commands` for what a module exposes.
``fvthermal --help`` lists them, ``fvthermal NAME --help`` describes one with an
example.

Errors in the input exit with status 2 and one line on stderr naming the key,
the value and the allowed range; never a traceback, and nothing is written.
Nothing heavy (numpy, scipy, sympy, the damper) is imported before a command
needs it, so that help and input errors answer at once.

>>> main(["--version"]) == 0  # doctest: +ELLIPSIS
fvthermal ...
True
"""

from __future__ import annotations

import argparse
import os
import sys

from .errors import FvthermalError

__all__ = ["main", "build_parser", "one_line", "refinement_study"]

DESCRIPTION = """\
Thermal models of automotive shock absorbers as networks of finite (control) volumes.

Examples:
  fvthermal run                          # the thermal stability test of the reference damper
  fvthermal run my_damper.toml --rod 24 --plot
  fvthermal equations --format markdown  # every volume's energy equation
  fvthermal refine --rod 3,6,12,24       # how fine must the rod be?
  fvthermal COMMAND --help               # a command's options, with an example

Bad input exits with status 2 and one line naming the key, the value and the allowed range."""


class Parser(argparse.ArgumentParser):
    """An argparse parser whose usage errors are one line (and status 2), like every other input error."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {one_line(message)} (see '{self.prog} --help')\n")


def one_line(text) -> str:
    """A message on one line: its lines joined with '; '.

    >>> one_line("clamp 'a':\\n  position_m = -1\\n")
    "clamp 'a':; position_m = -1"
    """
    text = str(text)
    parts = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return "; ".join(parts)


def _unavailable(name: str, reason: str):
    def run(args) -> int:
        raise FvthermalError(f"command {name!r} is unavailable: {reason}")

    return run


def build_parser() -> argparse.ArgumentParser:
    """The parser with every command module of :mod:`fvthermal.commands` registered."""
    from . import commands

    p = Parser(prog="fvthermal", description=DESCRIPTION, formatter_class=commands.Formatter)
    p.add_argument("--version", action="version", version=f"fvthermal {_version()}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND", title="commands",
                           parser_class=Parser)
    for name, mod, err in commands.discover():
        if mod is None:
            sp = sub.add_parser(name, help=f"(unavailable: {one_line(err)})", description=f"unavailable: {err}",
                                formatter_class=commands.Formatter)
            sp.add_argument("rest", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
            sp.set_defaults(_run=_unavailable(name, one_line(err)))
            continue
        sp = sub.add_parser(mod.NAME, help=mod.HELP, description=mod.DESCRIPTION, formatter_class=commands.Formatter)
        mod.add_arguments(sp)
        sp.set_defaults(_run=mod.run)
    return p


def refinement_study(cfg, rods=None, tubes=None, solver=None, jobs=None, **kw):
    """:func:`fvthermal.commands.refine.refinement_study` (kept here for the callers of the former cli.py)."""
    from .commands.refine import refinement_study as study

    return study(cfg, rods, tubes, solver, jobs, **kw)


def _version():
    from . import __version__

    return __version__


def main(argv=None) -> int:
    """Run ``fvthermal`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, usage errors (already printed, one line)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    try:
        return int(args._run(args) or 0)
    except BrokenPipeError:  # output piped into head & co.
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            pass
        return 0
    except (FvthermalError, ValueError, OSError, ImportError) as exc:
        print(f"fvthermal: error: {one_line(exc) or type(exc).__name__}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("fvthermal: interrupted; no result written", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
