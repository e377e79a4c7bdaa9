"""Layouts beyond one axis (docs/model.md §11): a piggyback reservoir on its own axis, joined to the body by a hose
stream, runs from its file alone with a closed ledger, a constant oil volume and an equation per volume; overlaps,
wetting and radial contacts are computed on one axis only; `fvthermal layouts FILE` describes any file; the LaTeX
document breaks long equations (no overfull line); the monotube's own defaults come from its layout."""

import json
import re
import shutil
import subprocess
from importlib import resources

import numpy as np
import pytest
import sympy as sp

from fvthermal.cli import main
from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.errors import ConfigError

PIGGYBACK = str(resources.files("fvthermal").joinpath("data/layouts/piggyback.toml"))


def _text():
    return resources.files("fvthermal").joinpath("data/layouts/piggyback.toml").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def pb_model():
    return build_model(load_config().with_overrides(layout=PIGGYBACK, **{"test.duration_s": 300.0,
                                                                         "solver.output_interval_s": 30.0}))


def test_the_reservoir_lies_on_its_own_axis(pb_model):
    R = pb_model.geometry
    assert {p.axis for n, p in R.parts.items() if n.startswith("reservoir") or n == "floating_piston"} == {"reservoir"}
    assert {R.parts[n].axis for n in ("pressure_tube", "rod", "piston", "base")} == {"main"}
    assert R.fluids["reso"].axis == "reservoir" and R.fluids["gas"].axis == "reservoir" and R.fluids["amb"].axis is None
    ns = R.ns
    assert R.axis_distance("main", "reservoir") == pytest.approx(ns["D_o"] / 2 + ns["Dr_o"] / 2 + ns["reservoir"]["clearance_m"],
                                                                 rel=1e-12)
    # the reservoir's oil and gas wet only the reservoir's parts; the body's oil only the body's
    paths = pb_model.network.paths
    for name in paths:
        a, *rest = name.split("-")
        if a in ("reso", "gas"):
            assert rest[0] in {"rs1", "rs2", "rsb", "rst", "fp"}, name
        if a in ("rco", "cco"):
            assert not rest[0].startswith(("rs", "fp")), name


