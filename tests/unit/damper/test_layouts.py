"""Issue 10: layouts from files. The monotube conserves energy and oil volume and its gas follows the floating
piston exactly; a layout that exists only as a file runs with no Python written for it; invalid layouts are refused,
one by one, with the component named."""

import re
from importlib import resources

import numpy as np
import pytest

from fvthermal.cli import main
from fvthermal.damper.config import load_config
from fvthermal.damper.layouts import builtin_layouts
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.errors import ConfigError


def _text(name):
    return resources.files("fvthermal").joinpath(f"data/layouts/{name}.toml").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def mono_cfg():
    return load_config().with_overrides(layout="monotube", **{"gas.fill_pressure_Pa": 2.5e6, "test.duration_s": 300.0,
                                                               "solver.output_interval_s": 30.0})


def test_builtin_layouts_are_listed():
    assert {"twintube", "monotube"} <= set(builtin_layouts())


def test_monotube_conserves_energy_and_oil_volume(mono_cfg):
    model = build_model(mono_cfg)
    assert "reco" not in model.volume_names and "fp" in model.volume_names
    res = run_model(model, "implicit", dt=0.01, duration=20.0)
    assert abs(res.solution.ledger.residual) < 1e-9
    f = model.geometry.fluids
    x = np.linspace(*model.geometry.stroke, 7)
    oil = f["rco"].volume(x) + f["cco"].volume(x)
    rod_in = model.geometry.ns["A_r"] * x  # the rod leaving in rebound gives the gas its volume
    np.testing.assert_allclose(oil, oil[0], rtol=1e-12)
    np.testing.assert_allclose(f["gas"].volume(x) - f["gas"].volume(0.0), rod_in, rtol=1e-12, atol=1e-15)


def test_monotube_gas_volume_follows_the_floating_piston(mono_cfg):
    model = build_model(mono_cfg)
    sig = model.compiler.signal
    t = np.linspace(0.0, 15.0, 301)
    s = sig(t, np.full(len(model.volume_names), 300.0))
    fp = model.geometry.parts["floating_piston"]
    x = model.excitation.x(t)
    z_fp = fp.frame[0] + fp.frame[1] * x  # the piston's lower face
    A_p = model.geometry.ns["A_p"]
    np.testing.assert_allclose(s[:, sig.off_gas], A_p * (z_fp - model.geometry.ns["cap_t"]), rtol=1e-12)
    np.testing.assert_allclose(s[:, sig.off_gas + 1], model.geometry.ns["A_r"] * model.excitation.v(t), rtol=1e-12, atol=1e-18)


def test_monotube_equations_print_and_the_cli_runs_it(tmp_path, capsys):
    assert main(["equations", "--layout", "monotube", "--format", "markdown"]) == 0
    out = capsys.readouterr().out
    assert "cco" in out and "fp" in out
    assert main(["run", "--layout", "monotube", "--duration", "300", "--quiet", "--out", str(tmp_path / "r"), "--json"]) == 0
    assert '"T_top"' in capsys.readouterr().out


def test_a_layout_that_exists_only_as_a_file_runs(tmp_path):
    """The twin-tube without a base valve (the bump chamber reaches the base; the stream passes through ports)."""
    text = _text("twintube").replace('name = "twintube"', 'name = "twintube_no_bv"', 1)
    blocks = text.split("\n[[")
    keep = [b for b in blocks if not (b.startswith(("part]]", "wets]]", "contact]]")) and "base_valve" in b)]
    text = "\n[[".join(keep).replace('z = ["z_bv_hi", "z_rod0_mid', 'z = ["base_t", "z_rod0_mid')
    f = tmp_path / "nobv.toml"
    f.write_text(text)
    cfg = load_config().with_overrides(layout=str(f), **{"test.duration_s": 300.0})
    model = build_model(cfg)
    assert "bv" not in model.volume_names and len(model.volume_names) == 16
    res = run_model(model)
    assert abs(res.solution.ledger.residual) < 1e-9


