"""Write the key and mouse table into README.md between its BEGIN:keys / END:keys markers.

The table comes from the action catalogue and config/keys.toml
(`game.config.keys.markdown_table`), the same rows the help overlay and
`swingball play --list-keys` show. `--check` only compares, exiting 1 when the README is
out of date.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from game.config.keys import load_key_bindings, markdown_table

README = Path(__file__).resolve().parent.parent / "README.md"
#: The README's key table sits between these two lines.
README_BEGIN = "<!-- BEGIN:keys -->"
README_END = "<!-- END:keys -->"


def replace_readme_table(readme: str, table: str) -> str:
    """`readme` with the text between the key-table markers replaced by `table`."""
    head, begin, rest = readme.partition(README_BEGIN)
    body, end, tail = rest.partition(README_END)
    if not begin or not end:
        raise ValueError(f"the README has no {README_BEGIN} ... {README_END} section")
    return f"{head}{begin}\n{table}{end}{tail}"


def readme_table(readme: str) -> str:
    """The text between the key-table markers (without the newline after the first)."""
    _, begin, rest = readme.partition(README_BEGIN)
    body, end, _ = rest.partition(README_END)
    if not begin or not end:
        raise ValueError(f"the README has no {README_BEGIN} ... {README_END} section")
    return body.removeprefix("\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare only; exit 1 if stale")
    args = parser.parse_args(argv)
    text = README.read_text(encoding="utf-8")
    table = markdown_table(load_key_bindings())
    if args.check:
        if readme_table(text) != table:
            print(f"{README}: the key table is out of date; run tools/keys_table.py")
            return 1
        return 0
    README.write_text(replace_readme_table(text, table), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
