"""``fvthermal connections``: the network's connection table."""

from __future__ import annotations

from . import _sizing, add_config_arguments, load_config_from_args

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run"]

NAME = "connections"
HELP = "print the connection table of the network"
DESCRIPTION = """\
Print the network's connection table: every heat path, its type (conduction,
convection, advection, radiation), its two ends and its current conductance.

Examples:
  fvthermal connections
  fvthermal connections --rod 6 --clamps
  fvthermal connections --layout monotube"""


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    _sizing.add_size_arguments(parser)


def run(args) -> int:
    cfg = load_config_from_args(args)
    _sizing.check_size(cfg, args, solver="build")
    from ..damper.model import build_model

    model = build_model(cfg)
    print(model.network.connection_table())
    return 0
