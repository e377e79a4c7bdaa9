"""The bad-input catalogue: configuration files, CSV files and command-line options a user can get wrong.

Each case asserts: exit status 2, nothing on stdout, exactly one line on stderr that names the key (or option),
the value and what is allowed, no traceback, and nothing written (no result folder, no file). Most cases call
``fvthermal.cli.main`` in-process (fast); a few go through a subprocess, as a user's shell would.
(Layout-file cases come with the layouts redesign.)
"""

import subprocess
import sys
from dataclasses import dataclass, field

import pytest

from fvthermal import cli

ROD_CLAMP = """
[[clamp]]
name = "rod_top"
target = "rod"
position_m = {pos}
contact_length_m = 0.025
contact_conductance_W_m2K = 3000.0
fixture = {{length_m = {length}, area_m2 = 1e-3, conductivity_W_mK = 45.0}}
machine = {machine}
"""


def clamp(pos=0.3875, length=0.1, machine='{kind = "boundary"}', name="rod_top"):
    return ROD_CLAMP.format(pos=pos, length=length, machine=machine).replace('"rod_top"', f'"{name}"')


def seg(extra=""):
    return f"[[test.segment]]\nduration_s = 60.0\namplitudes_m = [0.01]\nfrequencies_Hz = [2.0]\n{extra}"


@dataclass
class Case:
    id: str
    argv: list  # "{cfg}" and "{csv}" stand for the files below, "{tmp}" for the test's folder
    expect: list  # substrings of the one error line: the key/option, the value, what is allowed
    config: str | None = None
    csv: str | None = None
    pre: dict = field(default_factory=dict)  # extra files or folders made before (path -> text, or None: a folder)


