"""What a calibration fits and against what: the ``--fit`` parameters (:func:`parse_fit`: names, bounds, Gaussian
priors) and the measured probe temperatures (:func:`read_measured`, :func:`select_probes`), checked, kelvin inside.

Part of :mod:`fvthermal.calibration.calibrate` (which re-exports every name; its docstring describes the fit).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ._common import numeric_key

__all__ = ["FitParam", "Measured", "parse_fit", "read_measured", "select_probes"]


@dataclass(frozen=True)
class FitParam:
    """A parameter to fit: configuration ``key`` and its bounds [lo, hi]."""

    key: str
    lo: float
    hi: float
    given: bool = True  # False: the key's allowed range (an open end is moved just inside)
    prior: tuple | None = None  # (mu, sigma) of a Gaussian prior, or None


@dataclass(frozen=True)
class Measured:
    """Measured probe temperatures [K]: ``t`` (s), ``T_K`` (probe -> array, NaN = not measured), ``final``."""

    path: str
    t: np.ndarray
    T_K: dict
    final: bool


def _schema_range(key: str):
    from ..damper.config import SCHEMA

    if key.startswith("heat_transfer.scale."):
        return 0.0, 100.0
    node = SCHEMA
    for part in key.split("."):
        part = part.split("[")[0]
        if not isinstance(node, dict) or part not in node:
            return -math.inf, math.inf
        node = node[part]
    if isinstance(node, tuple) and isinstance(node[2], tuple) and len(node[2]) == 2 \
            and all(isinstance(v, (int, float)) for v in node[2]):
        return float(node[2][0]), float(node[2][1])
    return -math.inf, math.inf


def _number(text: str, spec: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ConfigError(f"--fit {spec}: bound {text!r} is not a number; allowed NAME or NAME=LO:HI") from None
    if not math.isfinite(v):
        raise ConfigError(f"--fit {spec}: bound {text!r} is not finite")
    return v


_PRIOR = re.compile(r"^normal\(\s*([^,()]+?)\s*,\s*([^,()]+?)\s*\)$")


def _split_top(text: str) -> list:
    """Split on the commas outside parentheses (``normal(mu,sigma)`` holds one)."""
    out, depth, cur = [], 0, []
    for ch in text:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        if ch == "," and depth == 0:
            out.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
    out.append("".join(cur))
    return out


def parse_fit(text, cfg=None) -> list:
    """``"NAME[=LO:HI][=normal(MU,SIGMA)],..."`` (a string or a list of them) -> [FitParam]; bad names refused.

    A Gaussian prior is written ``NAME=normal(MU,SIGMA)`` or, with bounds, ``NAME=LO:HI:normal(MU,SIGMA)``.

    >>> parse_fit("heat_transfer.scale.external=normal(1,0.5)")[0].prior
    (1.0, 0.5)
    """
    specs = [text] if isinstance(text, str) else list(text)
    out, seen = [], set()
    for spec_all in specs:
        for spec in (s.strip() for s in _split_top(spec_all)):
            if not spec:
                raise ConfigError(f"--fit {spec_all!r}: an empty entry; allowed NAME[=LO:HI],...")
            key, _, bounds = spec.partition("=")
            key = key.strip()
            numeric_key(key, "--fit", cfg)
            lo, hi = _schema_range(key)
            given = False
            prior = None
            bounds = bounds.strip()
            m = re.search(r"(?:^|:)\s*(normal\(.*\))\s*$", bounds)
            if m or bounds.startswith("normal"):
                ptxt = m.group(1) if m else bounds
                pm = _PRIOR.match(ptxt)
                if not pm:
                    raise ConfigError(f"--fit {spec}: prior {ptxt!r}; allowed normal(MU,SIGMA)")
                mu, sg = _number(pm.group(1), spec), _number(pm.group(2), spec)
                if not sg > 0:
                    raise ConfigError(f"--fit {spec}: prior sigma {sg!r}; allowed a number > 0")
                prior = (mu, sg)
                bounds = bounds[: m.start()] if m else ""
            if bounds:
                given = True
                parts = bounds.split(":")
                if len(parts) != 2:
                    raise ConfigError(f"--fit {spec}: bounds {bounds!r}; allowed LO:HI")
                lo, hi = _number(parts[0], spec), _number(parts[1], spec)
                if not lo < hi:
                    raise ConfigError(f"--fit {spec}: lower bound {lo!r} is not below the upper bound {hi!r}")
            if key in seen:
                raise ConfigError(f"--fit {key}: given twice")
            seen.add(key)
            out.append(FitParam(key, lo, hi, given, prior))
    if not out:
        raise ConfigError("--fit: no parameter; allowed NAME[=LO:HI],...")
    return out


def read_measured(path, probes) -> Measured:
    """The measured file, checked against the model's ``probes``; kelvin inside."""
    from ..plots import check_measured_csv

    try:
        t, temps = check_measured_csv(path, probes=list(probes))
    except (ValueError, FileNotFoundError) as exc:
        raise ConfigError(f"--measured: {exc}") from None
    T_K = {p: np.asarray(v, float) + 273.15 for p, v in temps.items()}
    T_K = {p: v for p, v in T_K.items() if np.any(np.isfinite(v))}
    if not T_K:
        raise ConfigError(f"--measured {path}: no measured temperature in any probe column "
                          f"(allowed columns: {', '.join(probes)}, as <probe>[_C] in °C or <probe>_K in K)")
    return Measured(str(path), np.asarray(t, float), T_K, final=len(t) == 1)


def select_probes(measured: Measured, names) -> Measured:
    """``measured`` restricted to the probes ``names`` (a list or ``"P,Q,..."``); each must be measured there."""
    want = [n.strip() for n in (names.split(",") if isinstance(names, str) else names)]
    missing = [n for n in want if n not in measured.T_K]
    if not want or missing or any(not n for n in want):
        raise ConfigError(f"--probes {','.join(want)}: {', '.join(missing) or 'an empty name'} not measured in "
                          f"{measured.path}; allowed: {', '.join(measured.T_K)}")
    return Measured(measured.path, measured.t, {n: measured.T_K[n] for n in want}, measured.final)
