"""`swingball bench physics|lights|overhead|shadows|antialias|scale|app`: each prints and
writes a speed-against-error table (app: the app's whole frame and where it goes)."""

from __future__ import annotations

import argparse
import importlib

from game.commands import add_options, value

#: The suites, each the module `game.bench.<suite>` with `run(args)`.
SUITES = ("physics", "lights", "overhead", "shadows", "antialias", "app", "scale")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("suite", choices=sorted(SUITES), help="which benchmark to run")
    add_options(
        parser,
        out_dir=value(
            "DIR", "where the CSV, markdown and plot files go (default: bench)", default="bench"
        ),
        quick="fewer settings and shorter runs (for smoke tests)",
    )


def run(args: argparse.Namespace) -> int:
    return int(importlib.import_module(f"game.bench.{args.suite}").run(args) or 0)
