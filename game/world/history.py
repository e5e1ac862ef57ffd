"""The undo history: what each edit changed, where the user is in it, where the file was saved.

`History.record` is an `Editor` listener: every `Outcome` with a change to the scene file
(`Change.saved`) becomes an entry, so any action — keys, wheel, drags, panel widgets, file
drops, and actions added later — is undoable without code of its own. Undo puts each
change's old value back in reverse order (`state.put`), redo the new values in order.

Merging: consecutive outcomes of a stepping action, a drag, the wheel or the panel's `set`
that change the same paths make one entry (a slider dragged across its range, a key held
down), until `seal()` (the panel calls it when a slider is let go), a save, an undo or a
different edit. A merged entry whose values came back to where they started is dropped.

Camera moves (orbit, pan, zoom, view reset) are view, not edits: they enter the history only
when the user records a view (`record_view`), as one entry from the previously recorded view.

Dirty means the position differs from the one at the last save or load, so undoing past a
save makes the scene dirty again and redoing back to it makes it clean.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from game.config.actions import ACTIONS, Gesture
from game.config.params import Kind, table_path
from game.config.schema import PARAMS
from game.world import state
from game.world.edits import Outcome, Refused
from game.world.state import LIGHTS, SWINGS, Change
from game.world.world import World

#: Entries kept; older ones are forgotten (the saved state may then be out of reach).
LIMIT = 500
#: Actions that move in the history rather than make an entry.
OWN_ACTIONS = frozenset({"undo", "redo", "record_view"})
_CAMERA = "camera."
View = tuple[Any, Any, Any]


def _merges(action: str) -> bool:
    """Whether consecutive firings of `action` on the same values make one entry."""
    a = ACTIONS.get(action)
    if a is None:
        return False
    return (
        a.repeat
        or a.param is not None
        or a.gesture in (Gesture.DRAG, Gesture.WHEEL)
        or (a.name == "set")
    )


@dataclass
class Entry:
    """One undoable step: its label for the panel and the changes it made."""

    label: str
    changes: tuple[Change, ...]
    #: The saved paths a following edit must change to merge into this entry (None: never).
    merge: tuple[str, ...] | None = None
    #: How many edits were merged into it.
    count: int = 1


@dataclass
class History:
    """Entries, the position (how many are applied) and the position of the last save."""

    entries: list[Entry] = field(default_factory=list)
    position: int = 0
    #: Position at the last save or load; None when that state can no longer be reached.
    saved_at: int | None = 0
    limit: int = LIMIT
    _sealed: bool = field(default=False, repr=False)
    #: The camera at the current position, as far as recorded views go.
    _view: View | None = field(default=None, repr=False)

    # -- questions -------------------------------------------------------------------------
    @property
    def dirty(self) -> bool:
        """Unsaved edits: the scene differs from the one last saved or loaded."""
        return self.saved_at != self.position

    @property
    def can_undo(self) -> bool:
        return self.position > 0

    @property
    def can_redo(self) -> bool:
        return self.position < len(self.entries)

    # -- recording -------------------------------------------------------------------------
    def record(self, world: World, outcome: Outcome) -> None:
        """The editor's listener: make (or merge) an entry for an edit of the scene file."""
        if outcome.action in OWN_ACTIONS:
            return
        saved = [c for c in outcome.changes if c.saved]
        if not saved or all(c.path.startswith(_CAMERA) for c in saved):
            return  # view state, or a camera move the user did not record
        paths = tuple(sorted(c.path for c in saved))
        merge = paths if _merges(outcome.action) and LIGHTS not in paths else None
        label = outcome.message or describe(outcome.changes)
        top = self.entries[-1] if self.entries else None
        if (
            merge is not None
            and top is not None
            and top.merge == merge
            and not self._sealed
            and self.position == len(self.entries)
            and self.saved_at != self.position
        ):
            self._merge_into(top, outcome.changes, label)
            return
        self.push(label, outcome.changes, merge)

    def push(
        self, label: str, changes: tuple[Change, ...], merge: tuple[str, ...] | None = None
    ) -> None:
        """Add an entry after the current position (the redo tail is dropped)."""
        if self.position < len(self.entries):
            del self.entries[self.position :]
            if self.saved_at is not None and self.saved_at > self.position:
                self.saved_at = None
        self.entries.append(Entry(label, tuple(changes), merge))
        self.position += 1
        self._sealed = False
        if len(self.entries) > self.limit:
            del self.entries[0]
            self.position -= 1
            if self.saved_at is not None:
                self.saved_at = self.saved_at - 1 if self.saved_at > 0 else None

    def _merge_into(self, entry: Entry, changes: tuple[Change, ...], label: str) -> None:
        merged = {c.path: c for c in entry.changes}
        for c in changes:
            first = merged.get(c.path)
            merged[c.path] = Change(c.path, c.old if first is None else first.old, c.new)
        kept = tuple(sorted((c for c in merged.values() if c.old != c.new), key=lambda c: c.path))
        if not any(c.saved for c in kept):  # back where it started: no edit left
            self.entries.pop()
            self.position -= 1
            return
        entry.changes, entry.label = kept, label
        entry.count += 1

    def seal(self) -> None:
        """The next edit starts a new entry even if it would merge (a gesture ended)."""
        self._sealed = True

    def record_view(self, world: World) -> str:
        """Make the camera view an entry: undo goes back to the view recorded before it."""
        now = _view(world)
        before = self._view if self._view is not None else _config_view(world)
        if now == before:
            return "this view is already the recorded one"
        keys = ("position", "target", "fov_y")
        changes = tuple(
            Change(_CAMERA + key, old, new)
            for key, old, new in zip(keys, before, now, strict=True)
            if old != new
        )
        self.push("camera view", changes)
        self._view = now
        return "camera view recorded (undo returns to the one before)"

    # -- moving ----------------------------------------------------------------------------
    def undo(self, world: World, count: int = 1) -> str:
        """Undo `count` entries (as many as there are); Refused if there is none."""
        if not self.can_undo:
            raise Refused("nothing to undo")
        done: list[Entry] = []
        start, entry = self.position, self.entries[self.position - 1]
        try:
            while count > 0 and self.position > 0:
                entry = self.entries[self.position - 1]
                for change in reversed(entry.changes):
                    state.put(world, change.path, change.old)
                self.position -= 1
                done.append(entry)
                count -= 1
        except (KeyError, IndexError, ValueError) as exc:  # the perform puts the world back
            self.position = start
            raise Refused(f"cannot undo {entry.label}: {exc}") from None
        self._moved(world, done)
        return "undo: " + _summary(done)

    def redo(self, world: World, count: int = 1) -> str:
        """Redo `count` undone entries (as many as there are); Refused if there is none."""
        if not self.can_redo:
            raise Refused("nothing to redo")
        done: list[Entry] = []
        start, entry = self.position, self.entries[self.position]
        try:
            while count > 0 and self.position < len(self.entries):
                entry = self.entries[self.position]
                for change in entry.changes:
                    state.put(world, change.path, change.new)
                self.position += 1
                done.append(entry)
                count -= 1
        except (KeyError, IndexError, ValueError) as exc:  # the perform puts the world back
            self.position = start
            raise Refused(f"cannot redo {entry.label}: {exc}") from None
        self._moved(world, done)
        return "redo: " + _summary(done)

    def _moved(self, world: World, done: list[Entry]) -> None:
        self._sealed = True
        if any(c.path.startswith(_CAMERA) for e in done for c in e.changes):
            self._view = _view(world)

    # -- the file --------------------------------------------------------------------------
    def mark_saved(self) -> None:
        """The scene was saved as it is now: clean here, dirty anywhere else."""
        self.saved_at = self.position
        self._sealed = True

    def clear(self, world: World) -> None:
        """A scene was loaded: nothing to undo, clean, its camera the recorded view."""
        self.entries.clear()
        self.position, self.saved_at, self._sealed = 0, 0, False
        self._view = _view(world)


def _view(world: World) -> View:
    c = world.camera
    return (c.position, c.target, c.fov_y)


def _config_view(world: World) -> View:
    c = world.config.camera
    return (c.position, c.target, c.fov_y)


def _summary(entries: list[Entry]) -> str:
    if len(entries) == 1:
        return entries[0].label
    return f"{len(entries)} edits"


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