BAD = {
    "a surface that touches nothing": (('adiabatic = ["rod.top", ', 'adiabatic = ['), r"surface 'rod\.top' touches nothing"),
    "a stream into a solid": (('from = "reco"', 'from = "bv"'), r"stream\[1\] 'base_valve'.*joins 'bv' -> 'bco'.*oil spaces"),
    "a zone that leaves its tube": (('z = ["base_t", "z_oil0 - A_r / A_res * x"]', 'z = ["0", "z_oil0 - A_r / A_res * x"]'),
                                    r"fluid 'reco'.*leaves its tube 'reserve_tube'"),
    "parts that overlap in space": (('r_out = "pt_d_in / 2"\nmaterial = "base_valve.material"',
                                     'r_out = "pt_d_out / 2"\nmaterial = "base_valve.material"'),
                                    r"parts 'pressure_tube' \(pt\) and 'base_valve' \(bv\) overlap in space"),
    "a wets rule on a missing part": (('surface = "piston.top"', 'surface = "seal.top"'), r"surface 'seal\.top': no part 'seal'"),
    "an unknown method": (('method = "tube_ext"', 'method = "fan"'), r"method 'fan', allowed: internal"),
    "a stream breaking continuity": (('rate = "A_r"', 'rate = "2 * A_r"'), r"continuity"),
    "a bound not affine in x": (('"z_rod0_mid + x", "z_g1_lo"', '"z_rod0_mid + x**2", "z_g1_lo"'), r"not affine in x"),
    "an unknown name": (('area = "A_ann"\nwithin', 'area = "A_annulus"\nwithin'), r"unknown name 'A_annulus'"),
    "a probe on a missing part": (None, r"probe\[0\]\.part = 'seal'"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_invalid_layouts_are_refused_with_the_component_named(tmp_path, case):
    edit, pattern = BAD[case]
    text = _text("twintube")
    if edit is not None:
        assert edit[0] in text, case
        text = text.replace(edit[0], edit[1], 1)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=pattern):
        cfg = load_config().with_overrides(layout=str(f))
        if edit is None:
            cfg = cfg.with_overrides(probe=[{"name": "X", "part": "seal", "position_m": 0.1}])
        build_model(cfg)


def test_cli_refuses_a_bad_layout_in_one_line(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text(_text("twintube").replace('method = "tube_ext"', 'method = "fan"', 1))
    assert main(["run", "--layout", str(f), "--quiet", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and re.search(r"method 'fan'", err[0]) and not (tmp_path / "r").exists()


@pytest.mark.parametrize("layout", ["twintube", "monotube"])
def test_equations_document_lists_volumes_paths_rules_and_compiles(tmp_path, layout, capsys):
    import shutil
    import subprocess

    doc = tmp_path / "eq.tex"
    assert main(["equations", "--layout", layout, "--format", "latex", "--document", str(doc)]) == 0
    text = doc.read_text()
    model = build_model(load_config().with_overrides(layout=layout))
    for v in model.volume_names:
        assert "% " + v in text  # each volume's equation
    for p in model.network.paths:
        assert p.replace("_", r"\_") in text  # each path's row
    assert "overlap([" in text and "(constant)" in text and r"\frac{Nu\,k}{D_h}" in text
    engine = shutil.which("pdflatex")
    if engine is None:
        pytest.skip("no LaTeX engine installed: the document is written, not compiled")
    run = subprocess.run([engine, "-interaction=nonstopmode", "-halt-on-error", doc.name], cwd=tmp_path,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout[-2000:]
    assert (tmp_path / "eq.pdf").stat().st_size > 1000


def test_equations_document_states_the_oil_film_and_the_guide_return_conductance(tmp_path):
    """The rig's physics (oil film on the gas zone's walls, oil returning past the guide) is written out: the film's
    h formula among the methods and the return path's G = rho c_p Q with the compiler's value."""
    import shutil
    import subprocess

    from fvthermal.damper.report import guide_return_G, latex_document

    base = build_model(load_config())
    assert guide_return_G(base) == 0.0 and "guide\\_return" not in latex_document(base)
    model = build_model(load_config().with_overrides(**{"oil.guide_return_ml_s": 3.0, "heat_transfer.gas_gap": "oil_film"}))
    text = latex_document(model)
    G = guide_return_G(model)
    oil = model.compiler.oil
    T = model.compiler.RETURN_T_REF
    assert G == pytest.approx(oil.density(T, check=False) * oil.specific_heat(T, check=False) * 3e-6, rel=1e-12)
    ret = [p for p in model.network.paths if p.endswith(".return")]
    assert len(ret) == 1
    row = next(line for line in text.splitlines() if line.startswith(r"\texttt{" + ret[0].replace("_", r"\_")))
    assert f"G = rho c\\_p Q = {G:.4g} W/K" in row
    assert r"\delta = \left(\frac{3 \nu^2 Re_f}{4 g}\right)^{1/3}" in text and r"G = \rho\,c_p\,Q" in text
    engine = shutil.which("pdflatex")
    if engine is None:
        pytest.skip("no LaTeX engine installed: the document is written, not compiled")
    (tmp_path / "eq.tex").write_text(text)
    run = subprocess.run([engine, "-interaction=nonstopmode", "-halt-on-error", "eq.tex"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout[-2000:]


def test_clamps_and_probes_by_part_name_in_any_layout(mono_cfg):
    """A clamp on the monotube's pressure tube (its body) and a probe on its floating piston."""
    clamp = {"name": "body", "target": "pressure_tube", "position_m": 0.2, "contact_length_m": 0.03,
             "fixture": {"length_m": 0.1, "area_m2": 1e-3, "conductivity_W_mK": 45.0}}
    cfg = mono_cfg.with_overrides(clamp=[clamp], probe=[{"name": "T_fp", "part": "floating_piston", "position_m": 0.005}])
    model = build_model(cfg)
    assert {n for n in model.network.paths if n.startswith("clamp.body:")} and model.probe_volume(model.probes[0]) == "fp"
    res = run_model(model)
    assert res.summary()["energy"]["clamps_J"]["clamp.body"] > 0 and abs(res.solution.ledger.residual) < 1e-9


def test_a_volume_with_no_path_is_refused(tmp_path):
    text = _text("twintube")
    text = text.replace('[[contact]]\na = "band.outer"\nb = "pressure_tube.inner"\n', "")
    text = text.replace('[[contact]]\na = "piston.outer"\nb = "band.inner"\n', "")
    text = text.replace('adiabatic = ["rod.top",', 'adiabatic = ["band.outer", "band.inner", "piston.outer", "rod.top",')
    f = tmp_path / "lonely.toml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=r"volume 'ptfe' has no heat path"):
        build_model(load_config().with_overrides(layout=str(f)))
