"""The registry: every entry runs, is the function of its own name, and is vectorised.

The ``ht`` library's dispatcher ``Nu_conv_internal`` maps its three laminar-entry
method names to the wrong functions (docs/data.md §1.1 "Oracle pitfall"):
these tests guard against that class of bug by checking that each registry
name resolves to the function of the same name, and that calling the entry
gives the same result as calling that function directly.
"""

from __future__ import annotations

import importlib
import sys
import warnings

import numpy as np
import pytest

from correlations import registry
from correlations.registry import (
    KINDS,
    REGISTRY,
    CorrelationEntry,
    get_correlation,
    register_correlation,
    unregister_correlation,
)

# Valid inputs for every registered correlation, inside every validity range
# (so that check=True issues no warning). Keys must equal the registry's names.
VALID_INPUTS: dict[str, dict] = {
    "nusselt_fitted_power_law": dict(Re=500.0, Pr=100.0, C=0.5, m=0.6),
    "nusselt_with_floor": dict(nu_forced=3.0, nu_free=5.0),
    "nusselt_combined_churchill_usagi": dict(nu_forced=3.0, nu_free=5.0),
    "nusselt_laminar_tube_constant_wall_temperature": dict(),
    "nusselt_laminar_tube_constant_heat_flux": dict(),
    "nusselt_laminar_entry_hausen": dict(Re=1000.0, Pr=100.0, L=0.33, D=0.032),
    "nusselt_laminar_entry_sieder_tate": dict(Re=1000.0, Pr=100.0, L=0.33, D=0.032, mu_ratio=1.2),
    "nusselt_laminar_entry_baehr_stephan": dict(Re=1000.0, Pr=100.0, L=0.33, D=0.032),
    "nusselt_turbulent_colburn": dict(Re=5.0e4, Pr=0.7),
    "nusselt_turbulent_dittus_boelter": dict(Re=5.0e4, Pr=5.0, heating=False),
    "nusselt_turbulent_gnielinski": dict(Re=1.0e4, Pr=50.0),
    "friction_factor_smooth_petukhov": dict(Re=1.0e4),
    "nusselt_laminar_annulus": dict(diameter_ratio=0.76, wall="inner"),
    "nusselt_impinging_jet_martin": dict(Re=7692.0, Pr=71.0, D=0.002, r=0.008, H=0.008),
    "nusselt_disc_in_uniform_stream": dict(Re=1.0e4, Pr=0.7),
    "nusselt_disc_stagnation_laminar": dict(Re=80.0, Pr=100.0),
    "nusselt_disc_regime": dict(Re=80.0, Pr=100.0),
    "nusselt_internal_regime": dict(Re=800.0, Pr=100.0, L=0.2, D=0.01, Nu_fd=5.4, Ra_L=1.0e8),
    "nusselt_cylinder_churchill_bernstein": dict(Re=14000.0, Pr=0.70),
    "nusselt_cylinder_hilpert": dict(Re=14000.0, Pr=0.70),
    "nusselt_flat_plate_laminar": dict(Re=2.0e4, Pr=0.70),
    "nusselt_flat_plate_churchill_ozoe": dict(Re=2.0e4, Pr=0.70),
    "nusselt_horizontal_plate_upper_hot": dict(Ra=1.0e6),
    "nusselt_horizontal_plate_lower_hot": dict(Ra=1.0e6, method="incropera7"),
    "nusselt_horizontal_plate": dict(Ra=1.0e6, surface_faces="down", surface_hotter=True),
    "nusselt_vertical_plate_churchill_chu": dict(Ra=1.9e8, Pr=0.70),
    "nusselt_vertical_plate_churchill_chu_laminar": dict(Ra=1.9e8, Pr=0.70),
    "nusselt_vertical_cylinder_popiel_churchill": dict(Ra=1.9e8, Pr=0.70, L=0.38, D=0.051),
    "nusselt_vertical_cylinder_mcadams": dict(Ra=1.9e8),
    "conductivity_ratio_concentric_annulus_raithby_hollands": dict(
        Ra_L=2606.0, Pr=0.70, D_i=0.035, D_o=0.046
    ),
    "conductance_cylindrical_gap": dict(k=0.0298, D_i=0.035, D_o=0.046, length=0.1),
    "exchange_factor_concentric_cylinders": dict(
        eps_inner=0.3, eps_outer=0.9, D_inner=0.035, D_outer=0.046
    ),
    "exchange_factor_to_large_enclosure": dict(eps=0.9),
    "radiation_coefficient_linearized": dict(T_s=353.15, T_inf=298.15, F=0.9),
}

# The numeric argument that the vectorisation test turns into an array.
_STRINGS = (str, bool)


