"""The subcommands of the ``fvthermal`` command, one module each, and what they share.

Every module ``fvthermal/commands/<name>.py`` (names starting with ``_`` are
skipped) is a subcommand. It exposes

* ``NAME``: the subcommand (``"compare-clamps"``; the module is ``compare_clamps.py``);
* ``HELP``: one line for ``fvthermal --help``;
* ``DESCRIPTION``: a paragraph with an example, for ``fvthermal NAME --help``;
* ``add_arguments(parser)``: argparse only;
* ``run(args) -> int``: the command; heavy imports (numpy, scipy, sympy, the
  damper) go *inside* it, so that ``fvthermal --help`` and input errors stay
  fast (< 0.3 s). Bad input raises :class:`~fvthermal.errors.FvthermalError`
  or :class:`~fvthermal.errors.ConfigError`; the CLI prints it as one line and
  exits with status 2.

This module imports nothing heavy either: it holds the options several commands
share (:func:`add_config_arguments`, :func:`add_subdivision_arguments`,
:func:`add_clamp_arguments`, :func:`add_layout_arguments`), the configuration
they describe (:func:`load_config_from_args`), and small helpers (progress bar,
result folder names, count lists).

>>> import argparse
>>> p = argparse.ArgumentParser()
>>> add_config_arguments(p)
>>> a = p.parse_args(["--rod", "12", "--layout", "twintube", "--physics", "paper"])
>>> config_overrides(a)
({'layout': 'twintube', 'physics': 'paper'}, {'subdivision.rod': 12})
"""

from __future__ import annotations

import argparse
import importlib
import math
import pkgutil
import sys
import time
from datetime import datetime
from pathlib import Path

from ..damper.solver_table import SOLVER_NAMES
from ..errors import FvthermalError

__all__ = [
    "CORE_ORDER",
    "out_path",
    "Formatter",
    "PHYSICS",
    "Progress",
    "SOLVERS",
    "add_clamp_arguments",
    "add_config_arguments",
    "add_layout_arguments",
    "add_subdivision_arguments",
    "config_overrides",
    "counts",
    "default_out",
    "discover",
    "finite_positive",
    "load_config_from_args",
    "positive_int",
    "progress",
    "reference_clamp_dicts",
]

#: The damper's solvers: the live view of the solver table (:mod:`fvthermal.damper.solver_table`, which needs
#: no numpy); a solver registered there is a ``--solver`` choice at once.
SOLVERS = SOLVER_NAMES

#: The ``physics`` configuration choices (``--physics``): the paper's model, or the recommended one.
PHYSICS = ("paper", "recommended")

#: The order of the built-in subcommands in ``fvthermal --help``; other modules follow alphabetically.
CORE_ORDER = ("run", "equations", "connections", "refine", "compare-clamps", "plot", "layouts")

_REQUIRED = ("NAME", "HELP", "DESCRIPTION", "add_arguments", "run")


class Formatter(argparse.RawDescriptionHelpFormatter):
    """Descriptions kept as written (their examples are laid out by hand); defaults shown where there is one.

    An option whose default is ``None`` or ``False`` shows none: its help says what happens without it.
    """

    def _get_help_string(self, action):
        text = action.help or ""
        if "%(default)" in text or action.default in (None, False, argparse.SUPPRESS) or not action.option_strings:
            return text
        if isinstance(action, (argparse._StoreTrueAction, argparse._StoreFalseAction)):
            return text
        return f"{text} (default: %(default)s)"


# ------------------------------------------------------------------------------------------ discovery
def discover() -> list:
    """The command modules of this package, as ``(name, module_or_None, error_text)``, in help order.

    A module that fails to import (or lacks one of NAME, HELP, DESCRIPTION,
    add_arguments, run) is still listed, with ``module = None`` and the reason,
    so that one broken command does not take the whole CLI down.
    """
    found = []
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_"):
            continue
        guess = info.name.replace("_", "-")
        try:
            mod = importlib.import_module(f"{__name__}.{info.name}")
        except Exception as exc:  # noqa: BLE001 - reported as the command's error, not a crash of the CLI
            found.append((guess, None, f"{type(exc).__name__}: {exc}"))
            continue
        missing = [a for a in _REQUIRED if not hasattr(mod, a)]
        if missing:
            found.append((getattr(mod, "NAME", guess), None, f"module {mod.__name__} lacks {', '.join(missing)}"))
            continue
        found.append((mod.NAME, mod, ""))
    rank = {n: i for i, n in enumerate(CORE_ORDER)}
    found.sort(key=lambda f: (rank.get(f[0], len(rank)), f[0]))
    return found