C = [
    # ------------------------------------------------------------------ configuration (TOML)
    Case("cfg-unknown-top-key", ["run", "{cfg}"], ["unknown key 'colour'", "allowed here", "geometry"], "colour = 1\n"),
    Case("cfg-unknown-nested-key", ["run", "{cfg}"], ["unknown key 'geometry.rod.diameter_m'", "allowed here", "d_m"],
         "[geometry.rod]\ndiameter_m = 0.02\n"),
    Case("cfg-negative-dimension", ["run", "{cfg}"], ["geometry.rod.d_m", "-0.01", "allowed range (0, 0.2]"],
         "[geometry.rod]\nd_m = -0.01\n"),
    Case("cfg-dimension-too-large", ["run", "{cfg}"], ["geometry.rod.d_m", "0.5", "(0, 0.2]"], "[geometry.rod]\nd_m = 0.5\n"),
    Case("cfg-dimension-not-a-number", ["run", "{cfg}"], ["geometry.rod.d_m", "'thin'", "must be a number"],
         '[geometry.rod]\nd_m = "thin"\n'),
    Case("cfg-viscosity-low", ["run", "{cfg}"], ["oil.nu40_cSt", "0.1", "[0.5, 1000]"], "[oil]\nnu40_cSt = 0.1\n"),
    Case("cfg-ambient-cold", ["run", "{cfg}"], ["test.ambient_K", "100", "[150, 500]"], "[test]\nambient_K = 100\n"),
    Case("cfg-initial-hot", ["run", "{cfg}"], ["test.initial_K", "900", "[150, 500]"], "[test]\ninitial_K = 900\n"),
    Case("cfg-duration-negative", ["run", "{cfg}"], ["test.duration_s", "-5", "[0, 10000000.0]"], "[test]\nduration_s = -5\n"),
    Case("cfg-solver-name", ["run", "{cfg}"], ["solver.name", "'euler'", "allowed", "'periodic'"], '[solver]\nname = "euler"\n'),
    Case("cfg-samples-float", ["run", "{cfg}"], ["solver.samples_per_period", "64.5", "must be an integer"],
         "[solver]\nsamples_per_period = 64.5\n"),
    Case("cfg-samples-few", ["run", "{cfg}"], ["solver.samples_per_period", "4", "[8, 10000000]"],
         "[solver]\nsamples_per_period = 4\n"),
    Case("cfg-gas-species", ["run", "{cfg}"], ["gas.species", "'He'", "'N2', 'air'"], '[gas]\nspecies = "He"\n'),
    Case("cfg-gas-gap", ["run", "{cfg}"], ["heat_transfer.gas_gap", "'vacuum'", "'conduction', 'raithby_hollands'"],
         '[heat_transfer]\ngas_gap = "vacuum"\n'),
    Case("cfg-emissivity", ["run", "{cfg}"], ["heat_transfer.emissivity_rod", "1.5", "[0, 1]"],
         "[heat_transfer]\nemissivity_rod = 1.5\n"),
    Case("cfg-radiation-type", ["run", "{cfg}"], ["heat_transfer.radiation", "'yes'", "true/false"],
         '[heat_transfer]\nradiation = "yes"\n'),
    Case("cfg-probe-mode", ["run", "{cfg}"], ["probes.mode", "'nearest'", "'interpolated', 'volume'"],
         '[probes]\nmode = "nearest"\n'),
    Case("cfg-subdivision-zero", ["run", "{cfg}"], ["subdivision.rod", "0", ">= 1"], "[subdivision]\nrod = 0\n"),
    Case("cfg-probe-part", ["run", "{cfg}"], ["probe[0].part", "'spoiler'", "allowed", "reserve_tube", "rod"],
         '[[probe]]\nname = "T_p"\npart = "spoiler"\nposition_m = 0.01\n'),
    Case("cfg-subdivision-graded", ["run", "{cfg}"], ["subdivision.rod", "ratio = -1", "> 0"],
         "[subdivision]\nrod = {n = 4, ratio = -1}\n"),
    Case("cfg-title-type", ["run", "{cfg}"], ["title", "3", "must be a string"], "title = 3\n"),
    Case("cfg-layout-unknown", ["run", "{cfg}"], ["layout = 'nope'", "twintube"], 'layout = "nope"\n'),
    Case("cfg-probe-missing-position", ["run", "{cfg}"], ["probe[0].position_m", "missing"],
         '[[probe]]\nname = "T_p"\npart = "rod"\n'),
    Case("cfg-probe-unknown-key", ["run", "{cfg}"], ["probe[0].colour", "allowed", "position_m"],
         '[[probe]]\nname = "T_p"\npart = "rod"\nposition_m = 0.1\ncolour = "red"\n'),
    Case("cfg-segment-unknown-key", ["run", "{cfg}"], ["test.segment[0].phase", "allowed", "frequencies_Hz"],
         seg("phase = 0.5\n")),
    Case("cfg-segment-missing", ["run", "{cfg}"], ["test.segment[0].frequencies_Hz", "missing"],
         "[[test.segment]]\nduration_s = 60.0\namplitudes_m = [0.01]\n"),
    Case("cfg-toml-syntax", ["run", "{cfg}"], ["bad.toml", "not valid TOML", "line 1"], "[geometry\n"),
    Case("cfg-file-missing", ["run", "{tmp}/none.toml"], ["configuration file", "none.toml", "does not exist"]),
    Case("cfg-clamp-fixture-length", ["run", "{cfg}"], ["clamp 'rod_top'", "fixture.length_m = -0.1 m", "> 0 m"],
         clamp(length=-0.1)),
    Case("cfg-clamp-outside-rod", ["run", "{cfg}"],
         ["clamp 'rod_top'", "position_m = 5 m", "allowed: 0.0125 <= position_m <= 0.3875 m"], clamp(pos=5.0)),
    Case("cfg-clamp-target", ["run", "{cfg}"], ["target 'seal' is not a part of this damper", "'rod'", "'reserve_tube'"],
         clamp().replace('target = "rod"', 'target = "seal"')),
    Case("cfg-clamp-machine-kind", ["run", "{cfg}"], ["machine", "kind = 'bogus'", "'boundary'", "'mass'"],
         clamp(machine='{kind = "bogus"}')),
    Case("cfg-clamp-machine-capacity", ["run", "{cfg}"], ["machine.heat_capacity_J_K = -1 J/K", "> 0 J/K"],
         clamp(machine='{kind = "mass", heat_capacity_J_K = -1, hA_room_W_K = 1.0}')),
    Case("cfg-clamp-duplicate-name", ["compare-clamps", "{cfg}"], ["clamp name 'rod_top'", "used 2 times", "unique"],
         clamp() + clamp(pos=0.3)),
    Case("cfg-clamp-unknown-key", ["connections", "{cfg}"], ["clamp 'rod_top'", "'grip'", "allowed keys"],
         clamp() + 'grip = "tight"\n'),
    # ------------------------------------------------------------------ measured data (CSV)
    Case("csv-not-a-number", ["run", "--plot", "--measured", "{csv}"], ["bad.csv:2", "T_top = 'hot'", "not a number"],
         csv="time_s,T_top\n0,hot\n"),
    Case("csv-time-not-increasing", ["run", "--plot", "--measured", "{csv}"],
         ["bad.csv:3", "time_s = 30.0", "strictly increasing"], csv="time_s,T_top\n60,25\n30,26\n"),
    Case("csv-negative-time", ["run", "--plot", "--measured", "{csv}"], ["bad.csv:2", "time_s = -1.0", ">= 0 s"],
         csv="time_s,T_top\n-1,25\n"),
    Case("csv-kelvin-negative", ["run", "--plot", "--measured", "{csv}"], ["bad.csv:2", "T_top_K = -3.0 K", "> 0 K"],
         csv="time_s,T_top_K\n0,-3\n"),
    Case("csv-celsius-below-zero-kelvin", ["run", "--plot", "--measured", "{csv}"],
         ["bad.csv:2", "T_low_C = -300.0 °C", "> -273.15 °C"], csv="time_s,T_low_C\n0,-300\n"),
    Case("csv-unknown-probe", ["run", "--plot", "--measured", "{csv}"],
         ["column 'T_tpo'", "not a probe", "T_top, T_int, T_low, T_rod"], csv="time_s,T_tpo\n0,25\n"),
    Case("csv-no-time-column", ["run", "--plot", "--measured", "{csv}"], ["no 'time_s' column", "time_s,<probe>"],
         csv="t,T_top\n0,25\n"),
    Case("csv-empty", ["run", "--plot", "--measured", "{csv}"], ["bad.csv", "empty", "header"], csv="# nothing\n"),
    Case("csv-header-only", ["run", "--plot", "--measured", "{csv}"], ["bad.csv", "no data line", "one line per time"],
         csv="time_s,T_top\n"),
    Case("csv-duplicate-probe", ["run", "--plot", "--measured", "{csv}"], ["'T_top_K' repeats 'T_top'", "one column"],
         csv="time_s,T_top,T_top_K\n0,25,298\n"),
    Case("csv-too-many-values", ["run", "--plot", "--measured", "{csv}"], ["bad.csv:2", "3 values for 2 columns"],
         csv="time_s,T_top\n0,25,26\n"),
    Case("csv-missing", ["run", "--plot", "--measured", "{tmp}/none.csv"], ["measured data file", "none.csv", "does not exist"]),
    Case("csv-without-plot", ["run", "--measured", "{csv}"], ["--measured", "needs --plot"], csv="time_s,T_top\n0,25\n"),
    Case("plot-csv-unknown-probe", ["plot", "{tmp}/result", "--measured", "{csv}"], ["column 'X'", "not a probe"],
         csv="time_s,X\n0,25\n", pre={"result": "RUN"}),
    # ------------------------------------------------------------------ options
    Case("opt-rod-zero", ["run", "--rod", "0"], ["argument --rod", "'0'", ">= 1"]),
    Case("opt-rod-text", ["run", "--rod", "x"], ["argument --rod", "'x'", "whole number >= 1"]),
    Case("opt-dt-negative", ["run", "--dt", "-1"], ["argument --dt", "'-1'", "finite number > 0"]),
    Case("opt-dt-nan", ["run", "--dt", "nan"], ["argument --dt", "'nan'", "finite number > 0"]),
    Case("opt-duration-zero", ["run", "--duration", "0"], ["argument --duration", "'0'", "> 0"]),
    Case("opt-solver", ["run", "--solver", "euler"], ["argument --solver", "'euler'", "periodic"]),
    Case("opt-physics", ["equations", "--physics", "fancy"], ["argument --physics", "'fancy'", "'paper', 'recommended'"]),
    Case("opt-format", ["equations", "--format", "pdf"], ["argument --format", "'pdf'", "'latex', 'markdown', 'json'"]),
    Case("opt-document-needs-latex", ["equations", "--document", "{tmp}/m.tex"], ["--document", "m.tex", "--format latex"]),
    Case("opt-size-huge", ["run", "--rod", "100000000"],
         ["model too large", "100000014 volumes", "TB of memory", "<= 200000 volumes", "--force-size"]),
    Case("opt-size-limit", ["run", "--max-volumes", "10"], ["17 volumes", "<= 10 volumes", "--max-volumes"]),
    Case("opt-error-estimate-explicit", ["run", "--solver", "explicit", "--error-estimate"],
         ["--error-estimate", "--solver explicit", "only with --solver periodic"]),
    Case("opt-clamps-exclusive", ["run", "--clamps", "--no-clamps"], ["--no-clamps", "not allowed with argument --clamps"]),
    Case("opt-compare-no-clamps", ["compare-clamps", "--no-clamps"], ["--no-clamps", "meaningless", "--clamps or neither"]),
    Case("opt-out-exists", ["run", "--out", "{tmp}/old"], ["result folder", "old", "already exists", "--force"],
         pre={"old": None, "old/COMPLETE": '{"files": []}'}),
    Case("opt-refine-not-increasing", ["refine", "--rod", "6,3,12"], ["--rod 6,3,12", "is not increasing"]),
    Case("opt-refine-counts-text", ["refine", "--rod", "3,x"], ["--rod '3,x'", "comma-separated whole numbers"]),
    Case("opt-refine-unequal-levels", ["refine", "--rod", "3,6", "--tube", "3,6,12"],
         ["--rod has 2 levels", "the other sequence 3", "equal lengths"]),
    Case("opt-refine-no-sequence", ["refine"], ["--rod and/or --tube", "e.g. --rod 3,6,12,24"]),
    Case("opt-refine-tolerance", ["refine", "--rod", "3,6,12", "--tolerance", "-1"], ["argument --tolerance", "'-1'", "> 0"]),
    Case("opt-refine-jobs", ["refine", "--rod", "3,6,12", "--jobs", "0"], ["argument --jobs", "'0'", ">= 1"]),
    Case("opt-refine-out-exists", ["refine", "--rod", "3,6,12", "--out", "{tmp}/old"], ["output folder", "old", "--force"],
         pre={"old": None, "old/COMPLETE": "ok\n"}),
    Case("opt-equations-size", ["equations", "--rod", "1000000"],
         ["model too large", "1000014 volumes", "GB of memory", "to build and write the equations", "<= 200000"]),
    Case("opt-connections-size", ["connections", "--rod", "100000000", "--max-volumes", "300000000"],
         ["model too large for this machine", "100000014 volumes", "GB available now", "--force-size"]),
    Case("opt-refine-size", ["refine", "--rod", "3,6,1000000"], ["model too large", "1000014 volumes", "<= 200000"]),
    Case("opt-plot-no-folder", ["plot", "{tmp}/nothing"], ["RESULT_DIR", "nothing", "is not a folder"]),
    Case("opt-plot-not-a-result", ["plot", "{tmp}/empty"], ["empty", "not a complete fvthermal result", "COMPLETE"],
         pre={"empty": None}),
    Case("opt-unknown-command", ["simulate"], ["argument COMMAND", "invalid choice: 'simulate'", "'run'"]),
    Case("opt-unknown-option", ["run", "--colour"], ["unrecognized arguments", "--colour"]),
    Case("opt-layout-unknown", ["connections", "--layout", "nope"], ["layout = 'nope'", "twintube"]),
]