def _numeric_keys(kwargs: dict) -> list[str]:
    return [k for k, v in kwargs.items() if not isinstance(v, _STRINGS)]


def test_valid_inputs_cover_the_registry_exactly():
    assert set(VALID_INPUTS) == set(REGISTRY)


@pytest.mark.parametrize("name", sorted(VALID_INPUTS))
def test_entry_is_the_function_of_its_name(name):
    entry = get_correlation(name)
    assert isinstance(entry, CorrelationEntry)
    assert entry.name == name
    assert entry.func.__name__ == name
    assert entry.kind in KINDS
    # the entry's function is the module attribute of that name (no aliasing)
    module = importlib.import_module(entry.func.__module__)
    assert getattr(module, name) is entry.func


@pytest.mark.parametrize("name", sorted(VALID_INPUTS))
def test_every_entry_runs_with_valid_inputs_without_warning(name):
    entry = get_correlation(name)
    kwargs = VALID_INPUTS[name]
    module = importlib.import_module(entry.func.__module__)
    direct = getattr(module, name)(**kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        via_registry = entry(**kwargs)
        via_func = entry.func(**kwargs, check=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        unchecked = entry(**kwargs, check=False)
    assert np.isfinite(via_registry)
    assert via_registry == direct == via_func == unchecked
    assert isinstance(via_registry, float)


def test_registry_distinguishes_the_laminar_entry_methods():
    """The ht dispatcher bug: three names, three different functions and values."""
    args = dict(Re=1000.0, Pr=100.0, L=0.33, D=0.032)
    names = [
        "nusselt_laminar_entry_hausen",
        "nusselt_laminar_entry_sieder_tate",
        "nusselt_laminar_entry_baehr_stephan",
    ]
    funcs = [get_correlation(n).func for n in names]
    assert len({id(f) for f in funcs}) == 3
    values = [get_correlation(n)(**args) for n in names]
    assert len(set(values)) == 3
    # and each equals the ht individual function of the same correlation
    from ht.conv_internal import (
        laminar_entry_Baehr_Stephan,
        laminar_entry_Seider_Tate,
        laminar_entry_thermal_Hausen,
    )

    ht_values = [
        laminar_entry_thermal_Hausen(1000.0, 100.0, 0.33, 0.032),
        laminar_entry_Seider_Tate(1000.0, 100.0, 0.33, 0.032),
        laminar_entry_Baehr_Stephan(1000.0, 100.0, 0.33, 0.032),
    ]
    np.testing.assert_allclose(values, ht_values, rtol=1e-12)


@pytest.mark.parametrize("name", sorted(n for n, kw in VALID_INPUTS.items() if _numeric_keys(kw)))
def test_every_entry_is_vectorised_and_broadcasts(name):
    func = get_correlation(name).func
    kwargs = VALID_INPUTS[name]
    keys = _numeric_keys(kwargs)
    first = keys[0]
    # first numeric argument: a column (3, 1) of small perturbations; second
    # (if any): a row (4,). Result: shape (3, 4), float64, elementwise equal.
    factors_a = np.array([0.9, 1.0, 1.1])[:, None]
    factors_b = np.array([0.95, 1.0, 1.02, 1.05])
    arr_kwargs = dict(kwargs)
    arr_kwargs[first] = kwargs[first] * factors_a
    if len(keys) > 1:
        arr_kwargs[keys[1]] = kwargs[keys[1]] * factors_b
    out = func(**arr_kwargs, check=False)
    shape = (3, 4) if len(keys) > 1 else (3, 1)
    assert isinstance(out, np.ndarray)
    assert out.dtype == np.float64
    assert out.shape == shape
    for i in range(3):
        for j in range(shape[1]):
            scalar_kwargs = dict(kwargs)
            scalar_kwargs[first] = float(arr_kwargs[first][i, 0])
            if len(keys) > 1:
                scalar_kwargs[keys[1]] = float(arr_kwargs[keys[1]][j])
            scalar = func(**scalar_kwargs, check=False)
            assert isinstance(scalar, float)
            assert out[i, j] == pytest.approx(scalar, rel=1e-13)


def _calls(func, kwargs) -> int:
    """How many Python and C function calls one evaluation makes (sys.setprofile: deterministic, no clock)."""
    n = 0

    def count(frame, event, arg):
        nonlocal n
        if event in ("call", "c_call"):
            n += 1

    sys.setprofile(count)
    try:
        func(**kwargs, check=False)
    finally:
        sys.setprofile(None)
    return n


@pytest.mark.parametrize("name", sorted(n for n, kw in VALID_INPUTS.items() if _numeric_keys(kw)))
def test_every_entry_is_vectorised_on_large_arrays(name):
    """No Python loop over elements: 10^5 elements cost the same number of function calls as 10 (counted, not
    timed: speed is measured in benchmarks/, never by a clock in a test)."""
    func = get_correlation(name).func
    kwargs = dict(VALID_INPUTS[name])
    keys = _numeric_keys(kwargs)
    small, large = dict(kwargs), dict(kwargs)
    small[keys[0]] = np.full(10, kwargs[keys[0]])
    large[keys[0]] = np.full(100_000, kwargs[keys[0]])
    assert func(**large, check=False).shape == (100_000,)
    _calls(func, small)  # warm: first-call imports and caches
    assert _calls(func, large) <= _calls(func, small) + 5


def test_get_correlation_unknown_name_lists_the_known_names():
    with pytest.raises(ValueError, match="nusselt_laminar_entry_hausen") as info:
        get_correlation("Hausen laminar thermal entry")
    assert "Hausen laminar thermal entry" in str(info.value)
    assert "nusselt_cylinder_churchill_bernstein" in str(info.value)


def test_get_correlation_rejects_unhashable_names_with_valueerror():
    with pytest.raises(ValueError, match="known names"):
        get_correlation(["nusselt_laminar_entry_hausen"])  # type: ignore[arg-type]


@pytest.fixture
def restore_registry():
    saved = dict(REGISTRY)
    yield
    REGISTRY.clear()
    REGISTRY.update(saved)


def test_register_a_user_correlation(restore_registry):
    def nusselt_user_fit(Re, Pr, *, check=True):
        return 0.2 * np.asarray(Re) ** 0.7 * np.asarray(Pr) ** (1 / 3)

    entry = register_correlation("nusselt_user_fit", nusselt_user_fit, "external")
    assert get_correlation("nusselt_user_fit") is entry
    assert entry(1000.0, 1.0) == pytest.approx(0.2 * 1000.0**0.7)
    with pytest.raises(ValueError, match="already registered"):
        register_correlation("nusselt_user_fit", nusselt_user_fit, "external")
    replaced = register_correlation("nusselt_user_fit", nusselt_user_fit, "internal", overwrite=True)
    assert replaced.kind == "internal"
    unregister_correlation("nusselt_user_fit")
    with pytest.raises(ValueError, match="not a registered correlation"):
        get_correlation("nusselt_user_fit")


@pytest.mark.parametrize(
    "name, func, kind, match",
    [
        ("", abs, "internal", "name = ''"),
        (3, abs, "internal", "name = 3"),
        ("x", 3.0, "internal", "func = 3.0"),
        ("x", abs, "convection", "kind = 'convection'"),
    ],
)
def test_register_correlation_rejects_bad_arguments(restore_registry, name, func, kind, match):
    with pytest.raises(ValueError, match=match):
        register_correlation(name, func, kind)


def test_builtin_kinds_follow_model_section_7():
    kinds = {name: entry.kind for name, entry in REGISTRY.items()}
    assert kinds["nusselt_laminar_entry_hausen"] == "internal"
    assert kinds["nusselt_impinging_jet_martin"] == "disc"
    assert kinds["nusselt_horizontal_plate"] == "free"
    assert kinds["nusselt_cylinder_churchill_bernstein"] == "external"
    assert kinds["conductivity_ratio_concentric_annulus_raithby_hollands"] == "enclosure"
    assert kinds["radiation_coefficient_linearized"] == "radiation"
    assert registry.KINDS == KINDS


def test_churchill_usagi_lies_between_the_larger_term_and_its_max_and_tends_to_the_floor():
    """Nu^n = Nu_F^n + Nu_N^n: max(F, N) <= Nu <= 2^(1/n) max(F, N), -> max() as n -> infinity, smooth in Nu_F."""
    from correlations import nusselt_combined_churchill_usagi as cu, nusselt_with_floor

    F = np.linspace(0.0, 40.0, 81)
    Nu = cu(F, 10.0)
    assert np.all(Nu >= np.maximum(F, 10.0) * (1 - 1e-15)) and np.all(Nu <= 2 ** (1 / 3) * np.maximum(F, 10.0) + 1e-12)
    np.testing.assert_allclose(cu(F, 10.0, n=200.0), nusselt_with_floor(F, 10.0), rtol=4e-3)
    dF = 1e-6
    assert np.all((cu(F[1:] + dF, 10.0) - cu(F[1:], 10.0)) / dF > 0)  # the floor's derivative is 0 below 10
    with pytest.raises(ValueError, match="n = 0.5"):
        cu(1.0, 1.0, n=0.5)
