"""Issue 19: convection methods are objects in one registry. A method registered from a user's own module (written to
a temporary directory and imported at test time) is used from a layout file with no other file touched; the run
closes its ledger, the new method sets the paths' h, and the validity report lists them."""

import importlib
import sys
import textwrap
from importlib import resources

import numpy as np
import pytest

import correlations as cr
from fvthermal.damper.config import load_config
from fvthermal.damper.methods import (ConvectionMethod, get_method, method_constants, method_names, register_method,
                                      scale_groups, unregister_method)
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.damper.validity import validity_fractions
from fvthermal.errors import ConfigError

USER_MODULE = '''
"""A user's correlation: the reserve tube in a steady cross-flow of air at speed U (Churchill-Bernstein)."""
import numpy as np
import correlations as cr
from fvthermal.damper.methods import ConvectionMethod, register_method


class CrossFlowTube(ConvectionMethod):
    name = "cross_flow_tube"
    params = {"L": None, "D": None, "U": 1.0}
    group = "external"
    faces_air = True
    doc = "Churchill-Bernstein cross-flow at a fixed air speed"

    def h(self, ctx, p, cl):
        Tw, Tf, nu, k, Pr, Ra = cl.air(ctx, self.name)
        Re = p["U"] * p["D"] / nu
        return ctx.scale[self.group] * cr.nusselt_cylinder_churchill_bernstein(Re, Pr, check=False) * k / p["D"]

    def outside_range(self, ctx, p, cl):
        Tw, Tf, nu, k, Pr, Ra = cl.air(ctx, self.name)
        Re = np.broadcast_to(p["U"] * p["D"] / nu, (ctx.K, len(p["path"])))
        return cr.fraction_outside_validity("nusselt_cylinder_churchill_bernstein", axis=0, **{"Re*Pr": Re * Pr})


register_method(CrossFlowTube)
'''


@pytest.fixture
def user_method(tmp_path, monkeypatch):
    (tmp_path / "my_crossflow.py").write_text(textwrap.dedent(USER_MODULE))
    monkeypatch.syspath_prepend(str(tmp_path))
    mod = importlib.import_module("my_crossflow")
    yield mod
    unregister_method("cross_flow_tube")
    sys.modules.pop("my_crossflow", None)


def _layout(tmp_path, U="3.0"):
    text = resources.files("fvthermal").joinpath("data/layouts/twintube.toml").read_text(encoding="utf-8")
    assert text.count('method = "tube_ext"') == 1
    text = text.replace('name = "twintube"', 'name = "twintube_crossflow"', 1)
    text = text.replace('method = "tube_ext"', f'method = "cross_flow_tube"\nU = "{U}"')
    f = tmp_path / "crossflow.toml"
    f.write_text(text)
    return f


def test_a_method_registered_from_a_users_module_runs_from_a_layout_file(tmp_path, user_method):
    assert "cross_flow_tube" in method_names() and get_method("cross_flow_tube").group == "external"
    cfg = load_config().with_overrides(layout=str(_layout(tmp_path)), **{"test.duration_s": 300.0,
                                                                        "solver.output_interval_s": 30.0})
    model = build_model(cfg)
    c = model.compiler
    mine = [i for i, e in enumerate(c.conv) if e[3] == "cross_flow_tube"]
    assert mine and "tube_ext" not in c.classes.arr
    # h of the new method: Churchill-Bernstein at Re = U D / nu(T_film), by hand for one state
    T = np.full(len(model.volume_names), 330.0)
    s = c.signal(2.0, T)
    Tf = 0.5 * (330.0 + c.T_amb)
    nu, k, Pr = cr.air_kinematic_viscosity(Tf), cr.air_conductivity(Tf), cr.air_prandtl(Tf)
    D = float(c.classes.arr["cross_flow_tube"]["D"][0])
    h = cr.nusselt_cylinder_churchill_bernstein(3.0 * D / nu, Pr) * k / D
    np.testing.assert_allclose(s[mine], h, rtol=1e-12)
    res = run_model(model)
    assert abs(res.solution.ledger.residual) < 1e-9
    frac = validity_fractions(model, res.solution, rows=2, samples=32)
    assert {c.conv[i][0] for i in mine} <= set(frac)
    assert all(frac[c.conv[i][0]] == 0.0 for i in mine)  # Re Pr >> 0.2: inside Churchill-Bernstein's range


def test_the_scale_group_of_a_registered_method_scales_it(tmp_path, user_method):
    f = _layout(tmp_path)
    T = None
    hs = []
    for s in (1.0, 2.0):
        model = build_model(load_config().with_overrides(layout=str(f), **{"heat_transfer.scale": {"external": s}}))
        c = model.compiler
        mine = [i for i, e in enumerate(c.conv) if e[3] == "cross_flow_tube"]
        T = np.full(len(model.volume_names), 320.0) if T is None else T
        hs.append(c.signal(1.0, T)[mine])
    np.testing.assert_array_equal(hs[1], 2.0 * hs[0])


def test_an_unknown_method_or_a_missing_parameter_is_refused_by_name(tmp_path):
    f = _layout(tmp_path)  # the method is not registered here
    with pytest.raises(ConfigError, match=r"method 'cross_flow_tube', allowed: internal, disc"):
        build_model(load_config().with_overrides(layout=str(f)))


def test_a_missing_parameter_of_a_registered_method_is_refused_by_name(tmp_path, user_method):
    f = _layout(tmp_path)
    f.write_text(f.read_text().replace('D = "rt_d_out"', "", 1))
    with pytest.raises(ConfigError, match=r"wets\[\d+\]: method 'cross_flow_tube' needs 'D'"):
        build_model(load_config().with_overrides(layout=str(f)))


def test_registry_refuses_bad_methods():
    class NoGroup(ConvectionMethod):
        name = "no_group"

    with pytest.raises(ValueError, match="group"):
        register_method(NoGroup)

    class Clash(ConvectionMethod):
        name = "tube_ext"
        group = "external"

    with pytest.raises(ValueError, match="already registered"):
        register_method(Clash)

    class BadKey(ConvectionMethod):
        name = "bad_key"
        group = "free"
        params = {"surface": None}

    with pytest.raises(ValueError, match="'surface' is a key the wets rules already use"):
        register_method(BadKey)


def test_one_vocabulary_of_groups_and_the_constants_for_the_schema():
    groups = scale_groups()
    assert groups[:5] == ("internal", "disc", "external", "free", "gas_gap")  # the heat_transfer.scale contract
    assert {get_method(n).group for n in method_names()} <= set(groups)
    consts = method_constants()
    assert {"internal_C", "internal_m", "external_C", "external_m", "fan_air_speed_m_s", "gas_gap"} <= set(consts)
    with pytest.raises(ConfigError, match=r"heat_transfer\.scale\.extrnal.*did you mean 'external'.*allowed here: disc, external, free, gas_gap, internal"):
        build_model(load_config().with_overrides(**{"heat_transfer.scale": {"extrnal": 2.0}}))
