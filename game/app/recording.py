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

Played back: `read_recording` parses and checks a `.swb` file, `scene_for` finds the scene it
names and refuses another program version or a scene whose content changed; `Replay`
rebuilds the world and advances it entry by entry (`advance_to` paces it by the recorded
wall clock, for a window or a video). Nothing here needs GL: a headless check is physics
and edits only.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from collections.abc import Callable
from enum import Enum
from pathlib import Path
from typing import Any

import pymunk

from game import __version__
from game.app.document import editing
from game.assets.placement import Fit, Up
from game.config.loader import load_scene
from game.config.schema import BoardCollider, Look, ShadingMode, SwingKind
from game.config.writer import atomic_write
from game.errors import UserError
from game.systems.physics import PhysicsSystem
from game.world import state
from game.world.build import build_world
from game.world.components import Answer, HudMode, Prompt, Requests, Selection, Target
from game.world.digest import state_hash
from game.world.edits import Assign, Outcome, Refused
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
            if not isinstance(data["fields"], dict):
                raise ValueError(f"a {data['$type']!r} whose fields are not an object")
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

    def __init__(self, path: Path, scene: Path, data: bytes, clock: Callable[[], float]) -> None:
        self.path = Path(path).expanduser().resolve()
        _check_writable(self.path)
        self.clock = clock
        self.start = clock()
        self.lines: list[dict[str, Any]] = [header(scene, data)]
        self.steps = 0
        self.problem: str | None = None
        self.finished = False

    def ran(self, steps: int) -> None:
        """A physics update ran `steps` steps (merged into the last run if nothing came between)."""
        if "run" not in self.lines[-1]:
            self.lines.append({"run": 0})
        self.lines[-1]["run"] += steps
        self.lines[-1]["wall"] = round(self.clock() - self.start, 6)
        self.steps += steps

    def on_outcome(self, world: World, outcome: Outcome) -> None:
        """The editor's listener: one line for the edit."""
        if self.problem is not None:
            return
        try:
            if outcome.action in BY_CHANGES:
                what = {"put": [[c.path, encode(c.new)] for c in outcome.changes]}
            else:
                what = {"value": encode(outcome.value)}
            self.lines.append({"do": outcome.action, **what, "at": self.steps})
        except TypeError as exc:
            self.problem = f"recording stopped at '{outcome.action}': {exc}"

    def loaded(self, scene: Path, data: bytes, before: World) -> None:
        """The world `before` is being replaced by the scene `data` read from `scene`; its
        state hash is kept, so a replay is checked there too (not only at the end)."""
        entry = {"path": str(scene), "sha256": sha256(data), "text": data.decode("utf-8")}
        self.lines.append({"load": entry, "at": self.steps, "hash": state_hash(before)})

    def finish(self, world: World) -> Path:
        """Write the recording with its final state hash; UserError if it cannot be written."""
        self.finished = True
        if self.problem is not None:
            raise UserError(f"{self.path}: {self.problem}")
        wall = round(self.clock() - self.start, 6)
        end = {"end": {"steps": self.steps, "wall": wall, "hash": state_hash(world)}}
        text = "".join(json.dumps(line, ensure_ascii=False) + "\n" for line in [*self.lines, end])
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
    folder = next(p for p in path.parents if p.exists())  # `path` is absolute: "/" exists
    if not folder.is_dir() or not os.access(folder, os.W_OK):
        raise UserError(f"--record {path}: cannot write there ({folder} is not a writable folder)")


@dataclasses.dataclass
class Recording:
    path: Path
    header: dict[str, Any]
    #: (line number, entry) for every line after the header, the "end" line last.
    entries: list[tuple[int, dict[str, Any]]]
    #: The last entry's "end": the steps, wall time and state hash the session ended with.
    end: dict[str, Any]

    @property
    def wall(self) -> float:
        return float(self.end.get("wall", 0.0))


