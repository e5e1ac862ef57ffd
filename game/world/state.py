"""The world's editable values, addressed by scene-key paths: read, write, snapshot, diff.

A path is the key path a scene file and its loader errors use ("simulation.time_scale",
"swing[2].material.ka", "light[0].power", "scene.background", "camera.position"), or a path
of view state that is not saved ("render.physics_debug", "clock.paused", "ui.selected").
A path names a section (a config dataclass, or a plain one of view state) and a key: an edit
of a frozen section replaces it (`dataclasses.replace`). "lights" is the whole light list,
as a tuple of `(direction, power, color)`: adding or removing a light changes it as one
value; "swings" likewise is the whole chain, one row a swing: `(entity id, *its file table's
values in field order)`, a mesh or material table a tuple of its own (plain tuples: cheap to
snapshot, and JSON-able for a recording). A swing's own layout keys ("swing[1].mount",
"swing[1].tilt" in degrees, ...) are addressed one by one; writing one bumps
`World.revision`, so the physics rebuilds the space.

`snapshot` and `diff` are how `game.world.edits.Editor` reports what an edit changed, and
`put(world, change.path, change.old)` undoes a change.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from operator import itemgetter
from typing import TYPE_CHECKING, Any, TypeVar

from game.config.params import table_path
from game.config.schema import (
    ARRAYS,
    PARAMS,
    SECTIONS,
    LightConfig,
    RenderView,
    SceneConfig,
    SwingConfig,
    section_params,
)
from game.world.build import swing_entity, update_swing
from game.world.components import Entity, SwingBody, UiState
from game.world.world import World

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

T = TypeVar("T", bound="DataclassInstance")

_SIMULATION_KEYS = tuple(p.key for p in section_params("simulation"))
_SCENE_KEYS = tuple(p.key for p in section_params("scene"))
_RENDER_KEYS = tuple(p.key for p in section_params("render"))
_VIEW_KEYS = tuple(f.name for f in fields(RenderView))
#: The camera's pose, set on it in place (the rig moves it every frame); its other keys are
#: its table's (`Camera.cfg`).
POSE_KEYS = ("position", "target")
_CAMERA_KEYS = tuple(p.key for p in section_params("camera") if p.key not in POSE_KEYS)
_MATERIAL_KEYS = tuple(p.key for p in section_params("material"))
_LIGHT_KEYS = tuple(p.key for p in section_params("light"))
_UI_KEYS = tuple(f.name for f in fields(UiState) if f.name != "messages")
LIGHTS = "lights"
SWINGS = "swings"
#: The key names of each table a document holds.
_KEYS = {cls: tuple(f.name for f in fields(cls)) for cls in SECTIONS.values()}
#: A swing's layout keys the app edits (its kind, collider and mesh are not edited in place).
SWING_KEYS = tuple(p.key for p in section_params("swing") if p.key not in ("kind", "collider"))
#: A "swings" row's entity id, kind, collider and mesh: what a swing's keys cannot change
#: one by one (another of them makes the chain one change).
_SHAPE = itemgetter(
    0, *(1 + i for i, f in enumerate(fields(SwingConfig)) if f.name in ("kind", "collider", "mesh"))
)


@dataclass(frozen=True)
class Change:
    """One value an edit changed: where, what it was, what it is now."""

    path: str
    old: Any
    new: Any

    @property
    def saved(self) -> bool:
        """Whether the value belongs to the scene file (undo-worthy), not to the view."""
        if self.path in (LIGHTS, SWINGS):
            return True
        param = PARAMS.get(table_path(self.path))
        return param is not None and param.saved


Slot = tuple[Any, str | int, tuple[str, ...]]


def _sections(world: World) -> list[tuple[str, Slot]]:
    """Every editable section: (its path, (the object holding it, its attribute name or list
    index there, its keys)); a path's keys may lie in more than one (the camera's)."""
    out: list[tuple[str, Slot]] = [
        ("simulation", (world, "simulation", _SIMULATION_KEYS)),
        ("render", (world, "render", _RENDER_KEYS)),
        ("render", (world, "view", _VIEW_KEYS)),
        ("scene", (world, "scene", _SCENE_KEYS)),
        ("camera", (world, "camera", POSE_KEYS)),
        ("camera", (world.camera, "cfg", _CAMERA_KEYS)),
        ("ui", (world, "ui", _UI_KEYS)),
        ("clock", (world, "clock", ("paused",))),
    ]
    if world.ball is not None:
        out.append(("ball.material", (world.ball, "material", _MATERIAL_KEYS)))
    for i, swing in enumerate(world.swings):
        out.append((f"swing[{i}]", (swing.swing, "cfg", SWING_KEYS)))
        out.append((f"swing[{i}].material", (swing, "material", _MATERIAL_KEYS)))
    if world.floor is not None:
        out.append(("floor.material", (world.floor, "material", _MATERIAL_KEYS)))
    out += [(f"light[{i}]", (world.lights, i, _LIGHT_KEYS)) for i in range(len(world.lights))]
    return out


def _slot(world: World, path: str) -> tuple[Any, str | int, str]:
    """(the object holding a path's section, the section's name or index in it, the key);
    KeyError for no such path."""
    owner, _, key = path.rpartition(".")
    for section, (parent, name, keys) in _sections(world):
        if section == owner and key in keys:
            return parent, name, key
    raise KeyError(path)


def _section(parent: Any, name: str | int) -> Any:
    return parent[name] if isinstance(name, int) else getattr(parent, name)


def row(table: Any) -> tuple[Any, ...]:
    """A table's values in field order, a nested table (a mesh, a material) a tuple of its
    own."""
    values = (getattr(table, name) for name in _KEYS[type(table)])
    return tuple(row(v) if type(v) in _KEYS else v for v in values)


def table(cls: type[T], values: Sequence[Any]) -> T:
    """The table `row` made `values` from (a nested table's class is the schema's section
    of its field's name)."""
    items = zip(fields(cls), values, strict=True)
    return cls(**{f.name: _nested(f.name, v) for f, v in items})


def _nested(name: str, value: Any) -> Any:
    return table(SECTIONS[name], value) if name in SECTIONS and value is not None else value


def swing_row(entity_id: int, cfg: SwingConfig) -> tuple[Any, ...]:
    """One row of a "swings" value: the entity id, then the table's `row`."""
    return (entity_id, *row(cfg))


def swing_chain(world: World) -> tuple[tuple[Any, ...], ...]:
    """The value of "swings": one row per swing, in travel order (the material the
    entity's)."""
    return tuple(swing_row(e.id, e.swing.cfg) for e in world.swings if e.swing is not None)


def get(world: World, path: str) -> Any:
    """The value at `path`."""
    if path == LIGHTS:
        return tuple(map(row, world.lights))
    if path == SWINGS:
        return swing_chain(world)
    parent, name, key = _slot(world, path)
    return getattr(_section(parent, name), key)


def put(world: World, path: str, value: Any) -> None:
    """Set the value at `path` (the caller has checked it; see `Editor.perform`)."""
    if path == LIGHTS:
        world.replace_lights([table(LightConfig, values) for values in value])
        return
    if path == SWINGS:  # (entity id, file table) of every row
        set_chain(world, [(int(i), table(SwingConfig, values)) for i, *values in value])
        return
    parent, name, key = _slot(world, path)
    if isinstance(parent, SwingBody):  # a layout: the body is derived again, the space rebuilt
        entity = next(e for e in world.swings if e.swing is parent)
        update_swing(entity, replace(parent.cfg, **{key: value}))
        world.revision += 1
        return
    section = _section(parent, name)  # a plain one is set in place, a frozen one replaced
    if not section.__dataclass_params__.frozen:
        setattr(section, key, value)
    elif isinstance(name, int):
        parent[name] = replace(section, **{key: value})
    else:
        setattr(parent, name, replace(section, **{key: value}))


def set_chain(world: World, tables: Sequence[tuple[int, SwingConfig]]) -> None:
    """Make the chain these (entity id, table)s: an entity whose id is listed keeps its
    motion and takes the listed table; the others are made afresh (at their start angle) or
    removed."""
    by_id = {e.id: e for e in world.swings}
    swings: list[Entity] = []
    for entity_id, cfg in tables:
        entity = by_id.get(entity_id)
        if entity is None or entity.swing is None or entity.swing.cfg.kind != cfg.kind:
            entity = swing_entity(entity_id, cfg)
        else:
            update_swing(entity, cfg)
        swings.append(entity)
    world.replace_swings(swings)


def snapshot(world: World) -> dict[str, Any]:
    """Every editable value by path (values are immutable: tuples, numbers, enums, paths)."""
    out = {
        f"{owner}.{key}": getattr(section, key)
        for owner, (parent, name, keys) in _sections(world)
        for section in (_section(parent, name),)
        for key in keys
    }
    return out | {LIGHTS: get(world, LIGHTS), SWINGS: swing_chain(world)}


def values(scene: SceneConfig, swing_ids: Sequence[int]) -> dict[str, Any]:
    """Every value of a document by path, key by key (a material's too), and "lights" and
    "swings" (the swings the entities `swing_ids`) whole: what `diff` compares documents by."""
    out: dict[str, Any] = {
        LIGHTS: tuple(map(row, scene.lights)),
        SWINGS: tuple(map(swing_row, swing_ids, scene.swings)),
    }
    for f in fields(scene):
        value = getattr(scene, f.name)
        if f.name in ARRAYS:  # one table an item: "swing[2]", "light[0]"
            for i, item in enumerate(value):
                _leaves(f"{ARRAYS[f.name][0]}[{i}]", item, out)
        else:
            _leaves(f.name, value, out)
    return out


def _leaves(path: str, value: Any, out: dict[str, Any]) -> None:
    names = _KEYS.get(type(value))
    if names is None:
        out[path] = value
        return
    for name in names:
        _leaves(f"{path}.{name}", getattr(value, name), out)


def diff(before: dict[str, Any], after: dict[str, Any]) -> tuple[Change, ...]:
    """What changed between two snapshots (or two documents' `values`); a changed light
    count is one "lights" change, a changed chain (a swing added, removed, or given another
    kind, collider or mesh) one "swings" change."""
    resized = {
        LIGHTS: len(before[LIGHTS]) != len(after[LIGHTS]),
        SWINGS: list(map(_SHAPE, before[SWINGS])) != list(map(_SHAPE, after[SWINGS])),
    }
    out = []
    for path in after.keys() | before.keys():
        old, new = before.get(path), after.get(path)
        if old == new:
            continue
        whole = LIGHTS if path.startswith("light") else SWINGS if path.startswith("swing") else None
        # A resized list is one change of the whole, else its items change one by one.
        if whole is None or resized[whole] == (path == whole):
            out.append(Change(path, old, new))
    return tuple(sorted(out, key=lambda c: c.path))


def restore(world: World, before: dict[str, Any]) -> None:
    """Put back every value that differs from the snapshot `before`."""
    for change in diff(before, snapshot(world)):
        put(world, change.path, change.old)
