"""Session recordings (`.swb`): what `swingball play --record` writes and `replay` reads.

A recording is JSON Lines (UTF-8), one object a line, in the order things happened:

    {"format": "swingball-recording", "version": 1, "program": "0.1.0", "pymunk": "7.1.0",
     "scene": {"path": "/abs/scene.toml", "sha256": "..."}}
    {"run": 12, "wall": 0.051}         physics updates that ran 12 fixed steps in all
    {"do": "ka_up", "value": null, "at": 12}          an edit, through Editor.perform
    {"do": "undo", "put": [["ball.material.ka", 0.2]], "at": 40}   undo/redo: its changes
    {"load": {"path": "...", "sha256": "...", "text": "..."}, "at": 96, "hash": "..."}
                                        a scene (re)loaded; hash: the state it replaced
    {"end": {"steps": 480, "wall": 2.0, "hash": "..."}}

Physics advances in whole fixed steps, so a session is exact when every edit is placed
between the same steps: "run" entries count the steps of the app's physics updates
(consecutive updates with nothing between them are summed), and every edit sits between the
updates it happened between. `at` (steps so far) and `wall` (seconds since the start) are
for reading and pacing; `end.hash` is `game.world.digest.state_hash` of the final world,
and a load's `hash` that of the world it replaced (a replay is checked at both).
Undo and redo are replayed by the values they put back, so a replay does not depend on how
the history merged entries. A mid-session load carries the file's text, so a replay does
not depend on later versions of the file.

Values are JSON with tags for what JSON lacks: arrays are tuples, `{"$path": ...}` a path,
`{"$enum": "Target", "value": "ball"}` an enum, `{"$type": "Assign", "fields": {...}}` a
dataclass. `register` adds a type (a new action's value) to the ones a recording can hold.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import time
from collections.abc import Callable
from enum import Enum
from pathlib import Path
from typing import Any

import pymunk

from game import __version__
from game.assets.placement import Fit, Up
from game.config.schema import BoardCollider, Look, ShadingMode, SwingKind
from game.config.writer import atomic_write
from game.errors import UserError
from game.world.components import Answer, Prompt, Selection, Target
from game.world.digest import state_hash
from game.world.edits import Assign, Outcome
from game.world.grab import Grab, Held
from game.world.world import World

FORMAT = "swingball-recording"
VERSION = 1
#: Actions replayed by the changes they made, not by performing them again.
BY_CHANGES = frozenset({"undo", "redo"})

_TYPES: dict[str, type] = {}


def register(cls: type) -> type:
    """Let recordings hold values of this Enum or dataclass (by its class name)."""
    if not (issubclass(cls, Enum) or dataclasses.is_dataclass(cls)):
        raise TypeError(f"{cls.__name__}: only enums and dataclasses can be recorded")
    _TYPES[cls.__name__] = cls
    return cls


for _cls in (Assign, Selection, Target, ShadingMode, SwingKind, Answer, Prompt, Grab, Held):
    register(_cls)
for _kind in (BoardCollider, Look, Fit, Up):  # in the rows of an undone swing_add
    register(_kind)


def encode(value: Any) -> Any:
    """A JSON-ready form of an action's value (TypeError for a type no recording holds)."""
    if value is None or isinstance(value, bool | int | float):
        return value
    if isinstance(value, Enum):
        return {"$enum": _registered(value, "an"), "value": value.value}
    if isinstance(value, str):
        return value
    if isinstance(value, Path):
        return {"$path": str(value)}
    if isinstance(value, tuple | list):
        return [encode(v) for v in value]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: encode(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {"$type": _registered(value, "a"), "fields": fields}
    raise TypeError(f"cannot record a value of type {type(value).__name__}")


def _registered(value: object, article: str) -> str:
    """The name of the value's type, if recordings may hold it (TypeError if not)."""
    name = type(value).__name__
    if _TYPES.get(name) is not type(value):
        raise TypeError(f"cannot record {article} {name} (register it)")
    return name


def decode(data: Any) -> Any:
    """The value `encode` made `data` from (ValueError for an unknown tag or type)."""
    if isinstance(data, list):
        return tuple(decode(v) for v in data)
    if isinstance(data, dict):
        if "$path" in data:
            return Path(data["$path"])
        if "$enum" in data:
            return _type(data["$enum"])(data["value"])
        if "$type" in data:
            fields = {k: decode(v) for k, v in data["fields"].items()}
            return _type(data["$type"])(**fields)
        raise ValueError(f"an object with keys {sorted(data)}")
    return data


def _type(name: str) -> Any:
    cls = _TYPES.get(name)
    if cls is None:
        raise ValueError(f"a value of unknown type {name!r}")
    return cls


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def header(scene: Path, data: bytes) -> dict[str, Any]:
    """The first line: format, program and physics versions, the scene and its hash."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "program": __version__,
        "pymunk": pymunk.version,
        "scene": {"path": str(scene), "sha256": sha256(data)},
    }


class Recorder:
    """Collects a session as it happens and writes it (atomically) when it ends.

    The app calls `ran` after each physics update, `loaded` after replacing its world; the
    editor calls `on_outcome` after every edit. An edit whose value cannot be recorded
    stops the recording (`problem` says why) instead of disturbing the session.
    """

    def __init__(
        self,
        path: Path,
        scene: Path,
        data: bytes,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.path = Path(path).expanduser().resolve()
        _check_writable(self.path)
        self.clock = clock
        self.start = clock()
        self.lines: list[dict[str, Any]] = [header(scene, data)]
        self.steps = 0
        self.problem: str | None = None
        self.finished = False
        self._run_open = False

    def _add(self, entry: dict[str, Any]) -> None:
        self.lines.append(entry)
        self._run_open = False

    def ran(self, steps: int) -> None:
        """A physics update ran `steps` steps (merged into the last run if nothing came between)."""
        wall = round(self.clock() - self.start, 6)
        if self._run_open:
            last = self.lines[-1]
            last["run"] += steps
            last["wall"] = wall
        else:
            self.lines.append({"run": steps, "wall": wall})
            self._run_open = True
        self.steps += steps

    def on_outcome(self, world: World, outcome: Outcome) -> None:
        """The editor's listener: one line for the edit."""
        if self.problem is not None:
            return
        try:
            if outcome.action in BY_CHANGES:
                put = [[c.path, encode(c.new)] for c in outcome.changes]
                self._add({"do": outcome.action, "put": put, "at": self.steps})
            else:
                self._add({"do": outcome.action, "value": encode(outcome.value), "at": self.steps})
        except TypeError as exc:
            self.problem = f"recording stopped at '{outcome.action}': {exc}"

    def loaded(self, scene: Path, data: bytes, before: World) -> None:
        """The world `before` is being replaced by the scene `data` read from `scene`; its
        state hash is kept, so a replay is checked there too (not only at the end)."""
        text = data.decode("utf-8")
        entry = {"path": str(scene), "sha256": sha256(data), "text": text}
        self._add({"load": entry, "at": self.steps, "hash": state_hash(before)})

    def finish(self, world: World) -> Path:
        """Write the recording with its final state hash; UserError if it cannot be written."""
        self.finished = True
        if self.problem is not None:
            raise UserError(f"{self.path}: {self.problem}")
        wall = round(self.clock() - self.start, 6)
        lines = [
            *self.lines,
            {"end": {"steps": self.steps, "wall": wall, "hash": state_hash(world)}},
        ]
        text = "".join(json.dumps(line, ensure_ascii=False) + "\n" for line in lines)
        path = self.path
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write(path, text)
        except OSError as exc:
            raise UserError(f"{path}: cannot write the recording ({exc.strerror or exc})") from None
        return path


def _check_writable(path: Path) -> None:
    """UserError now, not after the session, if the recording could not be written there."""
    if path.is_dir():
        raise UserError(f"--record {path}: is a folder, expected a file name")
    folder = path.parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir() or not os.access(folder, os.W_OK):
        raise UserError(f"--record {path}: cannot write there ({folder} is not a writable folder)")
