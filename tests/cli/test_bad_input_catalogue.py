"""The bad-input catalogue: configuration files, CSV files and command-line options a user can get wrong.

Each case asserts: exit status 2, nothing on stdout, exactly one line on stderr that names the key (or option),
the value and what is allowed, no traceback, and nothing written (no result folder, no file). Most cases call
``fvthermal.cli.main`` in-process (fast); a few go through a subprocess, as a user's shell would.
(Layout-file cases come with the layouts redesign.)
"""

import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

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

# ---------------------------------------------------------------------------------------------- issue 20
TWINTUBE = resources.files("fvthermal").joinpath("data/layouts/twintube.toml").read_text(encoding="utf-8")
ROD_R_OUT = 'r_out = "rod_d / 2"\nmaterial = "rod.material"'


def lay(old=ROD_R_OUT, new=None):
    """The twin-tube layout with one text replaced (``new`` for ``old``), renamed ``bad``."""
    assert old in TWINTUBE
    return TWINTUBE.replace('name = "twintube"', 'name = "bad"', 1).replace(old, new, 1)


def rod_expr(expr):
    return lay(new=f'r_out = "{expr}"\nmaterial = "rod.material"')


# a layout whose rod table is named otherwise (as a through-rod layout's would be): no geometry.rod.length_m
SHAFTED = re.sub(r"\brod\.(length_m|d_m|material|exposed_mid_stroke_m)", r"shaft.\1",
                 TWINTUBE.replace('name = "twintube"', 'name = "shafted"', 1)).replace(
    "[defaults.geometry.rod]", "[defaults.geometry.shaft]")
SIG = "time_s,x_m\n0,0\n0.1,0.01\n0.2,0\n0.3,-0.01\n"
SIG_CFG = '[test]\nsignal_csv = "bad.csv"\n'
MEAS = ["run", "--plot", "--measured"]
CAR = ["road", "--duration", "1", "--vehicle"]
BAD_UTF8 = b"time_s,x_m\n0,0\n0.1,0.01\xff\n"

