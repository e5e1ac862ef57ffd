"""Scene files one to three edits away from the shipped scene, and a small TOML writer.

A mutation is driven by `choose(n) -> 0..n-1`, so the same code serves hypothesis (draws,
which shrink toward index 0, the mildest choice) and plain seeded `random.Random` (the
subprocess spot checks). Most mutants still load, so the commands really run on them.
"""

from __future__ import annotations

import copy
import math
import tomllib
from collections.abc import Callable
from typing import Any

from game import DEFAULT_SCENE

Choose = Callable[[int], int]
NAN = float("nan")
INF = float("inf")

#: Replacement values: in range, at the bounds, just past them, wrong types, huge lists.
EDGE_VALUES: list[Any] = [
    1,
    0.5,
    0,
    -1,
    0.01,
    10,
    30,
    4000,
    179,
    -179,
    89,
    1e-300,
    1e300,
    -1e300,
    NAN,
    INF,
    -INF,
    2**63 - 1,
    -(2**63),
    240,
    4096,
    3.0,
    100.0,
    1000.0,
    True,
    "",
    "pendulum",
    "fixed",
    "x.obj",
    "../../etc/passwd",
    [],
    [1, 2],
    [1, 2, 3],
    [0, 0, 0],
    [NAN, 0, 0],
    [1e300, 0],
    ["a", "b"],
    [0.0] * 5000,
    {},
    {"x": 1},
    [{}],
]

#: Values that are valid for most keys they land on, to push scenes to the edge and run them.
NEAR_VALUES: list[Any] = [
    0.05,
    0.0,
    1.0,
    20.0,
    0.01,
    10.0,
    1e-6,
    99.0,
    [0.0, 0.0],
    [0.01, 0.01, 0.01],
    [1.0, 1.0, 1.0],
    [-0.0, 50.0],
]

UNKNOWN_KEYS = ["radious", "colr", "mass2", "material_", "Ball"]


def default_scene() -> dict[str, Any]:
    return tomllib.loads(DEFAULT_SCENE.read_text(encoding="utf-8"))


def _paths(data: Any, path: tuple = ()) -> list[tuple]:
    """Every key path in `data`: values, tables, arrays of tables and their items."""
    out: list[tuple] = []
    if isinstance(data, dict):
        for key, value in data.items():
            out.append(path + (key,))
            out += _paths(value, path + (key,))
    elif _is_table_array(data):
        for index, item in enumerate(data):
            out.append(path + (index,))
            out += _paths(item, path + (index,))
    return out


def _is_table_array(value: Any) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def _parent(data: Any, path: tuple) -> Any:
    for part in path[:-1]:
        data = data[part]
    return data


def mutate(data: dict[str, Any], choose: Choose) -> dict[str, Any]:
    """1..3 edits of a copy of `data`: replace, delete, add unknown, repeat or empty arrays."""
    data = copy.deepcopy(data)
    for _ in range(1 + choose(3)):
        op = choose(6)
        paths = _paths(data)
        if not paths:
            data["simulation"] = {}
            continue
        path = paths[choose(len(paths))]
        parent = _parent(data, path)
        if op == 0:
            parent[path[-1]] = copy.deepcopy(EDGE_VALUES[choose(len(EDGE_VALUES))])
        elif op == 1:
            parent[path[-1]] = copy.deepcopy(NEAR_VALUES[choose(len(NEAR_VALUES))])
        elif op == 2 and isinstance(parent, dict):
            del parent[path[-1]]
        elif op == 3:
            target = parent[path[-1]] if isinstance(parent[path[-1]], dict) else parent
            if isinstance(target, dict):
                target[UNKNOWN_KEYS[choose(len(UNKNOWN_KEYS))]] = 1.0
        elif op == 4:
            name = ("swing", "light")[choose(2)]
            items = data.get(name)
            if not isinstance(items, list) or not items:
                items = [{}]
            count = (0, 1, 16, 17, 64, 65)[choose(6)]
            data[name] = [copy.deepcopy(items[i % len(items)]) for i in range(count)]
            if not data[name]:
                del data[name]
        else:
            table = ("ball", "floor", "camera", "render", "scene", "simulation")[choose(6)]
            data.pop(table, None)
    return data


def mangle(raw: bytes, choose: Choose) -> bytes:
    """Sometimes cut the file short or splice in bytes that are not UTF-8."""
    op = choose(8)
    if op == 6 and raw:
        return raw[: choose(len(raw))]
    if op == 7:
        at = choose(len(raw) + 1)
        return raw[:at] + b"\xff\xfe\x80" + raw[at:]
    return raw


# -- writing ---------------------------------------------------------------------------------


def value_text(value: Any) -> str:
    """One TOML value (inline tables too), NaN and infinities spelled as TOML does."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(value_text(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {value_text(v)}" for k, v in value.items()) + "}"
    raise TypeError(value)


def to_toml(data: dict[str, Any]) -> str:
    """TOML for nested tables and arrays of tables (enough for scene files)."""
    lines: list[str] = []
    _table(lines, data, "")
    return "\n".join(lines) + "\n"


def _table(lines: list[str], data: dict[str, Any], prefix: str) -> None:
    nested = []
    for key, value in data.items():
        if isinstance(value, dict) and value:
            nested.append((key, value, False))
        elif _is_table_array(value):
            nested.append((key, value, True))
        else:
            lines.append(f"{key} = {value_text(value)}")
    for key, value, array in nested:
        name = f"{prefix}{key}"
        if array:
            for item in value:
                lines += ["", f"[[{name}]]"]
                _table(lines, item, name + ".")
        else:
            lines += ["", f"[{name}]"]
            _table(lines, value, name + ".")