def read_recording(path: Path | str) -> Recording:
    """Parse a recording; UserError (one line: file, line, what is wrong) if it is not one."""
    path = Path(path).expanduser()
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UserError(f"{path}: no such recording") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: cannot read the recording ({exc})") from None
    entries: list[tuple[int, dict[str, Any]]] = []
    for number, line in enumerate(text.splitlines(), 1):
        try:
            entry = json.loads(line)
        except json.JSONDecodeError as exc:
            raise UserError(f"{path}:{number}: not a recording line ({exc.msg})") from None
        if not isinstance(entry, dict):
            raise UserError(f"{path}:{number}: not a recording line (expected an object)")
        entries.append((number, entry))
    if not entries or entries[0][1].get("format") != FORMAT:
        raise UserError(f"{path}: not a SwingBall recording (no '{FORMAT}' header line)")
    head = entries.pop(0)[1]
    if head.get("version") != VERSION:
        raise UserError(
            f"{path}: recording format {head.get('version')!r}, this program reads {VERSION}"
        )
    if not entries or "end" not in entries[-1][1]:
        raise UserError(f"{path}: the recording has no end line (the session did not finish)")
    if not isinstance(entries[-1][1]["end"], dict):
        raise UserError(
            f"{path}:{entries[-1][0]}: a malformed end line (expected "
            '{"end": {"steps": ..., "wall": ..., "hash": ...}})'
        )
    return Recording(path, head, entries, entries[-1][1]["end"])


def scene_for(rec: Recording, scene: Path | str | None = None) -> tuple[Path, bytes]:
    """The recorded scene's path and bytes (or `scene`'s, which must have the same content);
    UserError if the program version, the physics engine or the scene's content differ."""
    head, where = rec.header, rec.path
    if head.get("program") != __version__:
        raise UserError(
            f"{where}: recorded by swingball {head.get('program')}, this is {__version__}; "
            "replay it with that version"
        )
    if head.get("pymunk") != pymunk.version:
        raise UserError(
            f"{where}: recorded with pymunk {head.get('pymunk')}, this has {pymunk.version}; "
            "the physics would not repeat exactly"
        )
    recorded = head.get("scene") or {}
    if not isinstance(recorded, dict):
        raise UserError(
            f"{where}:1: a malformed header (its scene is {recorded!r}, expected "
            '{"path": ..., "sha256": ...})'
        )
    path = Path(scene if scene is not None else str(recorded.get("path", ""))).expanduser()
    try:
        data = path.read_bytes()
    except OSError as exc:
        why = exc.strerror or exc
        if scene is not None:  # the one given, not the recorded one: no hint to give it
            raise UserError(f"{where}: the scene {path} cannot be read ({why})") from None
        raise UserError(
            f"{where}: the recorded scene {path} cannot be read ({why}); give it with --scene PATH"
        ) from None
    if sha256(data) != recorded.get("sha256"):
        raise UserError(
            f"{where}: the scene {path} is not the one recorded (its content changed: "
            f"sha256 {sha256(data)[:12]}..., recorded {str(recorded.get('sha256'))[:12]}...)"
        )
    return path.resolve(), data


