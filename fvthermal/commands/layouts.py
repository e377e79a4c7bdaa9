"""``fvthermal layouts``: the built-in damper layouts, their volumes and parts."""

from __future__ import annotations

import json

from ..errors import FvthermalError

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run", "describe"]

NAME = "layouts"
HELP = "list the built-in damper layouts with their volumes and parts"
DESCRIPTION = """\
List the built-in damper layouts (the twin-tube of Ramos et al. 2005, the
monotube...) with a description, their control volumes at the default
subdivision, their parts and where the layout file is. A layout is chosen with
--layout NAME (or --layout FILE for your own) on run, equations, connections,
refine and compare-clamps, or with layout = "NAME" in a configuration file.

Examples:
  fvthermal layouts
  fvthermal layouts --json"""


def add_arguments(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print a JSON list of {name, description, volumes, parts, source}")


def describe() -> list:
    """``fvthermal.damper.model.describe_layouts()``, or a clear error where this version has none."""
    try:
        from ..damper.model import describe_layouts
    except ImportError as exc:
        raise FvthermalError(f"layouts: the layout catalogue (fvthermal.damper.model.describe_layouts) "
                             f"is not available in this version ({exc})") from None
    return list(describe_layouts())


def _names(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, (list, tuple)):
        return ", ".join(map(str, v)) + f"  ({len(v)})"
    return str(v)


def run(args) -> int:
    items = describe()
    if args.json:
        print(json.dumps(items, indent=2, default=str))
        return 0
    for i, d in enumerate(items):
        if i:
            print()
        print(f"{d.get('name')}: {d.get('description', '')}")
        print(f"  volumes: {_names(d.get('volumes'))}")
        print(f"  parts:   {_names(d.get('parts'))}")
        if d.get("source"):
            print(f"  source:  {d.get('source')}")
    return 0
