"""One module per subcommand: `add_arguments(parser)` and `run(args) -> int`.

The options several commands share are added and checked here, so they read and fail alike.
"""

from __future__ import annotations

import argparse
import math
import re

from game.errors import UserError

#: The largest image or window side accepted (pixels).
MAX_SIDE = 8192


def add_flags(parser: argparse.ArgumentParser, **helps: str) -> None:
    """On/off options, in this order: `no_vsync="..."` adds `--no-vsync`."""
    for name, help in helps.items():
        parser.add_argument("--" + name.replace("_", "-"), action="store_true", help=help)


def add_values(parser: argparse.ArgumentParser, **helps: tuple[str, str]) -> None:
    """Options of one value, None unless given, in this order: `scene=("PATH", "...")`
    adds `--scene PATH`."""
    for name, (metavar, help) in helps.items():
        parser.add_argument("--" + name.replace("_", "-"), metavar=metavar, help=help)


def add_numbers(parser: argparse.ArgumentParser, **specs: tuple[float, str, str]) -> None:
    """Options of one number with a default, in this order: `time=(0.0, "T", "...")` adds
    `--time T` (default 0.0)."""
    for name, (default, metavar, help) in specs.items():
        option = "--" + name.replace("_", "-")
        parser.add_argument(option, type=float, default=default, metavar=metavar, help=help)


def add_size(parser: argparse.ArgumentParser, what: str) -> None:
    """`--size WxH` (checked by `parse_size` when the command runs)."""
    parser.add_argument(
        "--size", default="1280x720", metavar="WxH", help=f"{what} size (default 1280x720)"
    )


def add_fps(parser: argparse.ArgumentParser) -> None:
    add_numbers(parser, fps=(30.0, "N", "video frames a second (default 30)"))


def parse_size(text: str, least: int = 1) -> tuple[int, int]:
    """(width, height) of a `--size` such as 1280x720, each side `least`..MAX_SIDE pixels."""
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text or "")
    if not m:
        raise UserError(f"--size: found {text!r}, expected WIDTHxHEIGHT such as 1280x720")
    w, h = int(m.group(1)), int(m.group(2))
    if not (least <= w <= MAX_SIDE and least <= h <= MAX_SIDE):
        raise UserError(f"--size: found {w}x{h}, expected each side between {least} and {MAX_SIDE}")
    return w, h


def number(
    option: str, value: float, low: float = 0.0, high: float = math.inf, *, above: bool = True
) -> float:
    """`value` if it is finite, above `low` (`above=False`: at least `low`) and at most
    `high`; else UserError naming the option and the range."""
    if math.isfinite(value) and (value > low if above else value >= low) and value <= high:
        return value
    if not math.isfinite(high):
        where = f"{'>' if above else '>='} {low:g}"
    else:
        where = f"in ({low:g}, {high:g}]" if above else f"from {low:g} to {high:g}"
    raise UserError(f"{option}: found {value:g}, expected a number {where}")
