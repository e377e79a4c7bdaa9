#!/usr/bin/env python
"""The numbers README.md quotes, produced by the commands themselves (issue 21: they must not drift).

    python scripts/readme_numbers.py                 # recompute every section and rewrite its block in README.md
    python scripts/readme_numbers.py --check sweep   # recompute; exit 1 if the README's block says otherwise
    python scripts/readme_numbers.py --print uncertainty

Each section is a block of README.md between ``<!-- numbers:NAME begin -->`` and ``<!-- numbers:NAME end -->``,
written here from the command the README quotes (run in this process through :func:`fvthermal.cli.main`, so it
is exactly what a user gets). Wall times are measured with the numbers and written as
``measured: N s on C cores, load L``; ``--check`` compares everything else (a time depends on the machine and its
load, the temperatures do not) and says what differs. ``tests/unit/test_readme_numbers.py`` runs ``--check`` on
the fast sections (the sweep: six full tests, a few seconds), so an edit of the physics that moves a number fails
until the README is regenerated with this script.

Sections: ``sweep`` (the design-study table), ``uncertainty`` (the band and its drivers in the figure's
caption; 40 Latin-hypercube samples, slow: not in the tests), ``fmu`` (the FMU's real-time factor from
benchmarks/fmu.py; needs the ``fmu`` extra; a machine-dependent number: ``--check`` compares its wording only).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import re
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

__all__ = ["SECTIONS", "FAST", "generate", "check", "block", "replace_block", "main"]

SWEEP_ARGS = ["sweep", "--param", "heat_transfer.fan_air_speed_m_s=0,3,6", "--param", "geometry.rod.d_m=0.020,0.025"]
UNCERTAINTY_ARGS = ["uncertainty", "--param", "heat_transfer.external_C=normal(8.942,0.53)", "--param",
                    "heat_transfer.contact_resistance_m2K_W=uniform(0,2e-4)", "--param", "oil.nu40_cSt=normal(15,1.0)",
                    "--param", "force.scale=normal(1,0.05)", "--samples", "40", "--seed", "1"]
_TIME = re.compile(r"measured: [0-9.]+ s on \d+ cores, load [0-9.]+")
_NUMBER = re.compile(r"\d+(\.\d+)?")  # the fmu section's speeds and shares depend on the machine as times do


def _cli_json(argv: list) -> tuple:
    """Run ``fvthermal ARGV --json`` in this process: (the JSON document, wall seconds)."""
    from fvthermal.cli import main

    buf = io.StringIO()
    w = time.perf_counter()
    with contextlib.redirect_stdout(buf):
        status = main(argv + ["--json"])
    wall = time.perf_counter() - w
    if status != 0:
        raise SystemExit(f"readme_numbers: fvthermal {' '.join(argv)} exited with status {status}")
    return json.loads(buf.getvalue()), wall


def _measured(wall: float) -> str:
    return f"measured: {wall:.1f} s on {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}"


def _quoted(argv: list) -> str:
    import shlex

    return "fvthermal " + " ".join(shlex.quote(a) for a in argv)


def sweep_block() -> str:
    """The sweep table: fan speed, rod diameter, final probes [°C], mean power [W]."""
    import csv

    with tempfile.TemporaryDirectory() as td:
        doc, wall = _cli_json(SWEEP_ARGS + ["--out", str(Path(td) / "sweep")])
        with open(doc["files"]["csv"], encoding="utf-8", newline="") as fh:
            rows = list(csv.DictReader(fh))
    probes = ["T_top", "T_int", "T_low", "T_rod"]
    lines = [f"`{_quoted(SWEEP_ARGS)}` (reference damper, 6000 s, the six points on a local pool; {_measured(wall)}; "
             "`sweep.csv` holds kelvin, final and peak probes, mean power, ledger residual, wall time):", "",
             "| fan [m/s] | rod d [mm] | " + " | ".join(f"{p} [°C]" for p in probes) + " | mean power [W] |",
             "|---:|---:|" + "---:|" * len(probes) + "---:|"]
    for r in rows:
        cells = [f"{float(r['heat_transfer.fan_air_speed_m_s']):g}", f"{1e3 * float(r['geometry.rod.d_m']):g}"]
        cells += [f"{float(r[f'final_K.{p}']) - 273.15:.1f}" for p in probes]
        cells.append(f"{float(r['mean_power_W']):.1f}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def uncertainty_block() -> str:
    """The uncertainty figure's caption: the band at the end of the test and the two inputs that drive it."""
    with tempfile.TemporaryDirectory() as td:
        doc, wall = _cli_json(UNCERTAINTY_ARGS + ["--out", str(Path(td) / "u")])
    half = max((f["p95_K"] - f["p05_K"]) / 2 for f in doc["final"].values())
    top = doc["ranking_overall"][:2]
    return (f"*`{_quoted(UNCERTAINTY_ARGS + ['--plot'])}` ({_measured(wall)}): the external C's calibration "
            f"uncertainty and a 5 % uncertainty of the force curves give a ±{half:.0f} K band at the end of the test; "
            + " and ".join(f"{r['key']} {100 * r['share']:.0f} %" for r in top) + " of it.*")


