"""How much of a run a correlation spent outside its validity range.

Every correlation keeps its range as data (the ``VALIDITY`` dict of its
module, merged in :data:`correlations.VALIDITY`). Given the dimensionless
groups a path met during a run, as arrays over the time samples (and
paths), :func:`fraction_outside_validity` returns the fraction of the
samples at which any group was outside the range; a run reports it per path
(docs/model.md §7).

Examples
--------
>>> import numpy as np
>>> Re = np.array([50.0, 500.0, 5000.0, 20000.0])
>>> float(fraction_outside_validity("nusselt_disc_in_uniform_stream", Re=Re))
0.5
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import disc, enclosure, external, free, generic, internal, properties, radiation
from ._checks import as_array, result

__all__ = ["ALL_VALIDITY", "validity_range", "outside_validity", "fraction_outside_validity", "horizontal_plate_groups"]

#: {function: {variable: (lo, hi)}} of every module (the same content as correlations.VALIDITY).
ALL_VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    **generic.VALIDITY,
    **internal.VALIDITY,
    **disc.VALIDITY,
    **external.VALIDITY,
    **free.VALIDITY,
    **enclosure.VALIDITY,
    **radiation.VALIDITY,
    **properties.VALIDITY,
}


def validity_range(name: str) -> dict[str, tuple[float, float]]:
    """The validity range {variable: (lo, hi)} of correlation ``name``; ValueError naming the known ones."""
    try:
        return dict(ALL_VALIDITY[name])
    except (KeyError, TypeError):
        raise ValueError(
            f"validity_range: name = {name!r} has no validity range; known: {', '.join(sorted(ALL_VALIDITY))}"
        ) from None


def outside_validity(name: str, **groups: ArrayLike) -> np.ndarray:
    """Boolean array (broadcast shape of the groups): True where any group is outside the range of ``name``.

    Parameters
    ----------
    name : str
        A key of :data:`ALL_VALIDITY` (the correlation function's name).
    **groups : array_like
        One array per variable of the range, named as in the range (e.g.
        ``Re=..., Pr=...``). Variables the range has but that are not
        given raise ValueError; extra names raise ValueError too (a typo
        would otherwise pass silently). Names that are not identifiers
        (``"Re*Pr"``) are passed with ``**{"Re*Pr": x}``.

    Returns
    -------
    ndarray of bool

    Examples
    --------
    >>> outside_validity("nusselt_turbulent_colburn", Re=[5e3, 5e4], Pr=1.0).tolist()
    [True, False]
    """
    ranges = validity_range(name)
    missing = sorted(set(ranges) - set(groups))
    extra = sorted(set(groups) - set(ranges))
    if missing or extra:
        raise ValueError(
            f"outside_validity({name!r}): groups {sorted(groups)} do not match the range's variables "
            f"{sorted(ranges)}" + (f"; missing {missing}" if missing else "") + (f"; unknown {extra}" if extra else "")
        )
    arrays, applies = {}, {}
    for k, v in groups.items():
        if isinstance(v, np.ma.MaskedArray):
            arrays[k] = as_array(v.filled(np.nan))
            applies[k] = ~np.ma.getmaskarray(v)
        else:
            arrays[k] = as_array(v)
            applies[k] = np.ones(arrays[k].shape, dtype=bool)
    shape = np.broadcast_shapes(*(a.shape for a in arrays.values())) if arrays else ()
    out = np.zeros(shape, dtype=bool)
    for var, (lo, hi) in ranges.items():
        v = arrays[var]
        out |= applies[var] & ~((v >= lo) & (v <= hi))  # NaN counts as outside
    return out


def horizontal_plate_groups(
    Ra: ArrayLike, surface_faces_up: ArrayLike, surface_hotter: ArrayLike, lower_method: str = "mcadams"
) -> dict:
    """The groups of :func:`~correlations.free.nusselt_horizontal_plate` for :func:`fraction_outside_validity`.

    Each sample uses one of two forms (hot up / cold down, or hot down / cold
    up) and so one of two ranges; the other is masked.

    Parameters
    ----------
    Ra : array_like
        Rayleigh numbers (with |ΔT|) [-].
    surface_faces_up : bool or array_like of bool
        True where the surface faces up (broadcast against Ra: one per path).
    surface_hotter : bool or array_like of bool
        True where the surface is hotter than the fluid.
    lower_method : {"mcadams", "incropera7"}
        The stable form used (as in ``nusselt_horizontal_plate``).

    Returns
    -------
    dict
        ``{variable: masked array}`` for ``name="nusselt_horizontal_plate"``.

    Examples
    --------
    A base facing down: hotter than the air (stable form, Ra >= 1e5) and colder (unstable, Ra >= 1e4):

    >>> g = horizontal_plate_groups([5e4, 5e4], False, [True, False])
    >>> outside_validity("nusselt_horizontal_plate", **g).tolist()
    [True, False]
    """
    if lower_method not in ("mcadams", "incropera7"):
        raise ValueError(f"horizontal_plate_groups: lower_method = {lower_method!r}; allowed 'mcadams', 'incropera7'")
    Ra_b, up, hot = np.broadcast_arrays(as_array(Ra), np.asarray(surface_faces_up, bool), np.asarray(surface_hotter, bool))
    unstable = np.where(up, hot, ~hot)
    out = {}
    for method in ("mcadams", "incropera7"):
        key = f"Ra (hot down / cold up, method={method!r})"
        mask = unstable if method == lower_method else np.ones_like(unstable)
        out[key] = np.ma.masked_array(Ra_b, mask=mask)
    out["Ra (hot up / cold down)"] = np.ma.masked_array(Ra_b, mask=~unstable)
    return out


def fraction_outside_validity(
    name: str, *, axis: int | None = None, weights: ArrayLike | None = None, **groups: ArrayLike
) -> Any:
    r"""Fraction of the samples at which correlation ``name`` was used outside its validity range.

    .. math::
        f = \frac{\sum_k w_k\,[\text{any group of sample } k \text{ outside}]}{\sum_k w_k}

    Parameters
    ----------
    name : str
        The correlation (a key of :data:`ALL_VALIDITY`).
    axis : int, optional
        The time axis: with groups of shape ``(K, n_paths)`` and ``axis=0``,
        one fraction per path. None: one fraction over all samples.
    weights : array_like, optional
        Weights of the samples along ``axis`` (e.g. the time steps, for a
        non-uniform sampling), >= 0 with a positive sum; default uniform.
    **groups : array_like
        The dimensionless groups, named as in the range (see
        :func:`outside_validity`).

    Returns
    -------
    float or ndarray
        Fraction in [0, 1]; 0 for a correlation with no range.

    Examples
    --------
    Re of two internal-flow paths at three samples, Colburn's range 10^4–10^5:

    >>> import numpy as np
    >>> Re = np.array([[80.0, 2e4], [2000.0, 3e4], [1e4, 5e5]])
    >>> fraction_outside_validity("nusselt_turbulent_colburn", axis=0, Re=Re, Pr=1.0).round(3).tolist()
    [0.667, 0.333]
    """
    bad = outside_validity(name, **groups).astype(np.float64)
    if weights is None:
        return result(np.mean(bad, axis=axis) if bad.size else 0.0)
    w = as_array(weights)
    if np.any(~np.isfinite(w)) or np.any(w < 0) or not np.sum(w) > 0:
        raise ValueError("fraction_outside_validity: weights must be finite, >= 0, with a positive sum")
    if axis is None:
        w = np.broadcast_to(w, bad.shape)
        return result(np.sum(w * bad) / np.sum(w))
    shape = [1] * bad.ndim
    shape[axis] = -1
    wb = w.reshape(shape)
    return result(np.sum(wb * bad, axis=axis) / np.sum(w))