# ------------------------------------------------------------------------------------------ argument types
def positive_int(text: str) -> int:
    """argparse type: a whole number >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: allowed: a whole number >= 1") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: allowed: >= 1")
    return v


def finite_positive(text: str) -> float:
    """argparse type: a finite number > 0."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: allowed: a number > 0") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: allowed: a finite number > 0")
    return v


def out_path(text: str) -> str:
    """argparse type of ``--out``: a non-empty path (``--out ''`` would silently mean the default folder)."""
    if not text.strip() or text.strip() in (".", ".."):
        raise argparse.ArgumentTypeError(f"{text!r}: allowed: a folder or file name (e.g. results/run1), "
                                         "not empty, '.' or '..'")
    return text


def counts(text: str, option: str) -> list:
    """``"3,6,12"`` -> ``[3, 6, 12]``; refused unless whole numbers >= 1.

    >>> counts("3, 6,12", "--rod")
    [3, 6, 12]
    """
    try:
        vals = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise FvthermalError(f"{option} {text!r}: allowed: comma-separated whole numbers, e.g. 3,6,12") from None
    if not vals or any(v < 1 for v in vals):
        raise FvthermalError(f"{option} {text!r}: allowed: every count >= 1")
    return vals


# ------------------------------------------------------------------------------------------ shared options
def add_layout_arguments(parser) -> None:
    """``--layout NAME|FILE`` and ``--physics paper|recommended`` (configuration keys ``layout``, ``physics``)."""
    parser.add_argument("--layout", metavar="NAME|FILE",
                        help="damper layout: a built-in name (see 'fvthermal layouts') or a layout TOML file; "
                             "sets the configuration key 'layout' (default: the configuration's, twintube)")
    parser.add_argument("--physics", choices=PHYSICS,
                        help="physics choices: 'paper' (Ramos et al. 2005 as published) or 'recommended'; "
                             "sets the configuration key 'physics' (default: the configuration's)")


def add_subdivision_arguments(parser) -> None:
    """``--rod N --pt K --tube M --guide G`` (configuration ``[subdivision]``)."""
    parser.add_argument("--rod", type=positive_int, metavar="N", help="rod segments N (overrides subdivision.rod)")
    parser.add_argument("--pt", type=positive_int, metavar="K", help="pressure-tube segments K (subdivision.pressure_tube)")
    parser.add_argument("--tube", type=positive_int, metavar="M",
                        help="reserve-tube lateral segments M, plus the base (subdivision.reserve_tube)")
    parser.add_argument("--guide", type=positive_int, metavar="G", help="rod-guide segments G, >= 2 (subdivision.rod_guide)")


def add_clamp_arguments(parser) -> None:
    """``--clamps`` / ``--no-clamps`` (mutually exclusive; neither: the file's ``[[clamp]]`` tables)."""
    g = parser.add_mutually_exclusive_group()
    g.add_argument("--clamps", dest="clamps", action="store_true", default=None,
                   help="add the reference clamps (rod top, base) when the configuration has none")
    g.add_argument("--no-clamps", dest="clamps", action="store_false",
                   help="turn every clamp off (the paper's baseline); with neither option the file's [[clamp]] apply")


def add_config_arguments(parser, *, subdivision: bool = True, clamps: bool = True, layout: bool = True) -> None:
    """The positional ``CONFIG.toml`` and the options that change the configuration."""
    parser.add_argument("config", nargs="?", metavar="CONFIG.toml",
                        help="TOML configuration, read on top of the reference damper (default: the reference damper)")
    if layout:
        add_layout_arguments(parser)
    if subdivision:
        add_subdivision_arguments(parser)
    if clamps:
        add_clamp_arguments(parser)


