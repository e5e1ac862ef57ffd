"""A checked view of one TOML table: every read names its key path in any error.

Reading a key marks it used; `finish()` rejects the keys nobody read, with a did-you-mean.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Iterator
from enum import Enum
from pathlib import Path
from typing import Any

from game.assets import SUFFIXES, finders
from game.config.params import Kind, Param
from game.errors import UNKNOWN_KEY, AssetError, ConfigError

MESH_SUFFIXES = SUFFIXES
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".webp")
#: An asset key's file suffixes, shipped names and finder, by `Param.asset`.
ASSETS = {
    "mesh": (MESH_SUFFIXES, finders.MESH_NAMES, finders.find_mesh),
    "texture": (IMAGE_SUFFIXES, finders.TEXTURE_NAMES, finders.find_texture),
}
#: A default that makes a key required ("nothing (the key is missing)" when absent).
REQUIRED: Any = object()


class Table:
    """One table of a TOML document, addressed by its key path (e.g. `swing[2].material`)."""

    def __init__(self, data: dict[str, Any], file: Path, path: str = "") -> None:
        self.data = data
        self.file = file
        self.path = path
        self._used: set[str] = set()

    # -- plumbing -----------------------------------------------------------------------
    def key(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name

    def error(self, name: str, found: object, expected: str) -> ConfigError:
        return ConfigError(self.file, self.key(name), found, expected)

    def has(self, name: str) -> bool:
        return name in self.data

    def value(self, name: str, default: Any = REQUIRED) -> Any:
        """The raw value of a key (marked used); every typed read below starts here, and keys
        that take several forms are read with it."""
        self._used.add(name)
        if name in self.data:
            return self.data[name]
        if default is REQUIRED:
            raise self.error(name, "nothing (the key is missing)", "this required key")
        return default

    def finish(self) -> None:
        """Reject keys that were never read, suggesting the closest known one."""
        for name in self.data:
            if name not in self._used:
                known = ", ".join(sorted(self._used)) or "none"
                expected = f"one of: {known}{did_you_mean(name, self._used)}"
                raise self.error(name, UNKNOWN_KEY, expected)

    # -- values, as their declaration says ---------------------------------------------
    def param(self, p: Param, default: Any) -> Any:
        """The value of key `p.key` (or `default`), checked as `p` declares."""
        if p.kind in (Kind.NUMBER, Kind.INTEGER):
            return self.number(p, default)
        if p.kind is Kind.BOOL:
            return self.boolean(p.key, default)
        if p.kind is Kind.CHOICE:
            return self.choice(p, default)
        if p.kind is Kind.ASSET:
            return self.asset(p, default)
        return self.vector(p, default)  # VECTOR, COLOR or DIRECTION, the kinds left

    def number(self, p: Param, default: Any) -> Any:
        """A finite real number (an integer, kept an int, for `Kind.INTEGER`) in `p`'s range,
        or one of its `choices`."""
        whole = p.kind is Kind.INTEGER
        value = self.value(p.key, default)
        if p.choices:
            what = "one of " + ", ".join(str(c) for c in p.choices)
        else:
            what = "a whole number" if whole else "a finite number"
            what += (" > 0" if p.positive else "") + _bounds(p.lo, p.hi, ">=", "<=") + _unit(p.unit)
        if not _is_number(value) or (whole and not isinstance(value, int)):
            raise self.error(p.key, value, what)
        number = value if whole else float(value)
        if not p.admits(number):
            raise self.error(p.key, number, what)
        return number

    def boolean(self, name: str, default: Any = REQUIRED) -> bool:
        value = self.value(name, default)
        if not isinstance(value, bool):
            raise self.error(name, value, "true or false")
        return value

    def choice(self, p: Param, default: Enum) -> Enum:
        """One member of `p.enum`, written as its value; a key that used to be a boolean
        also takes `false` and `true` (`p.booleans`)."""
        assert p.enum is not None
        if p.booleans and isinstance(self.data.get(p.key), bool):
            return p.enum(p.booleans[int(self.boolean(p.key))])
        choices = tuple(str(m.value) for m in p.enum)
        value = self.value(p.key, str(default.value))
        expected = "one of " + ", ".join(f'"{c}"' for c in choices)
        if isinstance(value, str) and value in choices:
            return p.enum(value)
        close = difflib.get_close_matches(value, choices, n=1) if isinstance(value, str) else []
        if close:
            expected += f' (did you mean "{close[0]}"?)'
        raise self.error(p.key, value, expected)

    def vector(self, p: Param, default: Any) -> tuple[float, ...]:
        """A list of `p.size` finite numbers in `p`'s range; a direction's x, y, z must not
        all be zero, and it is normalised (kept as it is where already unit, so
        save-then-load does not drift)."""
        nonzero = p.kind is Kind.DIRECTION
        value = self.value(p.key, default)
        adjective = " positive" if p.positive else ""
        expected = f"a list of {p.size} finite{adjective} numbers"
        expected += _bounds(p.lo, p.hi, "at least", "at most")
        expected += _unit("x, y, z") + ", not all zero" if nonzero else _unit(p.unit)
        if not isinstance(value, list | tuple) or len(value) != p.size:
            raise self.error(p.key, value, expected)
        if not all(_is_number(v) and p.admits(float(v)) for v in value):
            raise self.error(p.key, value, expected)
        out = tuple(float(v) for v in value)
        if not nonzero:
            return out
        if math.hypot(*out) < 1e-9:
            raise self.error(p.key, value, expected)
        norm = math.sqrt(sum(c * c for c in out))
        if math.isinf(norm):  # squares past the float range ([1e200, -1e200, 0]): not zero
            norm = math.hypot(*out)
        return out if abs(norm - 1.0) < 1e-12 else tuple(c / norm for c in out)

    def asset(self, p: Param, default: Any) -> Path | None:
        """A shipped asset's name or a path relative to the file's folder (`p.asset`: a mesh
        or a texture); `find` resolves either and raises `AssetError` when it cannot."""
        suffixes, shipped, find = ASSETS[p.asset]
        value = self.value(p.key, default)
        if value is None:
            return None
        expected = (
            f"a shipped {p.asset} ({', '.join(sorted(shipped))}) or a path to an existing "
            f"{'/'.join(suffixes)} file (relative to {self.file.parent})"
        )
        if not isinstance(value, str) or not value.strip():
            raise self.error(p.key, value, expected)
        try:
            path = find(value, self.file.parent)
        except AssetError as exc:
            raise self.error(p.key, value, f"{expected}; {exc}") from None
        if path.suffix.lower() not in suffixes:
            raise self.error(p.key, value, expected)
        return path

    # -- nesting ------------------------------------------------------------------------
    def table(self, name: str) -> Table | None:
        """The sub-table `name`, or None where the key is absent."""
        value = self.value(name, None)
        if value is None:
            return None
        if not isinstance(value, dict):
            raise self.error(name, value, "a table")
        return Table(value, self.file, self.key(name))

    def tables(self, name: str, max_count: int) -> Iterator[Table]:
        """An array of at most `max_count` tables (`[[name]]`); errors name items `name[i]`."""
        value = self.value(name, [])
        if not isinstance(value, list) or len(value) > max_count:
            expected = f"an array of tables ([[{name}]]), at most {max_count}"
            found = f"a list of {len(value)} items" if isinstance(value, list) else value
            raise self.error(name, found, expected)
        for index, item in enumerate(value):
            key = self.key(f"{name}[{index}]")
            if not isinstance(item, dict):
                raise ConfigError(self.file, key, item, "a table")
            yield Table(item, self.file, key)


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """The hint "; did you mean 'x'?" naming the known name closest to `name`, or "" if none
    is close."""
    close = difflib.get_close_matches(name, list(known), n=1)
    return f"; did you mean '{close[0]}'?" if close else ""


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _bounds(minimum: float | None, maximum: float | None, at_least: str, at_most: str) -> str:
    """How an error says a range: " in lo..hi", or one bound in the words given."""
    if minimum is not None and maximum is not None:
        return f" in {minimum:g}..{maximum:g}"
    if minimum is not None:
        return f" {at_least} {minimum:g}"
    return "" if maximum is None else f" {at_most} {maximum:g}"


def _unit(unit: str) -> str:
    return f" ({unit})" if unit else ""