def test_piggyback_runs_from_the_file_alone_with_a_closed_ledger(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["run", "--layout", PIGGYBACK, "--duration", "300", "--quiet", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["title"] == "fvthermal piggyback-reservoir damper"
    assert abs(summary["energy"]["residual"]) < 1e-9 * summary["energy"]["input_J"]
    assert {"reso", "gas", "fp", "rs1"} <= set(summary["volumes"]) and "T_res" in summary["probes_K"]
    # the reservoir warms (oil comes in from the body) but stays cooler than the body's oil
    T = summary["final_K"]
    assert T["reso"] > 293.15 + 1.0 and T["reso"] < T["cco"]


def test_oil_volume_is_constant_and_the_gas_takes_the_rod_volume(pb_model):
    R = pb_model.geometry
    f, ns = R.fluids, R.ns
    x = np.linspace(*R.stroke, 9)
    oil = f["rco"].volume(x) + f["cco"].volume(x) + f["reso"].volume(x)
    np.testing.assert_allclose(oil, oil[0], rtol=1e-12)
    np.testing.assert_allclose(f["gas"].volume(x) - f["gas"].volume(0.0), ns["A_r"] * x, rtol=1e-12, atol=1e-15)
    # the floating piston's lower face bounds the gas at every x
    fp = R.parts["floating_piston"]
    np.testing.assert_allclose(f["gas"].hi[0] + f["gas"].hi[1] * x, fp.frame[0] + fp.frame[1] * x, rtol=1e-12)


def test_the_streams_keep_the_oil_mass_across_the_axes(pb_model):
    res = run_model(pb_model, "implicit", dt=0.01, duration=6.0)
    assert abs(res.solution.ledger.residual) < 1e-9
    sig = pb_model.compiler.signal
    t = np.linspace(0.0, 6.0, 121)
    s = sig(t, np.full(len(pb_model.volume_names), 320.0))
    names = [st[0] for st in pb_model.compiler.streams]
    hose = s[:, sig.off_mdot + names.index("hose")]
    rho = float(pb_model.compiler.oil.density(320.0, check=False))
    # the hose carries the rod volume: mdot = rho A_r x' (from the reservoir in rebound)
    np.testing.assert_allclose(hose, rho * pb_model.geometry.ns["A_r"] * pb_model.excitation.v(t), rtol=1e-9, atol=1e-15)


def test_an_energy_equation_per_volume(pb_model):
    eq = pb_model.network.equations()
    assert eq.volumes == pb_model.volume_names
    T = eq.symbols
    for v in eq.volumes:
        assert eq.rhs[v] != 0 and T[v] in eq.rhs[v].free_symbols, v
    # the hose advects between the axes: the reservoir oil's equation reads the compression chamber's temperature
    assert T["cco"] in eq.rhs["reso"].free_symbols and T["reso"] in eq.rhs["cco"].free_symbols


def _edit(tmp_path, old, new, count=1):
    text = _text()
    assert old in text
    f = tmp_path / "pb_bad.toml"
    f.write_text(text.replace(old, new, count))
    return str(f)


def test_without_the_axis_the_reservoir_overlaps_the_body(tmp_path):
    f = tmp_path / "one_axis.toml"  # every part and space on the main axis (the [[axis]] table kept, unused)
    f.write_text(_text().replace('axis = "reservoir"\n', "").replace('[[axis]]\nname = "reservoir"', '[[axis]]\nname = "unused"'))
    f = str(f)
    with pytest.raises(ConfigError, match=r"parts '.*' \(.*\) and '.*' \(.*\) overlap in space"):
        build_model(load_config().with_overrides(layout=f))


def test_an_axis_too_close_to_the_body_is_refused(tmp_path):
    f = _edit(tmp_path, 'offset = "axis_offset"', 'offset = "0.5 * axis_offset"')
    with pytest.raises(ConfigError, match=r"axis 'main'\) and 'reservoir_.*axis 'reservoir'\) overlap in space: their axes are "
                                          r"0\.022 m apart.*allowed: an axis offset >= 0\.04 m"):
        build_model(load_config().with_overrides(layout=f))


def test_a_fluid_cannot_wet_a_part_on_another_axis(tmp_path):
    f = _edit(tmp_path, 'fluid = "reso"\nsurface = "reservoir_tube.inner"', 'fluid = "reso"\nsurface = "pressure_tube.inner"')
    with pytest.raises(ConfigError, match=r"wets 'reso' \(axis 'reservoir'\) and 'pressure_tube' \(axis 'main'\) lie on two axes"):
        build_model(load_config().with_overrides(layout=f))


def test_a_radial_contact_across_axes_is_refused(tmp_path):
    f = _edit(tmp_path, 'a = "floating_piston.outer"\nb = "reservoir_tube.inner"', 'a = "floating_piston.outer"\nb = "pressure_tube.inner"')
    with pytest.raises(ConfigError, match=r"radial contact of 'floating_piston' \(axis 'reservoir'\) and 'pressure_tube'"):
        build_model(load_config().with_overrides(layout=f))


@pytest.mark.parametrize("old,new,pattern", [
    ('axis = "reservoir"\nextent = ["zr_lo"', 'axis = "reservior"\nextent = ["zr_lo"', r"axis = 'reservior': no such axis"),
    ('offset = "axis_offset"', 'offset = "-axis_offset"', r"axis 'reservoir': offset = -0\.044 m.*allowed: offset > 0"),
    ('name = "amb"\nlabel', 'name = "amb"\naxis = "reservoir"\nlabel', r"the ambient surrounds every axis"),
    ('angle_deg = "0"', 'angle = "0"', r"axis\[0\]: unknown key 'angle'"),
    ('kinetic = "piston"', 'kinetic = "pistn"', r"power\.kinetic: 'pistn' is not a stream; streams: piston, hose"),
    ('shares = { hose = "alpha_bv" }', 'shares = { hoses = "alpha_bv" }', r"power\.shares\.hoses: 'hoses' is not a stream"),
    ('gas_force_area = "A_r"', 'gas_force = "A_r"', r"power\.gas_force: unknown key; allowed: friction, gas, gas_force_area"),
])
def test_bad_axes_and_power_entries_are_refused_with_the_field_named(tmp_path, old, new, pattern):
    f = _edit(tmp_path, old, new)
    with pytest.raises(ConfigError, match=pattern):
        build_model(load_config().with_overrides(layout=f))


def test_layouts_describes_any_file(tmp_path, capsys):
    f = tmp_path / "mine.toml"
    f.write_text(_text().replace('name = "piggyback"', 'name = "my_piggyback"', 1))
    assert main(["layouts", str(f), "--json"]) == 0
    (d,) = json.loads(capsys.readouterr().out)
    assert d["name"] == "my_piggyback" and d["file"] == str(f.resolve())
    assert d["part_axes"]["reservoir_tube"] == "reservoir" and d["fluid_axes"]["reso"] == "reservoir"
    assert {"name": "hose", "from": "reso", "to": "cco", "rate": "A_r"} in d["streams"]
    assert d["n_volumes"] == len(d["volumes"]) == 19 and d["defaults"]["gas"]["fill_pressure_Pa"] == 2.0e6
    assert main(["layouts", str(f)]) == 0
    out = capsys.readouterr().out
    assert "reservoir_tube [rs1, rs2] @reservoir" in out and "hose reso -> cco" in out
    assert main(["layouts"]) == 0 and {"twintube:", "monotube:", "piggyback:"} <= set(re.findall(r"^(\w+:)", capsys.readouterr().out, re.M))


def test_layouts_refuses_a_bad_file_in_one_line(tmp_path, capsys):
    f = _edit(tmp_path, 'method = "tube_ext"', 'method = "fan"')
    assert main(["layouts", f]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "method 'fan'" in err[0]


def test_monotube_defaults_come_from_its_layout():
    cfg = load_config().with_overrides(layout="monotube")
    assert cfg.get("title") == "fvthermal monotube damper" and cfg.get("gas.fill_pressure_Pa") == 2.5e6
    twin = load_config()
    assert twin.get("title") == "fvthermal reference twin-tube damper" and twin.get("gas.fill_pressure_Pa") == 6.0e5
    own = load_config().with_overrides(layout="monotube", title="mine", **{"gas.fill_pressure_Pa": 3.0e6})
    assert own.get("title") == "mine" and own.get("gas.fill_pressure_Pa") == 3.0e6  # the configuration's own win
    # the gas mass follows the layout's fill: p V = m R T at the fill state
    model = build_model(cfg)
    g = model.network.volumes["gas"]
    V = model.geometry.fluids["gas"].volume(0.0)
    assert g.mass == pytest.approx(2.5e6 * V / (296.8 * 293.15), rel=1e-12)


def test_a_layout_default_outside_the_schema_is_refused(tmp_path):
    f = _edit(tmp_path, "[defaults.gas]\nfill_pressure_Pa = 2.0e6", "[defaults.gas]\nfill_presure_Pa = 2.0e6")
    with pytest.raises(ConfigError, match=r"layout 'piggyback': \[defaults\]: .*fill_presure_Pa"):
        load_config().with_overrides(layout=f)


def test_long_equations_are_broken_between_terms(pb_model):
    from fvthermal.symbolic import latex_width_pt

    eq = pb_model.network.equations()
    for v in eq.volumes:
        lines = eq.latex_lines(v, 300.0, indent_pt=50.0)
        joined = " ".join(lines)
        assert re.sub(r"\s+", " ", joined) == re.sub(r"\s+", " ", eq.latex(v)), v  # the same terms, signs and order
        head = sp.latex(eq.lhs[v]) + " = "
        terms = {sp.latex(t).lstrip("-").strip() for t in sp.Add.make_args(eq.rhs[v])}
        for k, ln in enumerate(lines):  # a line over the width holds one term only (a term is never split)
            body = (ln[len(head):] if k == 0 else ln).lstrip("+- ").strip()
            assert latex_width_pt(ln) + (50.0 if k else 0.0) <= 300.0 or body in terms, (v, ln)
    assert max(len(eq.latex_lines(v, 300.0)) for v in eq.volumes) >= 3
    assert sp.latex(eq.lhs["rco"]) in eq.latex_aligned("rco", 300.0).split("&")[0]


@pytest.mark.parametrize("layout", [PIGGYBACK, "twintube"])
def test_latex_documents_have_no_overfull_line(tmp_path, layout):
    """Done when: the piggyback layout's LaTeX document (and the plain equations' article) compile with no overfull
    \\hbox. Skipped where no pdflatex is installed."""
    engine = shutil.which("pdflatex")
    if engine is None:
        pytest.skip("no LaTeX engine installed (pdflatex): the documents are written, not compiled")
    doc = tmp_path / "eq.tex"
    assert main(["equations", "--layout", layout, "--format", "latex", "--document", str(doc)]) == 0
    model = build_model(load_config().with_overrides(layout=layout))
    (tmp_path / "plain.tex").write_text(model.network.equations().to_latex_document())
    for name in ("eq", "plain"):
        run = subprocess.run([engine, "-interaction=nonstopmode", "-halt-on-error", f"{name}.tex"], cwd=tmp_path,
                             capture_output=True, text=True, timeout=120)
        assert run.returncode == 0, run.stdout[-2000:]
        log = (tmp_path / f"{name}.log").read_text(errors="replace")
        assert "Overfull \\hbox" not in log, [ln for ln in log.splitlines() if "Overfull" in ln][:5]


def test_a_missing_gas_force_area_is_named_when_the_gas_force_is_included(tmp_path):
    f = _edit(tmp_path, 'gas_force_area = "A_r"\n', "")
    build_model(load_config().with_overrides(layout=f))  # the default: the force table is hydraulic force only
    with pytest.raises(ConfigError, match=r"force\.includes_gas_force = true: .*power\.gas_force_area .* is not given"):
        build_model(load_config().with_overrides(layout=f, **{"force.includes_gas_force": True}))


def test_paraview_draws_the_reservoir_on_its_axis(pb_model):
    pytest.importorskip("trimesh")
    from fvthermal.vtk import layout_meshes

    R = pb_model.geometry
    meshes = layout_meshes(R)
    X, Y = R.axes["reservoir"]
    for name in ("rs1", "rs2", "rsb", "rst", "fp", "gas", "reso"):
        np.testing.assert_allclose(meshes[name].bounds.mean(axis=0)[:2], (X, Y), atol=1e-9)
    for name in ("pt1", "cco", "cap"):
        np.testing.assert_allclose(meshes[name].bounds.mean(axis=0)[:2], (0.0, 0.0), atol=1e-9)
    # the reservoir's wall clears the body's: the axes are farther apart than the outer radii
    gap = meshes["rs1"].bounds[0][0] - meshes["pt2"].bounds[1][0]
    assert gap == pytest.approx(R.ns["reservoir"]["clearance_m"], abs=1e-3)


def test_oil_expansion_pushes_the_reservoirs_floating_piston_into_the_gas():
    """With oil thermal expansion (the recommended preset) the expanded oil volume leaves the gas: V_gas(x, T) =
    V_gas(x) - dV_th, dV_th = sum_i V_i(x) (rho_0 / rho(T) - 1) over the three oil spaces on both axes."""
    model = build_model(load_config().with_overrides(layout="piggyback", physics="recommended"))
    c, sig = model.compiler, model.compiler.signal
    assert c.expansion["reservoir"] == "reso" and c.expansion["moves"] == "floating_piston"
    t = np.linspace(0.0, 3.0, 31)
    T = np.full(len(model.volume_names), 293.15)
    for i in sig.idx_ch:
        T[i] = 353.15
    s = sig(t, T)
    x = model.excitation.x(t)
    f = model.geometry.fluids
    rho0, rho = float(c.oil.density(c.T_ini, check=False)), float(c.oil.density(353.15, check=False))
    dV = sum(f[n].volume(x) for n in ("rco", "cco", "reso")) * (rho0 / rho - 1.0)
    np.testing.assert_allclose(s[:, sig.off_gas], f["gas"].volume(x) - dV, rtol=1e-9)
    res = run_model(model, "implicit", dt=0.02, duration=6.0)
    assert abs(res.solution.ledger.residual) < 1e-9