C += [
    # -------------------------------------------------------------- configuration
    Case("cfg-grading-degenerate", ["run", "{cfg}"],
         ["subdivision.rod", "ratio = 1e+30 (n = 50)", "m long", "allowed: segments >= 1e-06 m", "ratio within ["],
         "[subdivision]\nrod = {n = 50, ratio = 1e30}\n"),
    Case("cfg-grading-1e300", ["run", "{cfg}"], ["subdivision.rod", "ratio = 1e+300", "segments >= 1e-06 m"],
         "[subdivision]\nrod = {n = 50, ratio = 1e300}\n"),
    Case("cfg-grading-tiny-ratio", ["run", "{cfg}"], ["subdivision.reserve_tube", "ratio = 1e-40", "segments >= 1e-06 m"],
         "[subdivision]\nreserve_tube = {n = 30, ratio = 1e-40}\n"),
    Case("cfg-edges-sliver", ["run", "{cfg}"], ["subdivision.rod", "fractions = [0.0, 1e-09, 0.5, 1.0]", ">= 1e-06 m"],
         "[subdivision]\nrod = [0.0, 1e-9, 0.5, 1.0]\n"),
    Case("cfg-subdivision-float", ["run", "{cfg}"], ["subdivision.rod", "2.5"], "[subdivision]\nrod = 2.5\n"),
    Case("cfg-subdivision-keys", ["run", "{cfg}"], ["subdivision.rod", "'q'", "{n, ratio}"],
         "[subdivision]\nrod = {n = 3, q = 2}\n"),
    Case("cfg-probe-duplicate", ["run", "{cfg}"], ["probe[1].name = 'A'", "probe[0]", "unique probe names"],
         '[[probe]]\nname = "A"\npart = "rod"\nposition_m = 0.1\n[[probe]]\nname = "A"\npart = "rod"\nposition_m = 0.2\n'),
    Case("cfg-probe-empty-name", ["run", "{cfg}"], ["probe[0].name = ''", "non-empty name"],
         '[[probe]]\nname = ""\npart = "rod"\nposition_m = 0.1\n'),
    Case("cfg-probe-blank-name", ["run", "{cfg}"], ["probe[0].name = '  '", "non-empty name"],
         '[[probe]]\nname = "  "\npart = "rod"\nposition_m = 0.1\n'),
    Case("cfg-duration-huge", ["run", "{cfg}"], ["test.duration_s", "1000000000000.0", "[0, 10000000.0]"], "[test]\nduration_s = 1e12\n"),
    Case("cfg-unknown-section", ["run", "{cfg}"], ["unknown key 'solvr'", "allowed here"], "[solvr]\nname = 'explicit'\n"),
    Case("cfg-segment-cycles", ["run", "{cfg}"], ["frequency 2.5 Hz", "cycles", "whole number"],
         "[[test.segment]]\nduration_s = 1.1\namplitudes_m = [0.01]\nfrequencies_Hz = [2.5]\n"),
    Case("cfg-oil-nan", ["run", "{cfg}"], ["oil.nu40_cSt", "nan"], "[oil]\nnu40_cSt = nan\n"),
    Case("cfg-ambient-inf", ["run", "{cfg}"], ["test.ambient_K", "inf"], "[test]\nambient_K = inf\n"),
    Case("cfg-file-is-folder", ["run", "{tmp}/d.toml"], ["configuration file", "d.toml", "is a folder, not a file"],
         pre={"d.toml": None}),
    Case("cfg-file-is-fifo", ["run", "{tmp}/f.toml"], ["configuration file", "f.toml", "is a FIFO", "not a file"],
         pre={"f.toml": "FIFO"}),
    Case("cfg-file-bad-utf8", ["run", "{cfg}"], ["configuration file", "bad.toml", "line 2", "0xff", "not UTF-8"],
         b"[test]\ntitle = '\xff'\n"),
    Case("cfg-file-too-large", ["run", "{tmp}/big.toml"], ["configuration file", "big.toml", "17.0 MiB", "at most 16 MiB"],
         pre={"big.toml": "SPARSE:17825792"}),
    Case("cfg-signal-repeat-type", ["run", "{cfg}"], ["test.signal_repeat", "'yes'"],
         SIG_CFG + 'signal_repeat = "yes"\n', SIG),
    Case("cfg-clamps-without-rod-keys", ["connections", "--clamps", "--layout", "{tmp}/shafted.toml"],
         ["--clamps", "geometry.rod.length_m", "layout 'shafted'", "allowed", "[[clamp]] tables"],
         pre={"shafted.toml": SHAFTED}),
    Case("cfg-clamps-without-rod-keys-run", ["run", "--clamps", "--layout", "{tmp}/shafted.toml"],
         ["--clamps", "geometry.rod.length_m"], pre={"shafted.toml": SHAFTED}),
    # -------------------------------------------------------------- recorded signal (test.signal_csv)
    Case("sig-missing", ["run", "{cfg}"], ["test.signal_csv", "none.csv", "no such file"],
         '[test]\nsignal_csv = "none.csv"\n'),
    Case("sig-folder", ["run", "{cfg}"], ["test.signal_csv", "dir.csv", "is a folder"],
         '[test]\nsignal_csv = "dir.csv"\n', pre={"dir.csv": None}),
    Case("sig-fifo", ["run", "{cfg}"], ["test.signal_csv", "pipe.csv", "is a FIFO"],
         '[test]\nsignal_csv = "pipe.csv"\n', pre={"pipe.csv": "FIFO"}),
    Case("sig-too-large", ["run", "{cfg}"], ["test.signal_csv", "huge.csv", "600.0 MiB", "at most 512 MiB"],
         '[test]\nsignal_csv = "huge.csv"\n', pre={"huge.csv": "SPARSE:629145600"}),
    Case("sig-bad-utf8", ["run", "{cfg}"], ["test.signal_csv", "bad.csv", "line 3", "0xff", "not UTF-8"], SIG_CFG, BAD_UTF8),
    Case("sig-nan", ["run", "{cfg}"], ["test.signal_csv", "line 3", "x_m = 'nan'", "finite number"], SIG_CFG,
         "time_s,x_m\n0,0\n0.1,nan\n0.2,0\n0.3,0\n"),
    Case("sig-inf-time", ["run", "{cfg}"], ["test.signal_csv", "time_s = 'inf'", "finite number"], SIG_CFG,
         "time_s,x_m\n0,0\ninf,0.01\n0.2,0\n0.3,0\n"),
    Case("sig-header", ["run", "{cfg}"], ["test.signal_csv", "header must be time_s,x_m", "'t,x'"], SIG_CFG, "t,x\n0,0\n"),
    Case("sig-few-samples", ["run", "{cfg}"], ["test.signal_csv", "2 sample(s)", "at least 4"], SIG_CFG,
         "time_s,x_m\n0,0\n0.1,0.01\n"),
    Case("sig-not-increasing", ["run", "{cfg}"], ["test.signal_csv", "line 4", "time_s = 0.1 after 0.2", "strictly increasing"],
         SIG_CFG, "time_s,x_m\n0,0\n0.2,0.01\n0.1,0.02\n0.3,0\n"),
    Case("sig-empty-cell", ["run", "{cfg}"], ["test.signal_csv", "line 3", "allowed: 2 numbers"], SIG_CFG,
         "time_s,x_m\n0,0\n0.1,\n0.2,0\n0.3,0\n"),
    Case("sig-not-a-number", ["run", "{cfg}"], ["test.signal_csv", "line 3", "not all numbers"], SIG_CFG,
         "time_s,x_m\n0,0\n0.1,abc\n0.2,0\n0.3,0\n"),
    Case("sig-shorter-than-test", ["run", "{cfg}"],
         ["test.signal_csv", "bad.csv", "covers 0 .. 0.3 s", "runs 0 .. 6000 s", "signal_repeat = true"],
         SIG_CFG + "duration_s = 6000.0\n", SIG),
    Case("sig-shorter-than-duration-option", ["run", "{cfg}", "--duration", "10"], ["covers 0 .. 0.3 s", "runs 0 .. 10 s"],
         SIG_CFG, SIG),
    Case("sig-starts-late", ["run", "{cfg}", "--duration", "0.3"], ["covers 0.1 .. 0.4 s", "from t <= 0 s"], SIG_CFG,
         "time_s,x_m\n0.1,0\n0.2,0.01\n0.3,0\n0.4,-0.01\n"),
    Case("sig-repeat-open-loop", ["run", "{cfg}"], ["test.signal_csv", "signal_repeat = true but the last sample",
                                                    "does not return", "signal_repeat = false"],
         SIG_CFG + "signal_repeat = true\n", "time_s,x_m\n0,0\n0.1,0.01\n0.2,0.02\n0.3,0.03\n"),
    Case("sig-beyond-stroke", ["run", "{cfg}"], ["test.segment (x(t))"], SIG_CFG,
         "time_s,x_m\n0,0\n0.1,5\n0.2,-5\n0.3,0\n"),
    Case("sig-road-nan", ["road", "{cfg}", "--duration", "1"], ["corner fl", "test.signal_csv", "x_m = 'nan'"], SIG_CFG,
         "time_s,x_m\n0,0\n0.1,nan\n0.2,0\n0.3,0\n"),
    # -------------------------------------------------------------- layout files
    Case("lay-expr-power-tower", ["connections", "--layout", "{tmp}/bad.toml"], ["'9**9**9'", "overflows"],
         pre={"bad.toml": rod_expr("9**9**9")}),
    Case("lay-expr-string-times", ["connections", "--layout", "{tmp}/bad.toml"],
         ["'a' * 10**10", "a string may only be compared or joined"], pre={"bad.toml": rod_expr("'a' * 10**10")}),
    Case("lay-expr-deep", ["connections", "--layout", "{tmp}/bad.toml"], ["nested too deeply", "at most 100 levels"],
         pre={"bad.toml": rod_expr("-" * 3000 + "rod_d")}),
    Case("lay-expr-long", ["connections", "--layout", "{tmp}/bad.toml"], ["200001 characters", "at most 10000 characters"],
         pre={"bad.toml": rod_expr("-" * 200_000 + "1")}),
    Case("lay-expr-inf", ["connections", "--layout", "{tmp}/bad.toml"], ["1e308 * 10", "finite number"],
         pre={"bad.toml": rod_expr("1e308 * 10")}),
    Case("lay-expr-unknown-name", ["connections", "--layout", "{tmp}/bad.toml"], ["unknown name 'rod_dd'", "known:"],
         pre={"bad.toml": rod_expr("rod_dd / 2")}),
    Case("lay-expr-call", ["connections", "--layout", "{tmp}/bad.toml"], ["'__import__'"],
         pre={"bad.toml": rod_expr("__import__('os')")}),
    Case("lay-toml-syntax", ["connections", "--layout", "{tmp}/bad.toml"], ["layout", "bad.toml", "not valid TOML"],
         pre={"bad.toml": "[layout\n"}),
    Case("lay-folder", ["connections", "--layout", "{tmp}/dir.toml"], ["layout", "dir.toml", "is a folder"],
         pre={"dir.toml": None}),
    Case("lay-fifo", ["connections", "--layout", "{tmp}/p.toml"], ["layout", "p.toml", "is a FIFO"], pre={"p.toml": "FIFO"}),
    Case("lay-bad-utf8", ["connections", "--layout", "{tmp}/u.toml"], ["layout", "u.toml", "not UTF-8"],
         pre={"u.toml": b"[layout]\nname = '\xfe'\n"}),
    Case("lay-too-large", ["connections", "--layout", "{tmp}/big.toml"], ["layout", "big.toml", "at most 16 MiB"],
         pre={"big.toml": "SPARSE:20000000"}),
    Case("lay-in-config-missing", ["run", "{cfg}"], ["layout = ", "nope.toml", "no such .toml file"], 'layout = "nope.toml"\n'),
    # -------------------------------------------------------------- measured data (CSV)
    Case("meas-folder", [*MEAS, "{tmp}/m.csv"], ["measured data file", "m.csv", "is a folder"], pre={"m.csv": None}),
    Case("meas-fifo", [*MEAS, "{tmp}/m.csv"], ["measured data file", "m.csv", "is a FIFO"], pre={"m.csv": "FIFO"}),
    Case("meas-bad-utf8", [*MEAS, "{csv}"], ["measured data file", "bad.csv", "line 2", "not UTF-8"],
         csv=b"time_s,T_top\n0,2\xe95\n"),
    Case("meas-too-large", [*MEAS, "{tmp}/m.csv"], ["measured data file", "m.csv", "at most 512 MiB"],
         pre={"m.csv": "SPARSE:600000000"}),
    Case("meas-nan-temperature", [*MEAS, "{csv}"], ["bad.csv:2", "T_top", "nan"], csv="time_s,T_top\n0,nan\n"),
    Case("plot-meas-folder", ["plot", "{tmp}/result", "--measured", "{tmp}/m.csv"], ["measured data file", "is a folder"],
         pre={"result": "RUN", "m.csv": None}),
    # -------------------------------------------------------------- vehicle files (--vehicle)
    Case("veh-unknown-table", [*CAR, "{tmp}/car.toml"],
         ["vehicle file", "car.toml", "unknown table [vehicel]", "did you mean [vehicle]?", "allowed: [vehicle]"],
         pre={"car.toml": "[vehicel]\nsprung_mass_kg = 1000.0\n"}),
    Case("veh-unknown-table-no-hint", [*CAR, "{tmp}/car.toml"], ["unknown table [zzz]", "allowed: [vehicle], [tyre]"],
         pre={"car.toml": "[zzz]\na = 1\n"}),
    Case("veh-top-level-key", [*CAR, "{tmp}/car.toml"], ["unknown table [sprung_mass_kg]", "allowed: [vehicle]"],
         pre={"car.toml": "sprung_mass_kg = 1000.0\n"}),
    Case("veh-unknown-key", [*CAR, "{tmp}/car.toml"], ["[vehicle] unknown key(s) ['mass_kg']", "sprung_mass_kg"],
         pre={"car.toml": "[vehicle]\nmass_kg = 1000.0\n"}),
    Case("veh-missing", [*CAR, "{tmp}/none.toml"], ["vehicle file", "none.toml", "no such file"]),
    Case("veh-folder", [*CAR, "{tmp}/car.toml"], ["vehicle file", "car.toml", "is a folder"], pre={"car.toml": None}),
    Case("veh-fifo", [*CAR, "{tmp}/car.toml"], ["vehicle file", "car.toml", "is a FIFO"], pre={"car.toml": "FIFO"}),
    Case("veh-bad-utf8", [*CAR, "{tmp}/car.toml"], ["vehicle file", "car.toml", "not UTF-8"],
         pre={"car.toml": b"[vehicle]\n# \xff\n"}),
    Case("veh-toml-syntax", [*CAR, "{tmp}/car.toml"], ["vehicle file", "car.toml"], pre={"car.toml": "[vehicle\n"}),
    Case("veh-negative-mass", [*CAR, "{tmp}/car.toml"], ["vehicle.sprung_mass_kg = -1.0"],
         pre={"car.toml": "[vehicle]\nsprung_mass_kg = -1.0\n"}),
    Case("veh-too-large", [*CAR, "{tmp}/car.toml"], ["vehicle file", "at most 16 MiB"], pre={"car.toml": "SPARSE:17000000"}),
    # -------------------------------------------------------------- result folders (fvthermal plot)
    Case("res-npz-truncated", ["plot", "{tmp}/result"], ["result file", "solution.npz", "is corrupt", "run the case again"],
         pre={"result": "RUN", "result/solution.npz": "TRUNCATE"}),
    Case("res-npz-empty", ["plot", "{tmp}/result"], ["solution.npz", "is corrupt (empty)"],
         pre={"result": "RUN", "result/solution.npz": "EMPTY"}),
    Case("res-npz-random", ["plot", "{tmp}/result"], ["solution.npz", "not a numpy .npz archive"],
         pre={"result": "RUN", "result/solution.npz": "RANDOM"}),
    Case("res-npz-bitflip", ["plot", "{tmp}/result"], ["solution.npz", "is corrupt"],
         pre={"result": "RUN", "result/solution.npz": "FLIP"}),
    Case("res-summary-broken", ["plot", "{tmp}/result"], ["summary.json", "not valid JSON", "line"],
         pre={"result": "RUN", "result/summary.json": "TRUNCATE"}),
    Case("res-summary-empty", ["plot", "{tmp}/result"], ["summary.json", "not valid JSON"],
         pre={"result": "RUN", "result/summary.json": "EMPTY"}),
    Case("res-config-broken", ["plot", "{tmp}/result"], ["config.toml", "is corrupt", "not UTF-8"],
         pre={"result": "RUN", "result/config.toml": "RANDOM"}),
    Case("res-probes-broken", ["plot", "{tmp}/result"], ["probes.csv", "is corrupt"],
         pre={"result": "RUN", "result/probes.csv": "TRUNCATE_MID"}),
    Case("res-marker-broken", ["plot", "{tmp}/result"], ["COMPLETE", "not valid JSON"],
         pre={"result": "RUN", "result/COMPLETE": "TRUNCATE"}),
    Case("res-file-missing", ["plot", "{tmp}/result"], ["history.csv", "listed in COMPLETE are missing"],
         pre={"result": "RUN", "result/history.csv": "DELETE"}),
    Case("res-is-a-file", ["plot", "{tmp}/r.txt"], ["RESULT_DIR", "r.txt", "is not a folder"], pre={"r.txt": "x"}),
    # -------------------------------------------------------------- options of the commands
    Case("opt-out-empty", ["run", "--out", ""], ["argument --out", "''", "not empty"]),
    Case("opt-out-blank", ["run", "--out", "  "], ["argument --out", "'  '", "not empty"]),
    Case("opt-out-dot", ["run", "--out", "."], ["argument --out", "'.'", "'..'"]),
    Case("opt-out-unwritable", ["run", "--out", "/sys/fvthermal-results"],
         ["result folder", "/sys/fvthermal-results", "cannot create it in '/sys'", "a folder you can write to"]),
    Case("opt-refine-out-unwritable", ["refine", "--rod", "3,6", "--out", "/sys/fvthermal-refine"],
         ["result folder", "/sys/fvthermal-refine", "cannot create it in '/sys'"]),
    Case("opt-uncertainty-out-unwritable", ["uncertainty", "--param", "oil.nu40_cSt=uniform(10,20)", "--out",
                                            "/sys/fvthermal-u"], ["result folder", "/sys/fvthermal-u", "cannot create it"]),
    Case("opt-calibrate-out-unwritable", ["calibrate", "--measured", "{csv}", "--fit", "heat_transfer.external_C",
                                          "--out", "/sys/cal.toml"], ["--out file", "/sys/cal.toml", "cannot create it"],
         csv="time_s,T_top\n60,30\n"),
    Case("opt-out-under-a-file", ["run", "--out", "{tmp}/f.txt/run"], ["result folder", "f.txt", "is not a folder"],
         pre={"f.txt": "x"}),
    Case("opt-sweep-out-empty", ["sweep", "--param", "oil.nu40_cSt=10,20", "--out", ""], ["argument --out", "not empty"]),
    Case("opt-road-out-empty", ["road", "--out", ""], ["argument --out", "not empty"]),
    Case("opt-refine-out-empty", ["refine", "--rod", "3,6", "--out", ""], ["argument --out", "not empty"]),
    Case("opt-uncertainty-out-empty", ["uncertainty", "--out", ""], ["argument --out", "not empty"]),
    Case("opt-calibrate-out-empty", ["calibrate", "--out", ""], ["argument --out", "not empty"]),
    Case("opt-sweep-jobs-zero", ["sweep", "--param", "oil.nu40_cSt=10,20", "--jobs", "0"], ["argument --jobs", "'0'"]),
    Case("opt-uncertainty-samples-zero", ["uncertainty", "--samples", "0"], ["argument --samples", "'0'"]),
    Case("opt-sensitivity-rel-step", ["sensitivity", "--rel-step", "-1"], ["argument --rel-step", "'-1'"]),
    Case("opt-road-speed-text", ["road", "--speed", "fast"], ["--speed", "'fast'"]),
    Case("opt-road-solver", ["road", "--solver", "explicit"], ["argument --solver", "'explicit'", "'windowed', 'resolved'"]),
    Case("opt-limit-scale", ["limit", "--scale", "volume"], ["argument --scale", "'volume'", "'amplitude'"]),
    Case("opt-run-dt-inf", ["run", "--dt", "inf"], ["argument --dt", "'inf'", "finite number > 0"]),
    Case("opt-run-layout-folder", ["run", "--layout", "{tmp}/l.toml"], ["layout", "l.toml", "is a folder"],
         pre={"l.toml": None}),
    Case("opt-equations-config-fifo", ["equations", "{tmp}/c.toml"], ["configuration file", "is a FIFO"],
         pre={"c.toml": "FIFO"}),
]

