"""Package layout: the engine stands alone."""

import json
import subprocess
import sys

import pytest

FORBIDDEN = ("geometry", "correlations", "clamping")


def loaded_modules(code):
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys, json; print(json.dumps(sorted(sys.modules)))"],
                         capture_output=True, text=True, check=True, timeout=120)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_import_fvthermal_loads_no_model_packages():
    mods = loaded_modules("import fvthermal; fvthermal.Network, fvthermal.solve_implicit, fvthermal.solve_periodic_averaged")
    # the check is not vacuous: the engine itself was imported in that interpreter (its names load on first use)
    assert {"fvthermal", "fvthermal.network", "fvthermal.solvers", "fvthermal.periodic"} <= set(mods)
    bad = [m for m in mods if m.split(".")[0] in FORBIDDEN]
    assert bad == []
    assert "fvthermal.damper" not in mods  # imported on use only


def test_engine_submodules_load_no_model_packages():
    mods = loaded_modules("import fvthermal.symbolic, fvthermal.compiled, fvthermal.solvers, fvthermal.periodic, "
                          "fvthermal.solution, fvthermal.errors")
    assert [m for m in mods if m.split(".")[0] in FORBIDDEN] == []


@pytest.mark.parametrize("name", ["Network", "Solid", "Liquid", "Gas", "Junction", "Boundary", "Conduction",
                                  "Convection", "Radiation", "Advection", "Source", "solve_explicit",
                                  "solve_implicit", "solve_steady", "solve_ivp_reference", "solve_periodic_averaged",
                                  "solve_periodic_steady", "averaging_error_estimate", "explicit_stable_step",
                                  "NetworkError", "SolverError", "StabilityError", "Solution", "EnergyLedger"])
def test_public_api_is_exported(name):
    import fvthermal

    assert name in fvthermal.__all__ and hasattr(fvthermal, name)
