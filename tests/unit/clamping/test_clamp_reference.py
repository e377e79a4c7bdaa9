"""The reference clamps and the package's isolation."""

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

import clamping
from clamping import (
    BASE_MACHINE_MASS,
    REFERENCE_PROVENANCE,
    ClampError,
    MachineBoundary,
    MachineMass,
    reference_clamps,
)


def test_rod_top_clamp_sits_at_the_rod_top():
    rod_top, base = reference_clamps(0.4)
    assert rod_top.target == "rod" and base.target == "base"
    lo, hi = rod_top.interval()
    assert hi == pytest.approx(0.4, abs=1e-15)
    assert hi - lo == pytest.approx(0.025)


def test_reference_values():
    rod_top, base = reference_clamps(0.4)
    assert rod_top.contact_conductance == 3000.0 and base.contact_conductance == 3000.0
    assert rod_top.fixture.conductance == pytest.approx(45.0 * 1e-3 / 0.1)
    assert base.fixture.conductance == pytest.approx(45.0 * 1.5e-3 / 0.08)
    assert rod_top.machine == MachineBoundary(T=None)
    assert base.machine == MachineBoundary(T=None)
    # rod Ø22 mm, reserve tube OD 51 mm (docs/data.md §4.2 [A])
    g_c = 3000.0 * math.pi * 0.022 * 0.025
    assert rod_top.series_conductance(0.022) == pytest.approx(1 / (1 / g_c + 1 / 0.45))
    g_c = 3000.0 * math.pi * 0.051**2 / 4
    assert base.series_conductance(0.051) == pytest.approx(1 / (1 / g_c + 1 / 0.84375))


def test_base_machine_mass_option():
    _, base = reference_clamps(0.4, base_machine="mass")
    assert isinstance(base.machine, MachineMass)
    assert base.machine == BASE_MACHINE_MASS
    assert BASE_MACHINE_MASS.heat_capacity == pytest.approx(5 * 434.0)


@pytest.mark.parametrize("kw", [dict(rod_length=0.01), dict(rod_length=-1.0), dict(rod_length=math.nan),
                                dict(rod_length=0.4, base_machine="sink")])
def test_bad_reference_arguments(kw):
    with pytest.raises(ClampError):
        reference_clamps(**kw)


def test_every_reference_number_is_tagged():
    assert REFERENCE_PROVENANCE
    for p in REFERENCE_PROVENANCE:
        assert set(p.tag.split("/")) <= {"S", "T", "C", "A", "U"}
        assert p.source


def test_all_lists_exist_and_resolve():
    for mod in (clamping, clamping.clamp, clamping.config, clamping.reference):
        for name in mod.__all__:
            assert hasattr(mod, name), (mod.__name__, name)
    assert sorted(clamping.__all__) == sorted(set(clamping.__all__))


def test_clamping_imports_only_numpy():
    root = Path(__file__).resolve().parents[3]
    code = (
        "import sys, clamping\n"
        "bad = sorted({m.split('.')[0] for m in sys.modules} & "
        "{'fvthermal', 'geometry', 'correlations', 'scipy', 'sympy', 'hypothesis'})\n"
        "print(','.join(bad))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         check=True, cwd=root)
    assert out.stdout.strip() == ""
