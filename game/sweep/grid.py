"""A sweep's grid: `--vary KEY=SPEC` parsed, checked against the schema, and its points.

KEY is a scene path of a physics number: "simulation.step_hz", "ball.mass",
"swing[2].rod_length", "swing[*].damping" (every swing that has the key), or one component
of a vector, "ball.velocity[0]", "swing[3].mount[1]". SPEC is LO:HI:N (N values evenly
spaced, both ends included), LO:HI:N:log (evenly spaced in log: 60:960:5:log is 60, 120,
240, 480, 960) or a list a,b,c. Every value is checked against the key's declared range
(`game.config.schema`); whole-number keys take whole numbers only. A point is the scene with
its values put in (`apply`), checked again by the scene loader (`check_points`), so a
combination the loader would refuse (a corner radius over half the board) is refused here.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from game.config.loader import load_scene
from game.config.params import Kind, Param
from game.config.schema import SceneConfig, SwingConfig, param_at
from game.config.writer import scene_to_toml
from game.errors import ConfigError, UserError

#: Keys a sweep cannot vary: they do not change the physics of an offline run.
NOT_PHYSICS = frozenset({"simulation.time_scale", "simulation.max_substeps"})
_KEY = re.compile(r"^(simulation|ball|floor|swing\[(\d+|\*)\])\.([a-z_]+)(?:\[(\d+)\])?$")
_FORMS = "LO:HI:N, LO:HI:N:log or a list a,b,c"


@dataclass(frozen=True)
class Axis:
    """One varied key and its values, in sweep order."""

    key: str
    values: tuple[float, ...]
    param: Param
    #: The owner ("simulation", "ball", "floor", "swing") and, for swings, which ones.
    owner: str
    swings: tuple[int, ...]
    attribute: str
    #: For a vector key: which component.
    component: int | None


def parse_vary(text: str, scene: SceneConfig, most: int | None = None) -> Axis:
    """One `--vary KEY=SPEC`; UserError naming the key and what is allowed (and, given
    `most`, for a LO:HI:N of more than `most` values, before they are made)."""
    key, sep, spec = text.partition("=")
    key, spec = key.strip(), spec.strip()
    if not sep or not key or not spec:
        raise UserError(f"--vary: found {text!r}, expected KEY={_FORMS}")
    axis = _resolve(key, scene)
    return replace(axis, values=_values(key, spec, axis.param, most))


def _resolve(key: str, scene: SceneConfig) -> Axis:
    """The key's axis (its values still to come)."""
    match = _KEY.fullmatch(key)
    if match is None:
        raise UserError(
            f"--vary: {key}: unknown key, expected a physics number by its scene path "
            '("simulation.step_hz", "ball.mass", "swing[2].rod_length", "swing[*].damping", '
            '"ball.velocity[0]")'
        )
    section, index, attribute, comp = match.groups()
    owner = "swing" if section.startswith("swing") else section
    path = f"{owner}.{attribute}"
    try:
        param = param_at(path)
    except KeyError:
        raise UserError(f"--vary: {key}: unknown key (no {path} in a scene file)") from None
    if path in NOT_PHYSICS or param.kind not in (Kind.NUMBER, Kind.INTEGER, Kind.VECTOR):
        raise UserError(
            f"--vary: {key}: not a physics number a sweep can vary (numbers of simulation, "
            "ball, swing[i] and floor only)"
        )
    component = None if comp is None else int(comp)
    if param.kind is not Kind.VECTOR:
        if component is not None:
            raise UserError(f"--vary: {key}: {path} is a number, not a vector")
    elif component is None:
        raise UserError(
            f"--vary: {key}: a vector of {param.size} ({param.unit}), expected one "
            f"component, {key}[0] .. {key}[{param.size - 1}]"
        )
    elif component >= param.size:
        raise UserError(f"--vary: {key}: no component {comp}, expected 0 .. {param.size - 1}")
    swings: tuple[int, ...] = ()
    if owner in ("ball", "floor") and getattr(scene, owner) is None:
        raise UserError(f"--vary: {key}: the scene has no {owner}")
    if owner == "swing":
        having = tuple(
            i for i, s in enumerate(scene.swings) if param.only is None or s.kind == param.only
        )
        if index == "*":
            swings = having
            if not swings:
                raise UserError(f"--vary: {key}: no swing of the scene has {attribute}")
        else:
            i = int(index)
            if i >= len(scene.swings):
                raise UserError(
                    f"--vary: {key}: the scene has {len(scene.swings)} swings, "
                    f"expected swing[0] .. swing[{len(scene.swings) - 1}]"
                )
            if i not in having:
                raise UserError(
                    f"--vary: {key}: swing[{i}] is {scene.swings[i].kind}, which has no "
                    f"{attribute} (only a {param.only} swing has)"
                )
            swings = (i,)
    return Axis(key, (), param, owner, swings, attribute, component)


def limits_text(p: Param) -> str:
    """The declared range as an error says it: "30 .. 4000 Hz", "> 0 .. 100 m"."""
    lo = "> 0" if p.positive and (p.lo is None or p.lo <= 0.0) else f"{p.lo:g}"
    if p.lo is None and not p.positive:
        lo = "-inf"
    hi = "inf" if p.hi is None else f"{p.hi:g}"
    unit = f" ({p.unit})" if p.kind is Kind.VECTOR else (f" {p.unit}" if p.unit else "")
    return f"{lo} .. {hi}{unit}"


