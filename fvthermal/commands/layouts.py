"""``fvthermal layouts``: the built-in damper layouts, or any layout file, with their volumes and parts."""

from __future__ import annotations

import json

from ..errors import FvthermalError

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run", "describe"]

NAME = "layouts"
HELP = "list the built-in damper layouts, or describe layout files, with their volumes and parts"
DESCRIPTION = """\
List the built-in damper layouts (the twin-tube of Ramos et al. 2005, the
monotube, the monotube with a piggyback reservoir...), or describe the layout
files given (any NAME or FILE.toml): a description, the control volumes at the
default subdivision, the parts (with the axis each lies on and its volumes),
the fluid spaces, the streams, the defaults it sets (title, gas fill) and where
the file is. Each layout is compiled as a run would compile it, so a bad file
is refused with the component named (exit status 2). A layout is chosen with
--layout NAME (or --layout FILE for your own) on run, equations, connections,
refine and compare-clamps, or with layout = "NAME" in a configuration file
(a relative FILE is relative to the current folder here and on the command
line, to the configuration file's folder in a configuration). The format:
docs/model.md section 11.

Examples:
  fvthermal layouts
  fvthermal layouts my_damper_layout.toml
  fvthermal layouts piggyback --json"""


def add_arguments(parser) -> None:
    parser.add_argument("layouts", nargs="*", metavar="NAME_OR_FILE",
                        help="built-in layout names or layout .toml files to describe (default: every built-in layout)")
    parser.add_argument("--json", action="store_true", help="print a JSON list of {name, description, volumes, parts, source, "
                                                           "file, axes, streams, ...}")


def describe(refs=None) -> list:
    """``fvthermal.damper.layouts.describe_layouts(refs)``, or a clear error where this version has none."""
    try:
        from ..damper.layouts import describe_layouts
    except ImportError as exc:
        raise FvthermalError(f"layouts: the layout catalogue (fvthermal.damper.layouts.describe_layouts) "
                             f"is not available in this version ({exc})") from None
    return list(describe_layouts(refs) if refs else describe_layouts())


def _names(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, (list, tuple)):
        return ", ".join(map(str, v)) + f"  ({len(v)})"
    return str(v)


def _parts(d) -> str:
    axes = d.get("part_axes") or {}
    vols = d.get("part_volumes") or {}
    several = len(set(axes.values())) > 1
    out = []
    for p in d.get("parts", []):
        v = vols.get(p)
        txt = p + (f" [{', '.join(v)}]" if v else "")
        out.append(txt + (f" @{axes[p]}" if several and p in axes else ""))
    return ", ".join(out) + f"  ({len(out)})"


def run(args) -> int:
    items = describe(getattr(args, "layouts", None))
    if args.json:
        print(json.dumps(items, indent=2, default=str))
        return 0
    for i, d in enumerate(items):
        if i:
            print()
        print(f"{d.get('name')}: {d.get('description', '')}")
        print(f"  volumes: {_names(d.get('volumes'))}")
        print(f"  parts:   {_parts(d) if d.get('part_volumes') else _names(d.get('parts'))}")
        kinds, fax = d.get("fluid_kinds") or {}, d.get("fluid_axes") or {}
        if kinds:
            print("  fluids:  " + ", ".join(f"{n} ({k}{', @' + fax[n] if fax.get(n) not in (None, 'main') else ''})"
                                            for n, k in kinds.items()))
        axes = d.get("axes") or {}
        if len(axes) > 1:
            print("  axes:    " + ", ".join(f"{n} ({a['offset_m'] * 1e3:.4g} mm off the main axis)" for n, a in axes.items()
                                            if n != "main"))
        if d.get("streams"):
            print("  streams: " + ", ".join(f"{s['name']} {s['from']} -> {s['to']}" for s in d["streams"]))
        if d.get("defaults"):
            print("  defaults: " + json.dumps(d["defaults"]))
        if d.get("source"):
            print(f"  source:  {d.get('source')}")
        if d.get("file"):
            print(f"  file:    {d.get('file')}")
    return 0
