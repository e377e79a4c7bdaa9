"""A registry of the correlations, to pick a method by name (e.g. from a configuration file).

Every correlation function of the package is registered under its own
``__name__``: the mapping name -> function is built from the functions
themselves, so a name cannot point at another function (the ``ht`` library's
``Nu_conv_internal`` dispatcher has exactly that bug for its laminar-entry
methods, docs/data.md §1.1 "Oracle pitfall"; a test guards against the
class of bug here).

Users add their own with :func:`register_correlation`.

Examples
--------
>>> entry = get_correlation("nusselt_cylinder_churchill_bernstein")
>>> entry.kind
'external'
>>> round(float(entry(6071.0, 0.70)), 1)
40.6
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from . import disc, enclosure, external, free, generic, internal, radiation

__all__ = [
    "KINDS",
    "CorrelationEntry",
    "REGISTRY",
    "get_correlation",
    "register_correlation",
    "unregister_correlation",
]

#: The kinds of heat-exchange situation a correlation serves (docs/model.md §7).
KINDS: tuple[str, ...] = (
    "internal",  # forced flow in tubes and annuli (oil in the chambers)
    "external",  # forced flow across or along outer surfaces (air)
    "disc",  # flow perpendicular to a disc (valves, piston, end faces)
    "free",  # free convection on immersed surfaces
    "enclosure",  # free convection / conduction across an enclosed gap
    "radiation",  # grey-body exchange
    "generic",  # forms that serve several pairs (fitted law, floor)
)


@dataclass(frozen=True)
class CorrelationEntry:
    """A registered correlation: its name, the function and the kind of situation.

    Calling the entry calls the function.
    """

    name: str
    func: Callable[..., Any]
    kind: str

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.func(*args, **kwargs)


#: name -> CorrelationEntry. Prefer :func:`register_correlation` to editing it.
REGISTRY: dict[str, CorrelationEntry] = {}


def register_correlation(
    name: str, func: Callable[..., Any], kind: str, *, overwrite: bool = False
) -> CorrelationEntry:
    """Register a correlation under ``name``.

    Parameters
    ----------
    name : str
        Registry name, non-empty.
    func : callable
        The correlation (vectorised, ``check`` keyword recommended).
    kind : str
        One of :data:`KINDS`.
    overwrite : bool
        Replace an existing entry of the same name; otherwise that is an error.

    Returns
    -------
    CorrelationEntry

    Raises
    ------
    ValueError
        For an empty or non-string name, a non-callable func, an unknown kind,
        or an existing name without ``overwrite=True``.

    Examples
    --------
    >>> def nusselt_my_fit(Re, Pr, *, check=True):
    ...     return 0.3 * Re**0.6 * Pr ** (1 / 3)
    >>> entry = register_correlation("nusselt_my_fit", nusselt_my_fit, "internal")
    >>> round(float(get_correlation("nusselt_my_fit")(1000.0, 100.0)), 2)
    87.86
    >>> unregister_correlation("nusselt_my_fit")
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"register_correlation: name = {name!r} is not allowed; give a non-empty str")
    if not callable(func):
        raise ValueError(f"register_correlation: func = {func!r} is not allowed; it must be callable")
    if kind not in KINDS:
        raise ValueError(
            f"register_correlation: kind = {kind!r} is not allowed; kind must be one of {list(KINDS)}"
        )
    if name in REGISTRY and not overwrite:
        raise ValueError(
            f"register_correlation: name = {name!r} is already registered "
            f"(to {REGISTRY[name].func.__qualname__}); pass overwrite=True to replace it"
        )
    entry = CorrelationEntry(name=name, func=func, kind=kind)
    REGISTRY[name] = entry
    return entry


def unregister_correlation(name: str) -> None:
    """Remove a registered correlation; ValueError (listing the known names) if absent."""
    get_correlation(name)
    del REGISTRY[name]


def get_correlation(name: str) -> CorrelationEntry:
    """Return the registry entry ``name`` (callable; ``.func``, ``.kind``).

    Raises
    ------
    ValueError
        For an unknown name, listing the known names.
    """
    try:
        return REGISTRY[name]
    except (KeyError, TypeError):
        known = ", ".join(sorted(REGISTRY))
        raise ValueError(
            f"get_correlation: name = {name!r} is not a registered correlation; known names: {known}"
        ) from None


_BUILTIN: tuple[tuple[Callable[..., Any], str], ...] = (
    (generic.nusselt_fitted_power_law, "generic"),
    (generic.nusselt_with_floor, "generic"),
    (generic.nusselt_combined_churchill_usagi, "generic"),
    (internal.nusselt_laminar_tube_constant_wall_temperature, "internal"),
    (internal.nusselt_laminar_tube_constant_heat_flux, "internal"),
    (internal.nusselt_laminar_entry_hausen, "internal"),
    (internal.nusselt_laminar_entry_sieder_tate, "internal"),
    (internal.nusselt_laminar_entry_baehr_stephan, "internal"),
    (internal.nusselt_turbulent_colburn, "internal"),
    (internal.nusselt_turbulent_dittus_boelter, "internal"),
    (internal.nusselt_turbulent_gnielinski, "internal"),
    (internal.friction_factor_smooth_petukhov, "internal"),
    (internal.nusselt_laminar_annulus, "internal"),
    (internal.nusselt_internal_regime, "internal"),
    (disc.nusselt_impinging_jet_martin, "disc"),
    (disc.nusselt_disc_in_uniform_stream, "disc"),
    (disc.nusselt_disc_stagnation_laminar, "disc"),
    (disc.nusselt_disc_regime, "disc"),
    (external.nusselt_cylinder_churchill_bernstein, "external"),
    (external.nusselt_cylinder_hilpert, "external"),
    (external.nusselt_flat_plate_laminar, "external"),
    (external.nusselt_flat_plate_churchill_ozoe, "external"),
    (free.nusselt_horizontal_plate_upper_hot, "free"),
    (free.nusselt_horizontal_plate_lower_hot, "free"),
    (free.nusselt_horizontal_plate, "free"),
    (free.nusselt_vertical_plate_churchill_chu, "free"),
    (free.nusselt_vertical_plate_churchill_chu_laminar, "free"),
    (free.nusselt_vertical_cylinder_popiel_churchill, "free"),
    (free.nusselt_vertical_cylinder_mcadams, "free"),
    (enclosure.conductivity_ratio_concentric_annulus_raithby_hollands, "enclosure"),
    (enclosure.conductance_cylindrical_gap, "enclosure"),
    (radiation.exchange_factor_concentric_cylinders, "radiation"),
    (radiation.exchange_factor_to_large_enclosure, "radiation"),
    (radiation.radiation_coefficient_linearized, "radiation"),
)

for _func, _kind in _BUILTIN:
    register_correlation(_func.__name__, _func, _kind)
del _func, _kind
