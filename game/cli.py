"""Command line: `swingball [play|simulate|render|replay|bench|sweep] ...`.

Each subcommand lives in `game/commands/<name>.py` with `add_arguments(parser)` and
`run(args) -> int`; they are imported only when chosen, so `simulate` never loads GL.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from game import DEFAULT_SCENE, native
from game.errors import UserError

#: Each command's help; its code is the module `game.commands.<name>`.
COMMANDS = {
    "play": "open the interactive window (the default)",
    "simulate": "run the physics alone and export a trajectory",
    "render": "render a still image or a video headless",
    "replay": "play a recorded session back and check its end state",
    "bench": "benchmarks: speed against error",
    "sweep": "run a scene over a grid of parameters: where the physics holds",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="swingball",
        description="A ball rolling across a chain of swinging boards, in real-time 3D.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, help_text in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.add_argument(
            "--config",
            default=str(DEFAULT_SCENE),
            metavar="PATH",
            help=f"scene TOML file (default: {DEFAULT_SCENE.name})",
        )
        module = importlib.import_module(f"game.commands.{name}")
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0].startswith("-") and argv[0] not in ("-h", "--help"):
        argv.insert(0, "play")
    args = build_parser().parse_args(argv)
    try:
        return int(args._module.run(args) or 0)
    except UserError as exc:
        print(f"swingball: {exc}", file=sys.stderr)
        return 2
    except ImportError as exc:  # pyglet loads system libraries (fonts, X11) on first use
        problem = native.explain_import_error(exc)
        if problem is None:
            raise
        print(f"swingball: {problem}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("swingball: interrupted", file=sys.stderr)
        return 130