SUBPROCESS = {"cfg-negative-dimension", "csv-kelvin-negative", "opt-size-huge", "opt-unknown-command"}


def _setup(case, tmp_path, capsys):
    for rel, text in case.pre.items():
        p = tmp_path / rel
        if text == "RUN":  # a real result folder
            assert cli.main(["run", "--duration", "60", "--quiet", "--out", str(p)]) == 0
            capsys.readouterr()
        elif text is None:
            p.mkdir(parents=True, exist_ok=True)
        else:
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(text)
    cfg = tmp_path / "bad.toml"
    csv = tmp_path / "bad.csv"
    if case.config is not None:
        cfg.write_text(case.config)
    if case.csv is not None:
        csv.write_text(case.csv)
    return [a.replace("{cfg}", str(cfg)).replace("{csv}", str(csv)).replace("{tmp}", str(tmp_path)) for a in case.argv]


def _snapshot(tmp_path):
    return sorted((str(p.relative_to(tmp_path)), p.stat().st_mtime_ns if p.is_file() else None)
                  for p in tmp_path.rglob("*"))


def test_the_catalogue_is_large_enough():
    assert len(C) >= 40 and len({c.id for c in C}) == len(C)


@pytest.mark.parametrize("case", C, ids=[c.id for c in C])
def test_bad_input(case, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # a default result folder would appear here
    argv = _setup(case, tmp_path, capsys)
    before = _snapshot(tmp_path)
    if case.id in SUBPROCESS:
        r = subprocess.run([sys.executable, "-m", "fvthermal.cli", *argv], capture_output=True, text=True, cwd=tmp_path)
        rc, out, err = r.returncode, r.stdout, r.stderr
    else:
        rc = cli.main(argv)
        cap = capsys.readouterr()
        out, err = cap.out, cap.err
    assert rc == 2, (out, err)
    assert out == ""
    assert "Traceback" not in err
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1, err
    line = lines[0]
    assert "error:" in line
    for piece in case.expect:
        assert piece in line, f"{piece!r} not in {line!r}"
    assert _snapshot(tmp_path) == before  # nothing written