def fmu_block() -> str:
    """The FMU's real-time factor at 1 ms communication steps (benchmarks/fmu.py, 40 simulated seconds)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_fmu", ROOT / "benchmarks" / "fmu.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    w = time.perf_counter()
    sec = mod.section(duration=40.0)
    wall = time.perf_counter() - w
    if "skipped" in sec:
        raise SystemExit(f"readme_numbers: fmu: {sec['skipped']}")
    lp = sec["fmpy_loop"]
    return (f"`python benchmarks/fmu.py --duration 40` ({_measured(wall)}): driven by FMPy's FMU2Slave at 1 ms steps "
            f"the reference damper's FMU runs {lp['real_time_factor_cpu']:.0f}x real time per CPU second of its process "
            f"({lp['real_time_factor']:.0f}x by the wall clock at that load; target >= 50x), "
            f"{sec['raw_fmi_calls']['real_time_factor_cpu']:.0f}x with the fmi2 calls made directly (ctypes, no FMPy "
            f"list conversions); {100 * lp['thermal_share']:.0f} % of a step is the thermal model, the rest the FMI "
            "calls into Python (pythonfmu).")


SECTIONS = {"sweep": sweep_block, "uncertainty": uncertainty_block, "fmu": fmu_block}
FAST = ("sweep",)


def _markers(name: str) -> tuple:
    return f"<!-- numbers:{name} begin -->", f"<!-- numbers:{name} end -->"


def block(text: str, name: str) -> str | None:
    """The README's current block of section ``name`` (None if it has no markers)."""
    a, b = _markers(name)
    if a not in text or b not in text:
        return None
    return text.split(a, 1)[1].split(b, 1)[0].strip("\n")


def replace_block(text: str, name: str, new: str) -> str:
    a, b = _markers(name)
    if block(text, name) is None:
        raise SystemExit(f"readme_numbers: README.md has no block {a} ... {b}")
    head, rest = text.split(a, 1)
    return head + a + "\n" + new + "\n" + b + rest.split(b, 1)[1]


def generate(names) -> dict:
    return {n: SECTIONS[n]() for n in names}


def check(names, text: str | None = None) -> list:
    """The differences between the README's blocks and the commands' output (times masked): a list of messages."""
    text = README.read_text(encoding="utf-8") if text is None else text
    problems = []
    for n, new in generate(names).items():
        old = block(text, n)
        if old is None:
            problems.append(f"README.md has no block for section {n!r}")
            continue
        mask = (lambda s: _NUMBER.sub("<n>", s)) if n == "fmu" else (lambda s: _TIME.sub("measured: <time>", s))
        a, b = (mask(s).splitlines() for s in (old, new))
        if a != b:
            import difflib

            diff = difflib.unified_diff(a, b, "README.md", "the command now", lineterm="", n=0)
            problems.append(f"section {n!r} differs from what the command prints (run scripts/readme_numbers.py):\n"
                            + "\n".join(diff))
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sections", nargs="*", metavar="SECTION", help=f"default: all ({', '.join(SECTIONS)})")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="compare with README.md instead of rewriting it")
    mode.add_argument("--print", action="store_true", help="print the blocks only")
    a = ap.parse_args(argv)
    names = a.sections or list(SECTIONS)
    unknown = [n for n in names if n not in SECTIONS]
    if unknown:
        ap.error(f"unknown section(s) {unknown}; allowed: {', '.join(SECTIONS)}")
    if a.check:
        problems = check(names)
        for p in problems:
            print(p)
        print("README numbers: " + ("up to date" if not problems else f"{len(problems)} section(s) out of date"))
        return 1 if problems else 0
    blocks = generate(names)
    if a.print:
        for n, b in blocks.items():
            print(f"--- {n}\n{b}")
        return 0
    text = README.read_text(encoding="utf-8")
    for n, b in blocks.items():
        text = replace_block(text, n, b)
    README.write_text(text, encoding="utf-8")
    print(f"README.md: {', '.join(blocks)} rewritten from the commands")
    return 0


if __name__ == "__main__":
    sys.exit(main())