_SUBDIVISION = (("rod", "subdivision.rod"), ("pt", "subdivision.pressure_tube"), ("tube", "subdivision.reserve_tube"),
                ("guide", "subdivision.rod_guide"))


def config_overrides(args) -> tuple:
    """``(first, then)``: the layout/physics overrides (applied first) and the subdivision overrides."""
    first = {}
    for opt in ("layout", "physics"):
        val = getattr(args, opt, None)
        if val is not None:
            first[opt] = val
    then = {}
    for opt, key in _SUBDIVISION:
        val = getattr(args, opt, None)
        if val is not None and not isinstance(val, (list, str)):
            then[key] = val
    return first, then


def load_config_from_args(args):
    """The configuration the options describe: the file (or the reference), then ``--layout``/``--physics``,
    then the subdivision options, then ``--clamps``/``--no-clamps``. Validated (ConfigError names the key)."""
    from ..damper.config import load_config

    cfg = load_config(getattr(args, "config", None))
    first, then = config_overrides(args)
    if first:
        cfg = cfg.with_overrides(**first)
    clamps = getattr(args, "clamps", None)
    if clamps is True and not cfg.get("clamp"):
        then["clamp"] = reference_clamp_dicts(cfg)
    elif clamps is False:
        then["clamp"] = []
    return cfg.with_overrides(**then) if then else cfg


def reference_clamp_dicts(cfg) -> list:
    """The reference clamps (rod top, base) for the configuration's rod length, as ``[[clamp]]`` tables.

    Refused with one line (naming ``--clamps``, the layout and what is missing) on a layout without a part
    ``rod`` of length ``geometry.rod.length_m`` and a part ``base`` (a through-rod layout, say)."""
    import clamping

    from ..damper.layouts import load_layout

    spec = load_layout(cfg.get("layout"))
    L = cfg.get("geometry.rod.length_m")
    missing = [f"part {p!r}" for p in ("rod", "base") if p not in spec.part_names()]
    if isinstance(L, bool) or not isinstance(L, (int, float)):
        missing.append("geometry.rod.length_m")
    if missing:
        raise FvthermalError(f"--clamps: the reference clamps (rod top, base) need {', '.join(missing)}, which layout "
                             f"{spec.name!r} does not have; allowed: a layout with parts 'rod' and 'base' and "
                             "geometry.rod.length_m, or [[clamp]] tables of your own in the configuration")
    try:
        clamps = clamping.reference_clamps(float(L))
    except ValueError as exc:
        raise FvthermalError(f"--clamps: {exc}") from None
    return [clamping.clamp_to_dict(c) for c in clamps]


# ------------------------------------------------------------------------------------------ small helpers
class Progress:
    """A one-line progress bar on stderr: ``progress(t, t_end)``; silent when disabled."""

    def __init__(self, enabled: bool, label: str, stream=None):
        self.enabled = enabled
        self.label = label
        self.stream = stream or sys.stderr
        self.t0 = time.perf_counter()

    def __call__(self, t, t_end):
        if not self.enabled:
            return
        frac = min(1.0, max(0.0, t / t_end)) if t_end else 1.0
        bar = "#" * int(30 * frac)
        self.stream.write(f"\r{self.label} [{bar:<30}] {100 * frac:5.1f}%  t = {t:8.1f} / {t_end:g} s  "
                          f"({time.perf_counter() - self.t0:5.1f} s)")
        self.stream.flush()
        if frac >= 1.0:
            self.stream.write("\n")
            self.enabled = False


def progress(args, label: str = "run") -> Progress:
    """A progress bar for a terminal, off with ``--quiet`` or ``--json`` or when stderr is not a terminal."""
    return Progress(sys.stderr.isatty() and not getattr(args, "quiet", False) and not getattr(args, "json", False), label)


def default_out(kind: str = "run") -> Path:
    """A new folder name ``fvthermal-results/<kind>-<YYYYmmdd-HHMMSS>[-i]`` (not created)."""
    base = Path("fvthermal-results")
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    p = base / f"{kind}-{stamp}"
    i = 2
    while p.exists():
        p = base / f"{kind}-{stamp}-{i}"
        i += 1
    return p