class Replay:
    """A recording played back on a fresh world, entry by entry."""

    def __init__(self, rec: Recording, scene: Path, data: bytes) -> None:
        self.rec = rec
        self.history, self.editor = editing(Path("replay_not_saved.toml"))
        self._start(scene, data)
        #: The first recorded checkpoint (a scene load) whose state differed: its line.
        self.diverged_at: int | None = None
        self.index = 0
        self.steps = 0
        self.edits = 0
        self.wall = 0.0
        #: Steps of the current run entry still to take, and its wall interval.
        self._left = 0
        self._span = (0.0, 0.0)
        self._total = 0

    def _start(self, scene: Path, data: bytes) -> None:
        """A fresh world from the scene's bytes (its physics, an empty history), HUD off."""
        self.world = build_world(load_scene(scene, data))
        self.world.ui.hud = HudMode.OFF
        self.physics = PhysicsSystem(self.world)
        self.history.clear(self.world)

    def _fail(self, number: int, text: str) -> UserError:
        return UserError(f"{self.rec.path}:{number}: {text}")

    def _apply(self, number: int, entry: dict[str, Any]) -> None:
        """Apply one edit, undo/redo or load entry; a run entry is started, not finished."""
        world = self.world
        at = entry.get("at")
        if at is not None and at != self.steps:
            raise self._fail(number, f"recorded at step {at}, reached at step {self.steps}")
        try:
            if "run" in entry:
                self._left = self._total = int(entry["run"])
                end = self.rec.end.get("steps")
                if isinstance(end, int) and self.steps + self._total > end:
                    raise UserError(
                        f"a run of {entry['run']!r} steps, past the recorded end ({end})"
                    )
                self._span = (self.wall, max(self.wall, float(entry.get("wall", self.wall))))
            elif "do" in entry and entry["do"] in BY_CHANGES:
                for path, value in entry["put"]:
                    if not isinstance(path, str):
                        raise ValueError(f"a change to {path!r}, expected a key path")
                    state.put(world, path, decode(value))
                self.edits += 1
            elif "do" in entry:
                self.editor.perform(world, entry["do"], decode(entry.get("value")))
                # What the app would serve (files, quitting) is not served here: only the
                # physics' requests stay.
                req = world.requests
                world.requests = Requests(reset=req.reset, steps=req.steps)
                self.edits += 1
            elif "load" in entry:
                if "hash" in entry and entry["hash"] != state_hash(world):
                    self.diverged_at = self.diverged_at or number
                load = entry["load"]
                self._start(Path(load["path"]), str(load["text"]).encode("utf-8"))
            else:
                raise self._fail(number, f"an entry with keys {sorted(entry)}")
        except Refused as refusal:
            raise self._fail(
                number, f"the recorded '{entry['do']}' was refused on replay: {refusal.message}"
            ) from None
        except UserError as exc:
            raise self._fail(number, str(exc)) from None
        except (KeyError, TypeError, ValueError, OverflowError) as exc:
            raise self._fail(number, f"a malformed entry ({exc!s})") from None

    def _take(self, steps: int) -> None:
        self.physics.update(self.world, 0.0, steps)
        self._left -= steps
        self.steps += steps

    def advance_to(self, wall: float | None = None) -> bool:
        """Replay up to recorded wall time `wall` (None: to the end); False once at the end.

        A run entry that spans `wall` is split: its steps are spread evenly over its wall
        interval (splitting a run changes nothing, since nothing happens between its steps).
        """
        entries = self.rec.entries
        while True:
            if self._left > 0:
                w0, w1 = self._span
                if wall is not None and wall < w1 and w1 > w0:
                    due = int(self._total * max(0.0, wall - w0) / (w1 - w0))
                    ahead = due - (self._total - self._left)
                    if ahead > 0:
                        self._take(ahead)
                    self.wall = max(self.wall, wall)
                    return True
                self._take(self._left)
                self.wall = w1
            if self.index >= len(entries) - 1:
                return False
            number, entry = entries[self.index]
            self.index += 1
            self._apply(number, entry)
            if "run" in entry and self._left == 0:  # an update of no steps still serves
                self.physics.update(self.world, 0.0, 0)
                self.wall = self._span[1]

    def verdict(self) -> tuple[bool, str, str]:
        """(matches, recorded hash, replayed hash), after the replay reached the end; a
        checkpoint that differed on the way makes it not match either."""
        recorded = str(self.rec.end.get("hash", ""))
        end_steps = self.rec.end.get("steps")
        if end_steps is not None and end_steps != self.steps:
            raise UserError(f"{self.rec.path}: recorded {end_steps} steps, replayed {self.steps}")
        replayed = state_hash(self.world)
        return replayed == recorded and self.diverged_at is None, recorded, replayed
