"""Property tests: any bytes give a mesh or an AssetError, any board size gives a closed board."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from game.assets.mesh import MeshData, clear_cache, load_mesh, rounded_board
from game.errors import AssetError

SETTINGS = settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)

_number = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=32).map(str),
    st.integers(-5, 5).map(str),
    st.just("x"),
    st.just(""),
)
_index = st.one_of(
    st.integers(-6, 8).map(str),
    st.tuples(st.integers(-3, 8), st.integers(-3, 8)).map("{0[0]}/{0[1]}".format),
    st.integers(1, 6).map(lambda i: f"{i}//{i}"),
    st.just("1/"),
    st.just("//"),
)
_line = st.one_of(
    st.lists(_number, min_size=0, max_size=4).map(lambda xs: "v " + " ".join(xs)),
    st.lists(_number, min_size=0, max_size=3).map(lambda xs: "vt " + " ".join(xs)),
    st.lists(_number, min_size=0, max_size=3).map(lambda xs: "vn " + " ".join(xs)),
    st.lists(_index, min_size=0, max_size=5).map(lambda xs: "f " + " ".join(xs)),
    st.sampled_from(["o thing", "g group", "s off", "usemtl m", "mtllib nope.mtl", "# hi", ""]),
    st.text(max_size=12),
)


@SETTINGS
@given(lines=st.lists(_line, max_size=14))
def test_any_obj_text_loads_or_raises_asset_error(tmp_path, lines) -> None:
    clear_cache()
    path = tmp_path / "fuzz.obj"
    path.write_text("\n".join(lines), encoding="utf-8", errors="replace")
    try:
        m = load_mesh(path, (1.0, 2.0, 3.0))
    except AssetError as exc:
        assert exc.problem and exc.file == str(path)
        return
    assert isinstance(m, MeshData) and m.triangle_count > 0
    assert np.all(np.isfinite(m.positions)) and np.all(np.isfinite(m.uvs))
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-4)
    assert int(m.indices.max()) < len(m.positions)


@SETTINGS
@given(
    data=st.binary(max_size=300), suffix=st.sampled_from([".obj", ".stl", ".ply", ".glb", ".off"])
)
def test_any_bytes_load_or_raise_asset_error(tmp_path, data, suffix) -> None:
    clear_cache()
    path = tmp_path / f"fuzz{suffix}"
    path.write_bytes(data)
    try:
        load_mesh(path)
    except AssetError as exc:
        assert exc.problem


@SETTINGS
@given(
    length=st.floats(0.05, 5),
    thickness=st.floats(0.005, 0.5),
    depth=st.floats(0.05, 3),
    radius=st.floats(0, 1),
)
def test_any_board_size_is_closed_and_exact(length, thickness, depth, radius) -> None:
    size = (length, thickness, depth)
    m = rounded_board(size, radius)
    assert m.closed
    np.testing.assert_allclose(m.positions.max(axis=0) - m.positions.min(axis=0), size, rtol=1e-5)
