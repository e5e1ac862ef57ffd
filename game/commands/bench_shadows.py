"""Placeholder until its issue lands."""

from __future__ import annotations

import argparse

from game.errors import UserError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    pass


def run(args: argparse.Namespace) -> int:
    raise UserError("'bench_shadows' is not built yet")