def _number(key: str, word: str) -> float:
    try:
        value = float(word)
    except ValueError:
        raise UserError(f"--vary: {key}: found {word!r}, expected a number ({_FORMS})") from None
    if not math.isfinite(value):
        raise UserError(f"--vary: {key}: found {word!r}, expected a finite number")
    return value


def _values(key: str, spec: str, p: Param, most: int | None = None) -> tuple[float, ...]:
    if ":" in spec:
        parts = spec.split(":")
        log = len(parts) == 4 and parts[3].strip() == "log"
        if len(parts) not in (3, 4) or (len(parts) == 4 and not log):
            raise UserError(f"--vary: {key}: found {spec!r}, expected {_FORMS}")
        lo, hi = _number(key, parts[0]), _number(key, parts[1])
        try:
            n = int(parts[2])
        except ValueError:
            raise UserError(
                f"--vary: {key}: found N = {parts[2]!r}, expected a whole number of values"
            ) from None
        if n < 1 or (n == 1 and lo != hi):
            raise UserError(f"--vary: {key}: found N = {n}, expected 2 or more (1 if LO = HI)")
        if most is not None and n > most:
            raise UserError(
                f"--vary: {key}: found N = {n}, more than --max-runs {most}; "
                "add --yes to run them all"
            )
        if log and (lo <= 0.0 or hi <= 0.0):
            raise UserError(f"--vary: {key}: a log range needs LO and HI above 0")
        a, b = (math.log10(lo), math.log10(hi)) if log else (lo, hi)
        spaced = [a + (b - a) * k / max(n - 1, 1) for k in range(n)]
        # each to 12 significant digits: 0.1, not 0.10000000000000002
        values = [float(f"{10.0**v if log else v:.12g}") for v in spaced]
        values[0], values[-1] = lo, hi
    else:
        values = [_number(key, w.strip()) for w in spec.split(",")]
    if p.kind is Kind.INTEGER:
        rounded = [round(v) for v in values]
        if ":" not in spec and any(r != v for r, v in zip(rounded, values, strict=True)):
            raise UserError(f"--vary: {key}: found {spec!r}, expected whole numbers")
        values = [float(v) for v in dict.fromkeys(rounded)]
    if len(set(values)) != len(values):
        raise UserError(f"--vary: {key}: found {spec!r}, expected distinct values")
    for v in values:
        if not p.admits(v):
            raise UserError(f"--vary: {key}: {v:g} is outside the declared range {limits_text(p)}")
    return tuple(values)


def check_axes(axes: list[Axis]) -> None:
    """No key varied twice (nor a swing's key both one by one and by swing[*])."""
    seen: dict[tuple[str, int | None, int | None], str] = {}
    for axis in axes:
        for t in axis.swings or (None,):  # a swing key's axis has at least one swing
            slot = (f"{axis.owner}.{axis.attribute}", t, axis.component)
            if slot in seen:
                raise UserError(f"--vary: {axis.key}: varied twice (also as {seen[slot]})")
            seen[slot] = axis.key


def points(axes: list[Axis]) -> list[tuple[float, ...]]:
    """Every combination, the last axis fastest."""
    return list(itertools.product(*(a.values for a in axes)))


def count(axes: list[Axis]) -> int:
    return math.prod(len(a.values) for a in axes)


def _put(holder: Any, axis: Axis, value: float) -> Any:
    """`holder` (a config dataclass) with the axis' attribute set to `value`."""
    v: Any = int(value) if axis.param.kind is Kind.INTEGER else float(value)
    if axis.component is not None:
        old = list(getattr(holder, axis.attribute))
        old[axis.component] = float(value)
        v = tuple(old)
    return replace(holder, **{axis.attribute: v})


def apply(scene: SceneConfig, axes: list[Axis], values: tuple[float, ...]) -> SceneConfig:
    """The scene with every axis' value put in."""
    for axis, value in zip(axes, values, strict=True):
        if axis.owner != "swing":
            scene = replace(scene, **{axis.owner: _put(getattr(scene, axis.owner), axis, value)})
            continue
        swings: list[SwingConfig] = list(scene.swings)
        for i in axis.swings:
            swings[i] = _put(swings[i], axis, value)
        scene = replace(scene, swings=tuple(swings))
    return scene


def check_points(scene: SceneConfig, axes: list[Axis], source: Path) -> None:
    """Every point's scene read back by the loader (every cross-key rule applied), once per
    distinct combination of the values that land in one table (the loader's rules across
    keys are within a table: a swing's corner radius against its thickness), so a grid of
    step rate x ball mass loads one scene per mass, not per point; UserError naming the
    first point the loader refuses."""
    owners = dict.fromkeys(a.owner for a in axes)
    tables = [[i for i, a in enumerate(axes) if a.owner == o] for o in owners]
    seen: set[tuple[int, tuple[float, ...]]] = set()
    for values in points(axes):
        for n, members in enumerate(tables):
            key = (n, tuple(values[i] for i in members))
            if key in seen:
                continue
            part = apply(scene, [axes[i] for i in members], key[1])
            try:
                load_scene(source, raw=scene_to_toml(part, source.parent).encode("utf-8"))
            except ConfigError as exc:
                raise UserError(
                    f"--vary: the point {label(axes, values)} makes a scene the loader "
                    f"refuses: {exc.key}: {exc.expected}"
                ) from None
            seen.add(key)


def label(axes: list[Axis], values: tuple[float, ...]) -> str:
    return ", ".join(f"{a.key}={v:g}" for a, v in zip(axes, values, strict=True))
