"""The undo history: the scene document after each edit, where the user is, what was saved.

A document is the scene the world would save (`build.world_to_config`: the frozen tables the
world holds, shared, not copied) with the camera view last recorded. `History.record` is an
`Editor` listener: every outcome that changes the document appends it, so any action — keys,
wheel, drags, panel widgets, file drops, and actions added later — is undoable without code
of its own. Undo and redo put the world at another document: the paths where the two
documents differ (`changes`) are put into the world (`state.put`), and each entity follows
from the value put at its path; the selection an entry's edit made is put back with it.

Merging: consecutive outcomes of a stepping action, a drag, the wheel or the panel's `set`
that change the same paths make one entry (a slider dragged across its range, a key held
down), until `seal()` (the panel calls it when a slider is let go), a save, an undo or a
different edit. A merged entry whose document came back to the one before it is dropped.

Camera moves (orbit, pan, zoom, view reset) are view, not edits: the document's camera is
the view recorded last (`record_view`), so a move enters the history only when recorded.

Dirty means the document differs from the one last saved or loaded: undoing past a save
makes the scene dirty again, redoing back to it (or editing back to it) makes it clean.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from game.config.actions import ACTIONS, Gesture
from game.config.params import Kind, table_path
from game.config.schema import PARAMS, CameraConfig, SceneConfig
from game.world import state
from game.world.build import world_to_config
from game.world.components import Selection, Target
from game.world.edits import Outcome, Refused
from game.world.state import LIGHTS, SWINGS, Change
from game.world.world import World

#: Entries kept; older ones are forgotten (the saved state may then be out of reach).
LIMIT = 500
#: Actions that move in the history rather than make an entry.
OWN_ACTIONS = frozenset({"undo", "redo", "record_view"})


@dataclass(frozen=True)
class Snapshot:
    """The document at one place in the history, and the entity each of its swings is (so
    an undone removal brings the same entity back, and the others keep their motion)."""

    scene: SceneConfig
    swing_ids: tuple[int, ...]


def snapshot(world: World, view: CameraConfig) -> Snapshot:
    """The world's document with the camera `view` (its tables the world's, shared)."""
    return Snapshot(world_to_config(world, view), tuple(e.id for e in world.swings))


def changes(a: Snapshot, b: Snapshot) -> list[tuple[str, Any]]:
    """The paths and values that make document `a` into `b`, by path: `state.diff` of the
    two documents' values (a changed light count is one "lights" value, and so on)."""
    found = state.diff(state.values(a.scene, a.swing_ids), state.values(b.scene, b.swing_ids))
    return [(c.path, c.new) for c in found]


def _merges(action: str) -> bool:
    """Whether consecutive firings of `action` on the same values make one entry."""
    a = ACTIONS.get(action)
    dragged = a is not None and a.gesture in (Gesture.DRAG, Gesture.WHEEL)
    return a is not None and (a.repeat or a.param is not None or dragged or a.name == "set")


@dataclass
class Entry:
    """One undoable step: its label for the panel, the document after it, the paths it
    changed, whether a following edit of the same paths merges into it."""

    label: str
    document: Snapshot
    paths: tuple[str, ...]
    merges: bool = False
    #: How many edits were merged into it.
    count: int = 1
    #: What the edit changed of the view (the selection it made: an added swing or light is
    #: selected), put back with it so an undone addition leaves the selection as it was.
    view: tuple[Change, ...] = ()


