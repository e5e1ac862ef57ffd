"""Property-based scene fuzzing: any file either loads or fails with one specific message.

Generated scenes mix valid keys with wrong types, missing and unknown keys, NaN/inf, zero,
negative and huge values, empty and enormous lists, non-UTF-8 bytes and truncated TOML.
"""

from __future__ import annotations

import math
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from game.config import load_scene
from game.config.schema import SceneConfig
from game.errors import ConfigError

KNOWN_KEYS = {
    "simulation": ["gravity", "step_hz", "max_substeps", "iterations", "time_scale"],
    "ball": ["radius", "mass", "friction", "elasticity", "position", "velocity"],
    "swing": ["kind", "mount", "rod_length", "angle", "damping", "drive", "board",
              "corner_radius", "tilt", "mass", "friction", "elasticity", "center"],
    "light": ["direction", "power", "color"],
    "camera": ["position", "target", "fov_y"],
    "floor": ["y", "size"],
    "scene": ["background", "ambient"],
    "render": ["shading", "shadows", "shadow_map_size", "pcf", "render_scale"],
}

NUMBERS = st.one_of(
    st.sampled_from([0, -1, 1, 0.5, 1e300, -1e300, 1e-300, 240, 4096]),
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
)


def _toml_value(value: object) -> str:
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
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(value)


VALUES = st.one_of(
    NUMBERS,
    st.booleans(),
    st.sampled_from(["pendulum", "fixed", "phong", "flat", "gouraud", "", "x.obj", "nope"]),
    st.lists(NUMBERS, min_size=0, max_size=5),
    st.lists(st.booleans(), min_size=2, max_size=3),
    st.just([0.0] * 5000),
)


@st.composite
def scene_text(draw: st.DrawFn) -> bytes:
    lines: list[str] = []
    for table in draw(st.lists(st.sampled_from(sorted(KNOWN_KEYS) + ["bogus"]), max_size=6)):
        array = table in ("swing", "light") and draw(st.booleans())
        lines.append(f"[[{table}]]" if array else f"[{table}]")
        keys = KNOWN_KEYS.get(table, ["whatever"])
        for _ in range(draw(st.integers(0, 6))):
            key = draw(st.one_of(st.sampled_from(keys), st.sampled_from(["radious", "colr"])))
            lines.append(f"{key} = {_toml_value(draw(VALUES))}")
    data = "\n".join(lines).encode("utf-8")
    mangle = draw(st.sampled_from(["none", "none", "truncate", "bytes"]))
    if mangle == "truncate" and data:
        data = data[: draw(st.integers(0, len(data) - 1))]
    elif mangle == "bytes":
        data += draw(st.binary(min_size=1, max_size=8))
    return data


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=scene_text())
def test_any_scene_loads_or_fails_with_a_specific_message(tmp_path: Path, data: bytes) -> None:
    path = tmp_path / "fuzz.toml"
    path.write_bytes(data)
    try:
        cfg = load_scene(path)
    except ConfigError as exc:
        message = str(exc)
        assert message.startswith(str(path) + ": ")
        assert "expected" in message and "\n" not in message
        assert len(message) < 1000
    else:
        assert isinstance(cfg, SceneConfig)
