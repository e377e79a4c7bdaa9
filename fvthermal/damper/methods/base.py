"""What a convection method is: :class:`ConvectionMethod`, the one base class of the layout's ``method`` names.

A *method* turns the layout's ``wets`` rules of one kind into h [W/m² K] for all their paths at once (docs/model.md
§7). It states, as data, everything the compiler, the signal, the averager, the schema and the validity report need:

==================  ===========================================================================================
attribute           meaning
==================  ===========================================================================================
``name``            the layout's ``method = "..."``
``params``          the layout keys of a ``wets`` rule and their defaults (``None``: required), evaluated as
                    layout expressions; arrays over the paths in :meth:`h` (``p["D"]``...)
``constants``       ``{context attribute: (heat_transfer key, default)}``: fitted constants and preset values
                    read from ``heat_transfer`` (the schema's keys) into the context
``group``           its ``heat_transfer.scale`` group (the sensitivity knob, docs/model.md §7)
``moving``          whether h reads the stroke speed |v(t)| (the averager samples it per period sample)
``reads_wall``      whether h reads the wall's temperature (the path's ``p["wall"]``: index of the wall volume)
``fluid``           ``"oil"`` (``p["chamber"]``: index of the oil space), ``"gas"`` or ``None`` (any fluid)
``faces_air``       whether it faces the ambient air: the air film properties of its walls are computed with
                    every other such method's (:meth:`ConvectionClasses.air`)
``free``            ``"plate"`` / ``"cylinder"`` / ``None``: its free-convection Nu, batched with the others of
                    that shape (:meth:`ConvectionClasses.free_nu`); the method gives :meth:`free_input`
==================  ===========================================================================================

and two functions on arrays: :meth:`h` ((K, n) or (n,) for the n paths of the method, K samples of the context) and
:meth:`outside_range` (per path, the fraction of the K samples at which the correlation that sets h is outside its
published range; docs/model.md §7 "Validity").
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

import correlations as cr

__all__ = ["ConvectionMethod", "G_EARTH", "RULE_KEYS", "cylinder_nu", "fraction_where", "masked", "plate_nu"]

G_EARTH = 9.80665  # [m/s²]
#: The keys of a layout's ``wets`` rule besides its method's parameters (docs/model.md §11).
RULE_KEYS = frozenset({"fluid", "surface", "method", "z", "at", "area", "perimeter", "emissivity"})


def plate_nu(Ra, unstable):
    """Horizontal plates (McAdams; docs/model.md §7): the unstable form where ``unstable``, else the stable one."""
    return cr.nusselt_horizontal_plate(Ra, "up", unstable, check=False)


def cylinder_nu(Ra, Pr, L, D):
    """Vertical cylinders, Popiel–Churchill (docs/model.md §7)."""
    return cr.nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, L, D, check=False)


def masked(a, mask):
    """``a`` broadcast to ``mask``'s shape, masked where ``mask`` is false."""
    return np.ma.masked_array(np.broadcast_to(a, mask.shape), mask=~mask)


def fraction_where(name, sets, **groups):
    """Per path (axis 1), the fraction of the K samples (axis 0) at which correlation ``name`` sets h (``sets``, (K, n))
    and its groups are outside its published range (:func:`correlations.fraction_outside_validity`)."""
    sets = np.asarray(sets, dtype=bool)
    if not sets.any():
        return np.zeros(sets.shape[1])
    return np.asarray(cr.fraction_outside_validity(name, axis=0, **{k: masked(v, sets) for k, v in groups.items()}),
                      dtype=float)


class ConvectionMethod:
    """Base class of a convection method (see the module text); subclass it and :func:`register_method` an instance.

    The context ``ctx`` of :meth:`h` holds ``K`` (samples), ``v`` (K, 1) stroke speeds [m/s], ``T`` the volume
    temperatures [K], per oil space ``oil_nu``, ``oil_k``, ``oil_Pr``, ``oil_beta``, the gas's ``T_gas``, ``gas_nu``,
    ``gas_k``, ``gas_Pr``, ``T_amb``, ``scale`` (group -> factor) and each declared constant. ``p`` maps each
    parameter (and ``path``, ``wall``, ``chamber``, ``up`` for faces) to an array over the method's paths.
    """

    name: ClassVar[str] = ""
    params: ClassVar[dict] = {}
    constants: ClassVar[dict] = {}
    group: ClassVar[str] = ""
    moving: ClassVar[bool] = False
    reads_wall: ClassVar[bool] = True
    fluid: ClassVar[str | None] = None
    faces_air: ClassVar[bool] = False
    free: ClassVar[str | None] = None
    doc: ClassVar[str] = ""

    # ------------------------------------------------------------ build time
    def complete(self, prm: dict, rule: dict, fluid, compiler=None) -> dict:
        """Fill in parameters that default to a property of the fluid space or of the compiled layout (``compiler``:
        its excitation ``ex``, layout ``R``); called once per ``wets`` rule."""
        return prm

    def freeze(self, p: dict) -> None:
        """Derive build-time arrays from the parameter columns ``p`` (in place), after the layout is compiled."""

    # ------------------------------------------------------------ evaluation
    def columns(self, p: dict):
        """(n_columns, column of each path): the distinct h(t) of the method (default: one per path)."""
        n = len(p["path"])
        return n, np.arange(n)

    def h_columns(self, ctx, p, cl) -> np.ndarray:
        """h of each distinct column (K, n_columns) (default: :meth:`h`)."""
        return _rows(np.asarray(self.h(ctx, p, cl)), ctx.K, len(p["path"]))

    def free_input(self, ctx, p, cl) -> tuple:
        """The free-convection inputs at the temperatures (1-D over the paths): a plate's ``(Ra, unstable)``, a
        cylinder's ``(Ra, Pr, L, D)``."""
        raise NotImplementedError(f"method {self.name!r} has no free convection")

    def h(self, ctx, p, cl) -> Any:  # pragma: no cover - abstract
        """h [W/m² K] of the method's paths, (K, n) or (n,); ``cl``: the :class:`ConvectionClasses` (air films,
        free convection: ``cl.air(ctx, self.name)``, ``cl.free(ctx, self.name)``)."""
        raise NotImplementedError

    def outside_range(self, ctx, p, cl) -> Any:
        """Per path (n,), the fraction of the K samples at which the law that sets h is outside its published range
        (0 where it is inside), or None: the method states no range (the report lists such paths apart)."""
        return None

    def describe(self) -> str:
        """One line for messages and docs: name, parameters, group."""
        prm = ", ".join(k if v is None else f"{k} = {v}" for k, v in self.params.items())
        return f"{self.name}({prm}) [scale group {self.group!r}]"


def _rows(h, K, n):
    """``h`` (n,) or (K, n) as a (K, n) array (a view)."""
    if h.ndim == 1 and K == 1:
        return h[None]
    return h if h.shape == (K, n) else np.broadcast_to(h, (K, n))