@dataclass
class History:
    """The document as loaded and after each entry, the position (how many entries are
    applied) and the document last saved or loaded."""

    entries: list[Entry] = field(default_factory=list)
    position: int = 0
    #: The document before the first entry kept (as loaded, until entries are forgotten).
    base: Snapshot | None = None
    #: The scene last saved or loaded (its camera the view recorded then).
    saved: SceneConfig | None = None
    _sealed: bool = field(default=False, repr=False)

    # -- questions -------------------------------------------------------------------------
    def at(self, position: int) -> Snapshot:
        """The document at `position` (0: before the first entry kept)."""
        assert self.base is not None, "clear(world) first"
        return self.entries[position - 1].document if position else self.base

    @property
    def document(self) -> Snapshot:
        """The document where the user is."""
        return self.at(self.position)

    @property
    def dirty(self) -> bool:
        """Unsaved edits: the document differs from the one last saved or loaded."""
        return self.base is not None and self.document.scene != self.saved

    @property
    def saved_at(self) -> int | None:
        """The position whose document was saved (the current one first), None when none
        kept is."""
        here = [self.position, *range(len(self.entries) + 1)]
        return next((i for i in here if self.at(i).scene == self.saved), None)

    @property
    def can_undo(self) -> bool:
        return self.position > 0

    @property
    def can_redo(self) -> bool:
        return self.position < len(self.entries)

    # -- recording -------------------------------------------------------------------------
    def record(self, world: World, outcome: Outcome) -> None:
        """The editor's listener: make (or merge) an entry for an edit of the document."""
        if outcome.action in OWN_ACTIONS:
            return
        if self.base is None:  # never cleared: the history starts here
            self.clear(world)
        now = self.document
        after = snapshot(world, now.scene.camera)
        paths = tuple(path for path, _ in changes(now, after))
        if not paths:
            return  # view state, or a camera move the user did not record
        merges = _merges(outcome.action) and LIGHTS not in paths
        view = tuple(c for c in outcome.changes if not c.saved)
        label = outcome.message or describe(outcome.changes)
        top = self.entries[-1] if self.entries and self.position == len(self.entries) else None
        if merges and not self._sealed and top is not None and top.merges and top.paths == paths:
            if after.scene == self.at(self.position - 1).scene:  # back where it started
                self.entries.pop()
                self.position -= 1
            else:
                top.document, top.label, top.count = after, label, top.count + 1
                top.view = _merged(top.view, view)
            return
        self.push(Entry(label, after, paths, merges, view=view))

    def push(self, entry: Entry) -> None:
        """Add an entry after the current position (the redo tail is dropped)."""
        del self.entries[self.position :]
        self.entries.append(entry)
        self.position += 1
        self._sealed = False
        if len(self.entries) > LIMIT:
            self.base = self.entries.pop(0).document
            self.position -= 1

    def seal(self) -> None:
        """The next edit starts a new entry even if it would merge (a gesture ended)."""
        self._sealed = True

    def record_view(self, world: World) -> str:
        """Make the camera view an entry: undo goes back to the view recorded before it."""
        if self.base is None:
            self.clear(world)
        now = self.document
        c = world.camera
        view = replace(now.scene.camera, position=c.position, target=c.target, fov_y=c.cfg.fov_y)
        if view == now.scene.camera:
            return "this view is already the recorded one"
        after = Snapshot(replace(now.scene, camera=view), now.swing_ids)
        self.push(Entry("camera view", after, tuple(path for path, _ in changes(now, after))))
        return "camera view recorded (undo returns to the one before)"

    # -- moving ----------------------------------------------------------------------------
    def undo(self, world: World, count: int = 1) -> str:
        """Undo `count` entries (as many as there are); Refused if there is none."""
        return self._move(world, max(self.position - count, 0), "undo")

    def redo(self, world: World, count: int = 1) -> str:
        """Redo `count` undone entries (as many as there are); Refused if there is none."""
        return self._move(world, min(self.position + count, len(self.entries)), "redo")

    def _move(self, world: World, target: int, verb: str) -> str:
        """Put the world at the document of `target` (the paths where it differs from the
        one here): "undo: " or "redo: " and the label of the entries passed; Refused when
        `target` is here (nothing to undo or redo)."""
        if target == self.position:
            raise Refused(f"nothing to {verb}")
        back = target < self.position
        passed = self.entries[min(self.position, target) : max(self.position, target)]
        first = passed[-1] if back else passed[0]
        views = [c for e in passed for c in e.view]  # undone last first
        try:
            for path, value in changes(self.document, self.at(target)):
                state.put(world, path, value)
            for change in reversed(views) if back else views:
                state.put(world, change.path, change.old if back else change.new)
            _keep_swing_selected(world)
        except (KeyError, IndexError, ValueError) as exc:  # the perform puts the world back
            raise Refused(f"cannot {verb} {first.label}: {exc}") from None
        self.position, self._sealed = target, True
        return f"{verb}: " + (first.label if len(passed) == 1 else f"{len(passed)} edits")

    # -- the file --------------------------------------------------------------------------
    def mark_saved(self) -> None:
        """The scene was saved as it is now: clean here, dirty anywhere else."""
        if self.base is not None:
            self.saved = self.document.scene
        self._sealed = True

    def clear(self, world: World) -> None:
        """A scene was loaded: nothing to undo, clean, its camera the recorded view."""
        c = world.camera
        follow = world.config.camera.follow
        view = replace(c.cfg, position=c.position, target=c.target, follow=follow)
        self.entries.clear()
        self.position, self._sealed = 0, False
        self.base = snapshot(world, view)
        self.saved = self.base.scene


def _keep_swing_selected(world: World) -> None:
    """A selected swing the undo or redo took away: the last one is selected instead (the
    ball when none is left), as removing it would."""
    sel, left = world.ui.selected, len(world.swings)
    if sel.target is Target.SWING and sel.index >= left:
        world.ui.selected = Selection.swing(left - 1) if left else Selection(Target.BALL)


def _merged(first: tuple[Change, ...], then: tuple[Change, ...]) -> tuple[Change, ...]:
    """The view changes of two edits as one: each path from its first old to its last new."""
    out = {c.path: c for c in first}
    for c in then:
        out[c.path] = Change(c.path, out[c.path].old if c.path in out else c.old, c.new)
    return tuple(c for c in out.values() if c.old != c.new)


def describe(changes: tuple[Change, ...]) -> str:
    """A short label for changes no message describes (panel widgets): 'path = value'."""
    saved = [c for c in changes if c.saved]
    if not saved:
        return "edit"
    first = saved[0]
    more = f" (+{len(saved) - 1})" if len(saved) > 1 else ""
    if first.path in (LIGHTS, SWINGS):
        return f"{first.path} {len(first.old)} -> {len(first.new)}"
    return f"{first.path}{more} = {_value_text(first.path, first.new)}"


def _value_text(path: str, value: Any) -> str:
    p = PARAMS.get(table_path(path))
    if p is not None and p.kind is Kind.NUMBER and isinstance(value, float):
        return p.format(value)
    if isinstance(value, tuple) and all(isinstance(v, float) for v in value):
        return "(" + ", ".join(f"{v:.3g}" for v in value) + ")"
    if hasattr(value, "value"):  # an enum
        return str(value.value)
    if hasattr(value, "name") and hasattr(value, "suffix"):  # a path
        return str(value.name)
    return str(value)
