"""The schema owns every check: a misspelt key in any section is refused at load, the key meant suggested;
``DamperConfig.get`` refuses a key the schema cannot hold; defaults shown where they come from (the preset)."""

import pytest

from fvthermal.damper import config as C
from fvthermal.damper.config import PRESET, SCHEMA, load_config, physics_preset, preset_default
from fvthermal.errors import ConfigError

CLAMP = ('[[clamp]]\nname = "top"\ntarget = "rod"\nposition_m = 0.39\ncontact_length_m = 0.02\n'
         'fixture = {length_m = 0.1, area_m2 = 1e-3, conductivity_W_mK = 45.0}\n')

#: (section, file text with one misspelt key, the key as written, the key meant)
TYPOS = [
    ("oil", "[oil]\nnu40_cst = 15.0\n", "oil.nu40_cst", "nu40_cSt"),
    ("gas", "[gas]\nfill_presure_Pa = 6e5\n", "gas.fill_presure_Pa", "fill_pressure_Pa"),
    ("force", "[force]\nfade_ww = 0.3\n", "force.fade_ww", "fade_w"),
    ("dissipation", "[dissipation]\nkinetic_k = 1.0\n", "dissipation.kinetic_k", "kinetic_K"),
    ("heat_transfer", "[heat_transfer]\nexternl_C = 8.9\n", "heat_transfer.externl_C", "external_C"),
    ("test", "[test]\nambient_k = 293.15\n", "test.ambient_k", "ambient_K"),
    ("solver", "[solver]\nsamples_per_priod = 1024\n", "solver.samples_per_priod", "samples_per_period"),
    ("probes", "[probes]\nmod = 'volume'\n", "probes.mod", "mode"),
    ("heat_transfer.scale", "[heat_transfer.scale]\ninternl = 2.0\n", "heat_transfer.scale.internl", "internal"),
    ("force.tables", "[force]\ntables = [{temperatur_K = 350.0, rebound_N = [0.0, 1.0], compression_N = [0.0, 1.0]}]\n",
     "force.tables[0].temperatur_K", "temperature_K"),
    ("materials", "[materials.alu]\nrho_kg_m = 2700.0\ncp_J_kgK = 900.0\nk_W_mK = 200.0\n", "materials.alu.rho_kg_m",
     "rho_kg_m3"),
    ("clamp", CLAMP.replace("position_m", "positon_m"), "positon_m", "position_m"),
    ("geometry", "[geometry.rod]\nlenght_m = 0.4\n", "geometry.rod.lenght_m", "length_m"),
    ("probe", "[[probe]]\nname = 'x'\npart = 'rod'\npositon_m = 0.1\n", "probe[0].positon_m", "position_m"),
    ("limits", "[limits.seal]\npart = 'rod_guide'\nmax_k = 393.15\nsource = 'sheet'\n", "limits.seal.max_k", "max_K"),
    ("top level", "titel = 'x'\n", "titel", "title"),
]


@pytest.mark.parametrize("section,text,written,meant", TYPOS, ids=[t[0] for t in TYPOS])
def test_a_misspelt_key_is_refused_at_load_with_the_key_meant(tmp_path, section, text, written, meant):
    f = tmp_path / "c.toml"
    f.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_config(f)
    msg = str(exc.value)
    assert written in msg and f"did you mean {meant!r}" in msg, msg
    assert "\n" not in msg


def test_the_right_spellings_load(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[heat_transfer.scale]\ninternal = 2.0\n[force]\ntables = [{temperature_K = 350.0, rebound_N = "
                 "[0.0, 1.0], compression_N = [0.0, 1.0]}]\n[materials.alu]\nrho_kg_m3 = 2700.0\ncp_J_kgK = 900.0\n"
                 "k_W_mK = 200.0\n" + CLAMP)
    cfg = load_config(f)
    assert cfg.get("heat_transfer.scale")["internal"] == 2.0 and cfg.get("materials.alu.k_W_mK") == 200.0


@pytest.mark.parametrize("text,match", [
    ("[heat_transfer.scale]\ninternal = 200.0\n", r"heat_transfer\.scale\.internal = 200\.0: outside the allowed range \[0, 100\]"),
    ("[materials.alu]\nrho_kg_m3 = 2700.0\n", r"missing required value materials\.alu\.cp_J_kgK"),
    ("[[test.segment]]\nduration_s = 1.0\namplitudes_m = [0.01]\nfrequencies_Hz = [1e9]\n",
     r"test\.segment\[0\]\.frequencies_Hz\[0\] = 1000000000\.0 Hz: outside the allowed range \(0, 1000\] Hz"),
    (CLAMP.replace('fixture = {', 'machine = {kind = "mas"}\nfixture = {'), r"clamp 'top': machine kind = 'mas' \(did you mean 'mass'\?\)"),
])
def test_values_of_the_open_tables_are_checked_at_load(tmp_path, text, match):
    f = tmp_path / "c.toml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_config(f)


def test_get_refuses_a_key_the_schema_cannot_hold():
    cfg = load_config()
    with pytest.raises(KeyError, match=r"heat_transfer\.externl_C.*did you mean 'external_C'"):
        cfg.get("heat_transfer.externl_C", 1.0)
    with pytest.raises(KeyError, match=r"'soLver'.*did you mean 'solver'"):
        cfg.get("soLver.name")
    # keys of the open sections are the configuration's own: absent means the default
    assert cfg.get("materials.unobtainium", "none") == "none"
    assert cfg.get("heat_transfer.scale.free", 1.0) == 1.0
    assert cfg.get("gas.R_J_kgK", 296.8) == 296.8  # a schema key whose default is computed


def _leaves(schema, prefix=""):
    for k, spec in schema.items():
        if isinstance(spec, dict):
            yield from _leaves(spec, f"{prefix}{k}.")
        elif isinstance(spec, tuple):
            yield f"{prefix}{k}", spec


def _in(tree, dotted):
    for p in dotted.split("."):
        if not isinstance(tree, dict) or p not in tree:
            return False
        tree = tree[p]
    return True


def test_defaults_live_where_they_apply():
    presets = [physics_preset("paper"), physics_preset("recommended")]
    marked = []
    for key, spec in _leaves(SCHEMA):
        both = all(_in(p, key) for p in presets)
        if spec[1] is PRESET:
            marked.append(key)
            assert both, f"{key}: marked as the preset's but not set by both presets"
        else:
            assert not both, f"{key}: both presets set it, so its schema default {spec[1]!r} never applies"
    assert len(marked) == 9  # issue 19: the nine dead schema defaults
    cfg = load_config()
    assert cfg.get("heat_transfer.external_C") == preset_default("heat_transfer.external_C", "paper") == 8.942
    rec = cfg.with_overrides(physics="recommended")
    assert rec.get("heat_transfer.external_C") == preset_default("heat_transfer.external_C", "recommended")
    assert "external_C" in C.SCHEMA["heat_transfer"] and repr(PRESET) == "<from the physics preset>"


def test_the_scale_groups_are_one_function():
    assert C.scale_groups() == ("internal", "disc", "external", "free", "gas_gap")