SUBPROCESS = {"cfg-negative-dimension", "csv-kelvin-negative", "opt-size-huge", "opt-unknown-command", "lay-expr-power-tower",
              "sig-fifo"}


_RESULT = {}  # one real result folder, made once and copied


def _damage(p, how):
    b = p.read_bytes()
    if how == "TRUNCATE":
        p.write_bytes(b[: len(b) // 2])
    elif how == "TRUNCATE_MID":
        p.write_bytes(b[: len(b) // 2 + 1] + b"x,y\n")
    elif how == "EMPTY":
        p.write_bytes(b"")
    elif how == "RANDOM":
        p.write_bytes(random.Random(20).randbytes(4096))
    elif how == "FLIP":
        arr = bytearray(b)
        for i in range(len(arr) // 3, len(arr) // 3 + 64):
            arr[i] ^= 0xFF
        p.write_bytes(bytes(arr))
    elif how == "DELETE":
        p.unlink()


def _write(p, content):
    if isinstance(content, bytes):
        p.write_bytes(content)
    else:
        p.write_text(content)


def _setup(case, tmp_path, capsys):
    for rel, text in case.pre.items():
        p = tmp_path / rel
        if text == "RUN":  # a real result folder
            if "dir" not in _RESULT:
                src = Path(tempfile.mkdtemp(prefix="fvt-catalogue-")) / "result"
                assert cli.main(["run", "--duration", "60", "--quiet", "--out", str(src)]) == 0
                capsys.readouterr()
                _RESULT["dir"] = src
            shutil.copytree(_RESULT["dir"], p)
        elif text in ("TRUNCATE", "TRUNCATE_MID", "EMPTY", "RANDOM", "FLIP", "DELETE"):
            _damage(p, text)
        elif text == "FIFO":
            os.mkfifo(p)
        elif isinstance(text, str) and text.startswith("SPARSE:"):  # a large file without writing its bytes
            with open(p, "wb") as fh:
                fh.truncate(int(text.split(":")[1]))
        elif text is None:
            p.mkdir(parents=True, exist_ok=True)
        else:
            p.parent.mkdir(parents=True, exist_ok=True)
            _write(p, text)
    cfg = tmp_path / "bad.toml"
    csv = tmp_path / "bad.csv"
    if case.config is not None:
        _write(cfg, case.config)
    if case.csv is not None:
        _write(csv, case.csv)
    return [a.replace("{cfg}", str(cfg)).replace("{csv}", str(csv)).replace("{tmp}", str(tmp_path)) for a in case.argv]


def _snapshot(tmp_path):
    return sorted((str(p.relative_to(tmp_path)), p.lstat().st_mtime_ns if p.is_file() else None)
                  for p in tmp_path.rglob("*"))


def test_the_catalogue_is_large_enough():
    assert len(C) >= 40 + 60 and len({c.id for c in C}) == len(C)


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
