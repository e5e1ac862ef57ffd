"""One module per subcommand: `add_arguments(parser)` and `run(args) -> int`.

The options several commands share are added and checked here, so they read and fail alike.
"""

from __future__ import annotations

import argparse
import math
import re
from typing import Any

from game.errors import UserError

#: The largest image or window side accepted (pixels).
MAX_SIDE = 8192


def add_options(parser: argparse.ArgumentParser, **options: str | dict[str, Any]) -> None:
    """Options in this order, each named by its attribute (`no_vsync` adds `--no-vsync`): a
    string is an on/off flag's help, a dict the rest of `add_argument`'s arguments."""
    for name, spec in options.items():
        more = {"action": "store_true", "help": spec} if isinstance(spec, str) else spec
        parser.add_argument("--" + name.replace("_", "-"), **more)


def value(metavar: str, help: str, **more: Any) -> dict[str, Any]:
    """An option of one value, None unless given (or `default=`), for `add_options`."""
    return {"metavar": metavar, "help": help, **more}


def float_option(default: float, metavar: str, help: str) -> dict[str, Any]:
    """An option of one number, `default` unless given, for `add_options`."""
    return value(metavar, help, type=float, default=default)


def size_option(what: str) -> dict[str, Any]:
    """`--size WxH` (checked by `parse_size` when the command runs)."""
    return value("WxH", f"{what} size (default 1280x720)", default="1280x720")


FPS = float_option(30.0, "N", "video frames a second (default 30)")
#: Longest simulated time a command accepts (seconds): a day.
MAX_SECONDS = 86400.0
#: Highest video frame rate a command accepts (frames a second).
MAX_FPS = 1000.0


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
