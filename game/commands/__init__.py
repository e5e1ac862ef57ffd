"""One module per subcommand: `add_arguments(parser)` and `run(args) -> int`."""

from __future__ import annotations

import argparse


def add_flags(parser: argparse.ArgumentParser, **helps: str) -> None:
    """On/off options, in this order: `no_vsync="..."` adds `--no-vsync`."""
    for name, help in helps.items():
        parser.add_argument("--" + name.replace("_", "-"), action="store_true", help=help)
