"""Every bad input is refused before computing, with a message naming the key, the value and the limit (issue 3).

User files are read on top of the reference damper (``load_config(path)``);
dicts go through ``from_tree``. The CLI turns each refusal into exit status 2
and one line ``fvthermal: error: ...``, never a traceback.
"""

import copy
import re
import subprocess
import sys
import tomllib

import pytest

import fvthermal.damper.run as run_mod
from fvthermal import cli
from fvthermal.damper.config import from_tree, load_config, reference_config_text
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.errors import ConfigError

SEG = '[[test.segment]]\nduration_s = {d}\namplitudes_m = [{a}]\nfrequencies_Hz = [{f}]\n'

# name -> (TOML text on top of the reference, [patterns the message must contain: key, value, limit])
BAD = {
    "unknown top-level key": ('colour = "red"\n', [r"unknown key 'colour'", r"allowed here: .*geometry"]),
    "unknown nested key": ('[geometry.rod]\ncolour = "red"\n', [r"unknown key 'geometry\.rod\.colour'", r"allowed here: d_m"]),
    "negative dimension": ("[geometry.rod]\nd_m = -0.01\n", [r"geometry\.rod\.d_m", r"-0\.01", r"\(0, 0\.2\]"]),
    "zero dimension": ("[geometry.pressure_tube]\nlength_m = 0.0\n", [r"geometry\.pressure_tube\.length_m", r"= 0\.0", r"\(0, 3\]"]),
    "rod wider than the bore": ("[geometry.rod]\nd_m = 0.04\n", [r"geometry\.rod.d", r"0\.04", r"pressure tube bore.*0\.032"]),
    "pressure tube wider than the reserve bore": ("[geometry.pressure_tube]\nd_out_m = 0.047\n",
                                                  [r"pt_d_out|pressure_tube\.d_out", r"0\.047", r"reserve tube bore.*0\.046"]),
    "stroke into the guide": ("[geometry]\nstroke_m = 0.4\n", [r"geometry\.stroke", r"0\.4", r"rod guide", r"stroke < 0\.376"]),
    "stroke into the base valve": ("[geometry]\nstroke_m = 0.3\n", [r"geometry\.stroke", r"0\.3", r"base valve", r"stroke < 0\.196"]),
    "wave offset into the guide": ("[test]\noffset_m = 0.07\n", [r"test\.segment", r"x reaches \[0\.03\d*, 0\.10[5-8]\d*\] m",  # 0.07 + 0.035..0.0385
                                                     r"stroke \[-0\.09, 0\.09\]"]),
    "oil level leaves no gas": ("[geometry]\nreserve_oil_level_mid_m = 0.33\n",
                                [r"geometry\.reserve_oil_level_mid", r"0\.33", r"no gas", r"length -0\.0488[0-9]* m", r"allowed: > 0"]),
    "force table not monotonic": ("[force]\nrebound_N = [0, 300, 700, 600, 1300, 1500, 2100, 2600]\n",
                                  [r"force\.rebound_N", r"not monotonic", r"700 N at 0\.13 m/s, then 600 N at 0\.26", r"non-decreasing"]),
    "ambient below absolute zero": ("[test]\nambient_K = -5\n", [r"test\.ambient_K", r"-5", r"\[150, 500\]"]),
    "initial below absolute zero": ("[test]\ninitial_K = -1\n", [r"test\.initial_K", r"-1", r"\[150, 500\]"]),
    "amplitude beyond the stroke": ("[test]\n" + SEG.format(d=10.0, a=0.2, f=1.0),
                                    [r"test\.segment", r"\[-0\.2, 0\.2\]", r"stroke \[-0\.09, 0\.09\]"]),
    "frequency x duration not whole": ("[test]\n" + SEG.format(d=10.0, a=0.02, f=1.05),
                                       [r"test.segment", r"1\.05 Hz x duration 10\.0 s = 10\.5 cycles", r"whole number"]),
    "unknown solver name": ('[solver]\nname = "rk4"\n', [r"solver\.name", r"'rk4'", r"allowed: 'periodic'"]),
}


