"""Size and orientation as the loader's API: fit (stretch/uniform), up (y/z/auto), rotate."""

from __future__ import annotations

import numpy as np
import pytest
from meshcheck import CORPUS, normals_agree, signed_volume

from game import assets
from game.assets.mesh import caster_mesh, load_mesh
from game.assets.placement import Fit, Placement, Up, fit_scale


def _extent(m) -> np.ndarray:
    return (m.bounds[1] - m.bounds[0]).astype(np.float64)


def test_the_default_is_what_the_loader_always_did() -> None:
    """Stretch each axis to the size and keep the file's axes: today's callers (and the
    shipped meshes' renders) are unchanged."""
    assert Placement() == Placement(Fit.STRETCH, Up.Y, (0.0, 0.0, 0.0))
    tower = load_mesh(CORPUS / "tower.stl", (1.0, 2.0, 3.0))
    np.testing.assert_allclose(_extent(tower), (1.0, 2.0, 3.0), rtol=1e-6)
    plain = load_mesh(assets.BALL_MESH, (0.2, 0.2, 0.2))
    assert load_mesh(assets.BALL_MESH, (0.2, 0.2, 0.2), placement=Placement()) is plain


def test_uniform_fit_keeps_proportions_inside_the_size() -> None:
    raw = _extent(load_mesh(CORPUS / "tower.stl"))
    m = load_mesh(CORPUS / "tower.stl", (1.0, 1.0, 1.0), placement=Placement(fit=Fit.UNIFORM))
    got = _extent(m)
    assert got.max() == pytest.approx(1.0, rel=1e-6)  # the largest extent fills the box
    np.testing.assert_allclose(got / got.max(), raw / raw.max(), rtol=1e-5)
    # Inside a box flatter than the shape, the tightest axis decides.
    flat = load_mesh(CORPUS / "tower.stl", (4.0, 4.0, 0.5), placement=Placement(fit=Fit.UNIFORM))
    assert _extent(flat)[2] == pytest.approx(0.5, rel=1e-6)
    assert np.all(_extent(flat) <= np.array([4.0, 4.0, 0.5]) * (1 + 1e-6))


def test_fit_scale_leaves_flat_axes_flat() -> None:
    flat = np.array([2.0, 0.0, 1.0])
    np.testing.assert_allclose(fit_scale(flat, (1.0, 1.0, 1.0), Fit.STRETCH), (0.5, 1.0, 1.0))
    np.testing.assert_allclose(fit_scale(flat, (1.0, 1.0, 1.0), Fit.UNIFORM), (0.5, 0.5, 0.5))
    np.testing.assert_allclose(fit_scale(flat, None, Fit.UNIFORM), (1.0, 1.0, 1.0))


def test_z_up_files_stand_up() -> None:
    """The tower is 2.2 tall along the file's z and 1.0 wide: z-up makes it tall along y."""
    lying = _extent(load_mesh(CORPUS / "tower.stl"))
    np.testing.assert_allclose(lying, (1.0, 1.0, 2.2), rtol=1e-3)
    for up in (Up.Z, Up.AUTO):
        m = load_mesh(CORPUS / "tower.stl", placement=Placement(up=up))
        np.testing.assert_allclose(_extent(m), (1.0, 2.2, 1.0), rtol=1e-3)
        top = m.positions[np.argmax(m.positions[:, 1])]
        np.testing.assert_allclose(top[[0, 2]], 0.0, atol=1e-6)  # the knob's tip is on top
        assert m.closed and signed_volume(m) > 0 and np.all(normals_agree(m))
    three = load_mesh(CORPUS / "tower.3mf", placement=Placement(up=Up.AUTO))
    np.testing.assert_allclose(
        _extent(three) / _extent(three)[1], (1 / 2.2, 1.0, 1 / 2.2), rtol=1e-3
    )


def test_auto_up_leaves_y_up_formats_alone() -> None:
    for name in ("monkey.obj", "two_parts.glb", "inside_out.ply"):
        a = load_mesh(CORPUS / name)
        b = load_mesh(CORPUS / name, placement=Placement(up=Up.AUTO))
        np.testing.assert_array_equal(a.positions, b.positions)


def test_rotation_turns_positions_and_normals() -> None:
    """A quarter turn about y takes +x to -z and +z to +x (counter-clockwise seen from +y).
    parts.obj: a square facing +z at x 0..1, a triangle at x 2..3."""
    turned = load_mesh(CORPUS / "parts.obj", placement=Placement(rotate=(0.0, 90.0, 0.0)))
    square, triangle = (turned.indices[p.first : p.first + p.count] for p in turned.parts)
    assert turned.positions[triangle][..., 2].mean() < turned.positions[square][..., 2].mean()
    np.testing.assert_allclose(turned.normals[square.reshape(-1)], [[1.0, 0.0, 0.0]] * 6, atol=1e-6)
    np.testing.assert_allclose(_extent(turned), (0.0, 1.0, 3.0), atol=1e-6)
    sized = load_mesh(
        CORPUS / "blender_box.obj", (3.0, 1.0, 2.0), placement=Placement(rotate=(0.0, 30.0, 0.0))
    )
    np.testing.assert_allclose(_extent(sized), (3.0, 1.0, 2.0), rtol=1e-6)  # fitted after
    assert np.all(normals_agree(sized)) and signed_volume(sized) > 0
    m = load_mesh(CORPUS / "tower.stl", placement=Placement(rotate=(0.0, 0.0, 90.0)))
    np.testing.assert_allclose(_extent(m), (1.0, 1.0, 2.2), rtol=1e-3)  # about its own axis
    m = load_mesh(CORPUS / "tower.stl", placement=Placement(rotate=(-90.0, 0.0, 0.0)))
    np.testing.assert_allclose(_extent(m), (1.0, 2.2, 1.0), rtol=1e-3)  # same as up = z


def test_the_caster_follows_the_placement() -> None:
    p = Placement(fit=Fit.UNIFORM, up=Up.AUTO)
    full = load_mesh(CORPUS / "tower.stl", (0.5, 0.5, 0.5), placement=p)
    low = caster_mesh(CORPUS / "tower.stl", (0.5, 0.5, 0.5), placement=p)
    np.testing.assert_allclose(low.bounds[0], full.bounds[0], atol=1e-6)
    np.testing.assert_allclose(low.bounds[1], full.bounds[1], atol=1e-6)


def test_placements_are_checked_values() -> None:
    with pytest.raises(TypeError):
        Placement(fit="uniform")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="three finite angles"):
        Placement(rotate=(0.0, float("nan"), 0.0))
    with pytest.raises(ValueError, match="three finite angles"):
        Placement(rotate=(0.0, 1.0))  # type: ignore[arg-type]
    assert Placement(rotate=(0, 90, 0)).rotate == (0.0, 90.0, 0.0)
    assert hash(Placement(rotate=(0, 90, 0))) == hash(Placement(rotate=(0.0, 90.0, 0.0)))
    assert Fit("uniform") is Fit.UNIFORM and Up("z") is Up.Z  # config strings map 1:1
