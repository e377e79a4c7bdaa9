"""``fvthermal equations``: every volume's energy equation (LaTeX, markdown or JSON)."""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import FvthermalError
from . import _sizing, add_config_arguments, load_config_from_args

__all__ = ["NAME", "HELP", "DESCRIPTION", "FORMATS", "add_arguments", "run"]

NAME = "equations"
HELP = "print the energy equation of every volume"
DESCRIPTION = """\
Print the energy equation of every control volume of the damper network, as the
sympy templates write it: LaTeX (a document), markdown (a table) or JSON
({"volumes": [...], "equations": {name: latex}}).

Examples:
  fvthermal equations --format markdown
  fvthermal equations my_damper.toml --rod 6 --format json
  fvthermal equations --layout monotube --format latex --document monotube.tex"""

FORMATS = ("latex", "markdown", "json")


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    _sizing.add_size_arguments(parser)
    parser.add_argument("--format", choices=FORMATS, default="markdown", help="output format")
    parser.add_argument("--document", metavar="FILE",
                        help="with --format latex: write a compilable LaTeX document of the model (volumes, paths, "
                             "each volume's energy equation with its h and A) to FILE, created new")
    parser.add_argument("--force", action="store_true", help="with --document: replace an existing FILE")


def _check(args) -> None:
    if args.document is None:
        return
    if args.format != "latex":
        raise FvthermalError(f"--document {args.document!r} needs --format latex (given --format {args.format})")
    doc = Path(args.document)
    if doc.exists() and not args.force:
        raise FvthermalError(f"--document {str(doc)!r} exists; choose another file or use --force to replace it")
    if doc.exists() and doc.is_dir():
        raise FvthermalError(f"--document {str(doc)!r} is a folder; allowed: a file name")
    if not doc.parent.exists() if str(doc.parent) else False:
        raise FvthermalError(f"--document {str(doc)!r}: folder {str(doc.parent)!r} does not exist")


def _latex_document(model) -> str:
    try:
        from ..damper.report import latex_document
    except ImportError as exc:
        raise FvthermalError(f"--document: the LaTeX model report (fvthermal.damper.report.latex_document) "
                             f"is not available in this version ({exc})") from None
    return latex_document(model)


def run(args) -> int:
    _check(args)
    cfg = load_config_from_args(args)
    _sizing.check_size(cfg, args, solver="equations")
    from ..damper.model import build_model

    model = build_model(cfg)
    if args.document is not None:
        text = _latex_document(model)
        doc = Path(args.document)
        tmp = doc.with_name(f".{doc.name}.tmp")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(doc)
        print(f"LaTeX document: {doc}")
        return 0
    eq = model.network.equations()
    if args.format == "json":
        print(json.dumps({"volumes": eq.volumes, "equations": eq.as_latex()}, indent=2))
    elif args.format == "markdown":
        print(eq.to_markdown())
    else:
        print(eq.to_latex_document())
    return 0
