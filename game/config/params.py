"""What a parameter is: its type, range, step, unit, default, help and panel widget.

Every scene key is declared once, as a dataclass field of `game.config.schema` made with
`param(...)`; `game.config.schema.PARAMS` collects them by path ("simulation.time_scale",
"material.ka"). The loader's bounds, the writer, the edits, the panel and the HUD all read
these records, so a range cannot disagree between them.

Formats are printf-style ("x%.2f") because one string serves Python's `%` (HUD, messages)
and Dear ImGui's sliders.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, fields, replace
from enum import Enum
from typing import Any, TypeVar

T = TypeVar("T")
_META = "swingball.param"


class Kind(Enum):
    """How a value is written in TOML and checked by the loader."""

    NUMBER = "number"
    INTEGER = "integer"
    BOOL = "bool"
    #: One member of `Param.enum`, written as its value.
    CHOICE = "choice"
    #: A list of `Param.size` numbers, each within `lo..hi`.
    VECTOR = "vector"
    #: r, g, b in 0..1.
    COLOR = "color"
    #: A non-zero x, y, z, normalised at load.
    DIRECTION = "direction"
    #: A shipped mesh or texture by name, or a file path (`Param.asset` says which).
    ASSET = "asset"


class Widget(Enum):
    """The editing panel's control for a parameter (NONE: not in the panel)."""

    NONE = "none"
    SLIDER = "slider"
    LOG_SLIDER = "log_slider"
    CHECKBOX = "checkbox"
    COMBO = "combo"
    COLOR = "color"


@dataclass(frozen=True)
class Param:
    """One editable value. `section.key` is its path; numbers are checked against lo..hi."""

    kind: Kind
    default: Any
    lo: float | None = None
    hi: float | None = None
    #: Strictly above zero (said as "> 0" in errors), on top of lo.
    positive: bool = False
    #: One edit step: added (`step`) or multiplied by (`factor`).
    step: float | None = None
    factor: float | None = None
    #: The precision of the value: an edit rounds to `decimals` places, and a scene file
    #: holds the value at `decimals` places where declared, else at `significant` digits
    #: (of a vector's largest component), so saved files stay short (see `written`).
    decimals: int | None = None
    significant: int = 6
    unit: str = ""
    label: str = ""
    help: str = ""
    fmt: str = "%g"
    widget: Widget = Widget.NONE
    #: CHOICE: the Enum type; INTEGER: the values allowed (empty: any in lo..hi).
    enum: type[Enum] | None = None
    choices: tuple[int, ...] = ()
    #: CHOICE: the values `false` and `true` stand for (a key that used to be a boolean,
    #: so files written then still load); empty: booleans are refused.
    booleans: tuple[str, str] | tuple[()] = ()
    #: VECTOR, COLOR, DIRECTION: how many numbers (its default's).
    size: int = 0
    #: ASSET: "mesh" or "texture".
    asset: str = ""
    #: Only on swings of this kind ("pendulum" or "fixed").
    only: str | None = None
    #: Written to scene files; False for view state (debug overlays, pause).
    saved: bool = True
    section: str = ""
    key: str = ""

    @property
    def path(self) -> str:
        return f"{self.section}.{self.key}"

    @property
    def name(self) -> str:
        """What the HUD and panel call it: the label, else the key in words ("ball speed")."""
        return self.label or self.key.replace("_", " ")

    @property
    def bounds(self) -> tuple[float, float]:
        if self.lo is None or self.hi is None:
            raise ValueError(f"{self.path} has no range")
        return self.lo, self.hi

    def clamp(self, value: float) -> float:
        lo, hi = self.bounds
        return lo if value < lo else hi if value > hi else value

    def stepped(self, value: float, steps: float) -> float:
        """`value` moved by `steps` edit steps, held in range and rounded to `decimals`."""
        if self.factor is not None:
            return self.settle(value * self.factor**steps)
        if self.step is not None:
            return self.settle(value + self.step * steps)
        raise ValueError(f"{self.path} has no edit step")

    def settle(self, value: float) -> float:
        """A value as an edit stores it: clamped to the range and rounded."""
        value = self.clamp(value)
        return value if self.decimals is None else self.clamp(round(value, self.decimals))

    def written(self, value: float, scale: float | None = None) -> float:
        """`value` at this parameter's precision, as a scene file holds it: rounded to
        `decimals` places, else to `significant` digits of `scale` (a vector's largest
        component; default the value itself). Its shortest text (`repr`) is then the fewest
        digits that read back to it. A rounding that would leave the range the loader
        accepts (a tiny positive value rounded to zero) keeps the value as it is."""
        if not math.isfinite(value) or value == 0:
            return value
        if self.decimals is not None:
            places = self.decimals
        else:
            size = abs(value if scale is None else scale) or abs(value)
            places = self.significant - 1 - math.floor(math.log10(size))
        out = round(value, places) + 0.0  # no "-0.0"
        return out if self.admits(out) else value

    def admits(self, x: float) -> bool:
        """Whether `x` is a value the loader accepts: finite, in lo..hi where given, > 0 if
        `positive`, and one of `choices` where there are any."""
        if not math.isfinite(x) or (self.positive and x <= 0) or x not in (self.choices or (x,)):
            return False
        return (self.lo is None or x >= self.lo) and (self.hi is None or x <= self.hi)

    def format(self, value: object) -> str:
        return self.fmt % value

    def step_text(self, steps: float) -> str:
        """How one edit step reads in help: "+0.05", "x1.25", "/2"."""
        if self.factor is not None:
            return f"x{self.factor:g}" if steps > 0 else f"/{self.factor:g}"
        if self.step is None:
            raise ValueError(f"{self.path} has no edit step")
        unit = f" {self.unit}" if self.unit == "degrees" else ""
        return f"{self.step * steps:+g}{unit}"


#: The kind of a parameter by its default's type, first match (a bool is also an int).
_INFERRED = ((bool, Kind.BOOL), (Enum, Kind.CHOICE), (int, Kind.INTEGER), (float, Kind.NUMBER))


def param(default: T, kind: Kind | None = None, **spec: Any) -> T:
    """A dataclass field with this default, declaring the key it is read from and written to.

    The kind is inferred from the default for numbers, whole numbers, booleans and enums.
    """
    if kind is None:
        kind = next((k for t, k in _INFERRED if isinstance(default, t)), None)
    if kind is None:
        raise TypeError(f"give the kind of a parameter defaulting to {default!r}")
    if kind is Kind.CHOICE and "enum" not in spec:
        spec["enum"] = type(default)
    if isinstance(default, tuple):  # a vector, colour or direction: as many as its default
        spec.setdefault("size", len(default))
    record = Param(kind=kind, default=default, **spec)
    return field(default=default, metadata={_META: record})


def params_of(cls: type, section: str) -> tuple[Param, ...]:
    """The declared parameters of a config dataclass, in field order, with their paths."""
    return tuple(
        replace(f.metadata[_META], section=section, key=f.name)
        for f in fields(cls)
        if _META in f.metadata
    )


_INDEX = re.compile(r"\[\d+\]")


def table_path(path: str) -> str:
    """The declaring path of a concrete one: "swing[2].material.ka" -> "material.ka",
    "ball.mesh.fit" -> "mesh.fit"."""
    plain = _INDEX.sub("", path)
    key = plain.rsplit(".", 1)[-1]
    return next((f"{table}.{key}" for table in _SHARED_TABLES if f".{table}." in plain), plain)


#: Tables that several sections hold under the same name, declared once.
_SHARED_TABLES = ("material", "mesh")