def _write(tmp_path, text, name="bad.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _refusal(path):
    """The ConfigError of loading and building ``path`` (no run)."""
    with pytest.raises(ConfigError) as exc:
        build_model(load_config(path))
    return str(exc.value)


@pytest.mark.parametrize("case", list(BAD))
def test_bad_file_is_refused_with_key_value_and_limit(tmp_path, case):
    text, patterns = BAD[case]
    msg = _refusal(_write(tmp_path, text))
    for pat in patterns:
        assert re.search(pat, msg), f"{case}: {pat!r} not in {msg!r}"
    assert "\n" not in msg


GEOMETRY_KEYS = {
    "rod wider than the bore": "geometry.rod.d_m",
    "pressure tube wider than the reserve bore": "geometry.pressure_tube.d_out_m",
    "stroke into the guide": "geometry.stroke_m",
    "stroke into the base valve": "geometry.stroke_m",
    "oil level leaves no gas": "geometry.reserve_oil_level_mid_m",
}


@pytest.mark.parametrize("case", list(GEOMETRY_KEYS))
def test_geometry_relation_messages_name_the_toml_key(tmp_path, case):
    msg = _refusal(_write(tmp_path, BAD[case][0]))
    assert GEOMETRY_KEYS[case] in msg


def test_missing_required_value_is_refused(tmp_path):
    ref = tomllib.loads(reference_config_text())
    tree = copy.deepcopy(ref)  # a dimension left out comes from the layout's defaults (docs/model.md §11)
    tree["geometry"] = {"rod": {"length_m": 0.41}}
    cfg = from_tree(tree)
    assert cfg.get("geometry.rod.length_m") == 0.41 and cfg.get("geometry.rod.d_m") == 0.022
    tree = copy.deepcopy(ref)
    del tree["test"]["duration_s"]
    with pytest.raises(ConfigError, match=r"missing required value test\.duration_s"):
        from_tree(tree)
    tree = copy.deepcopy(ref)
    del tree["test"]["segment"][1]["frequencies_Hz"]
    with pytest.raises(ConfigError, match=r"missing required value test\.segment\[1\]\.frequencies_Hz"):
        from_tree(tree)
    # a file read on its own (not on top of the reference)
    text = reference_config_text().replace("duration_s = 6000.0", "")
    with pytest.raises(ConfigError, match=r"missing required value test\.duration_s"):
        load_config(_write(tmp_path, text), on_reference=False)


def test_unknown_keys_are_refused_in_dicts_too():
    ref = tomllib.loads(reference_config_text())
    with pytest.raises(ConfigError, match=r"unknown key 'colour'; allowed here: clamp, "):
        from_tree({**ref, "colour": "red"})
    tree = copy.deepcopy(ref)
    tree["heat_transfer"]["internal_c"] = 0.02
    with pytest.raises(ConfigError, match=r"unknown key 'heat_transfer\.internal_c' \(did you mean 'internal_C'\?\); allowed here: .*internal_C"):
        from_tree(tree)
    tree = copy.deepcopy(ref)
    tree["test"]["segment"][0]["phase"] = 0.0
    with pytest.raises(ConfigError, match=r"test\.segment\[0\]\.phase'; allowed here: amplitudes_m, duration_s, frequencies_Hz"):
        from_tree(tree)


def test_wrong_types_are_refused(ref_cfg):
    with pytest.raises(ConfigError, match=r"geometry\.rod\.d_m = 'thin': must be a number"):
        ref_cfg.with_overrides(**{"geometry.rod.d_m": "thin"})
    with pytest.raises(ConfigError, match=r"heat_transfer\.radiation = 1: must be true/false"):
        ref_cfg.with_overrides(**{"heat_transfer.radiation": 1})
    with pytest.raises(ConfigError, match=r"geometry\.stroke_m = nan: must be finite"):
        ref_cfg.with_overrides(**{"geometry.stroke_m": float("nan")})


def test_a_missing_or_broken_file_is_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"does not exist"):
        load_config(tmp_path / "nope.toml")
    with pytest.raises(ConfigError, match=r"not valid TOML"):
        load_config(_write(tmp_path, "[geometry\nstroke_m = 1\n"))


def test_unknown_solver_name_is_refused_by_run_model(ref_model):
    with pytest.raises(ConfigError, match=r"solver = 'rk4', allowed: periodic, periodic-steady, windowed, explicit, implicit, bdf"):
        run_model(ref_model, "rk4")
    with pytest.raises(ConfigError, match=r"duration = -1\.0 s, allowed: > 0"):
        run_model(ref_model, "periodic", duration=-1.0)
    with pytest.raises(ConfigError, match=r"dt = 0\.0 s, allowed: > 0"):
        run_model(ref_model, "explicit", dt=0.0, duration=1.0)


# ---------------------------------------------------------------- the CLI
@pytest.fixture
def no_compute(monkeypatch):
    def refuse(*a, **k):
        raise AssertionError("the run was started although the input is bad")

    monkeypatch.setattr(run_mod, "run_model", refuse)


@pytest.mark.parametrize("case", list(BAD))
def test_cli_refuses_bad_input_with_status_2_and_one_line(tmp_path, capsys, no_compute, case):
    text, patterns = BAD[case]
    out = tmp_path / "out"
    rc = cli.main(["run", str(_write(tmp_path, text)), "--out", str(out), "--quiet"])
    cap = capsys.readouterr()
    assert rc == 2
    lines = cap.err.strip("\n").split("\n")
    assert len(lines) == 1, cap.err
    assert lines[0].startswith("fvthermal: error: ")
    assert "Traceback" not in cap.err
    assert re.search(patterns[0], lines[0])
    assert cap.out == ""
    assert not out.exists()


def test_cli_subprocess_exits_2_without_traceback(tmp_path):
    bad = _write(tmp_path, BAD["negative dimension"][0])
    proc = subprocess.run([sys.executable, "-m", "fvthermal.cli", "run", str(bad)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip("\n").split("\n")
    assert len(lines) == 1 and lines[0].startswith("fvthermal: error: geometry.rod.d_m = -0.01")
    assert not (tmp_path / "fvthermal-results").exists()  # nothing written
