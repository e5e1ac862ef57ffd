"""Play a recording (`game.app.recording`) back: the same edits between the same physics steps.

`read_recording` parses and checks a `.swb` file, `scene_for` finds the scene it names and
refuses another program version or a scene whose content changed; `Replay` rebuilds the
world and advances it entry by entry (`advance_to` paces it by the recorded wall clock, for
a window or a video). Nothing here needs GL: a headless check is physics and edits only.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pymunk

from game import __version__
from game.app.document import editing
from game.app.recording import BY_CHANGES, FORMAT, VERSION, decode, sha256
from game.config.loader import load_scene
from game.errors import UserError
from game.systems.physics import PhysicsSystem
from game.world import state
from game.world.build import build_world
from game.world.components import HudMode, Requests
from game.world.digest import state_hash
from game.world.edits import Refused


@dataclass
class Recording:
    path: Path
    header: dict[str, Any]
    #: (line number, entry) for every line after the header, the "end" line last.
    entries: list[tuple[int, dict[str, Any]]] = field(default_factory=list)

    @property
    def end(self) -> dict[str, Any]:
        end: dict[str, Any] = self.entries[-1][1]["end"]  # checked when the file was read
        return end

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
    lines = text.splitlines()
    entries: list[tuple[int, dict[str, Any]]] = []
    for number, line in enumerate(lines, 1):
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
    return Recording(path, head, entries)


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
    path = Path(scene if scene is not None else str(recorded.get("path", ""))).expanduser()
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise UserError(
            f"{where}: the recorded scene {path} cannot be read ({exc.strerror or exc}); "
            "give it with --scene PATH"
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
        #: (line, whether the state matched) at each recorded checkpoint (scene loads).
        self.checks: list[tuple[int, bool]] = []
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
                self._span = (self.wall, max(self.wall, float(entry.get("wall", self.wall))))
            elif "do" in entry and entry["do"] in BY_CHANGES:
                for path, value in entry["put"]:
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
                if "hash" in entry:
                    self.checks.append((number, entry["hash"] == state_hash(world)))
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
        except (KeyError, TypeError, ValueError) as exc:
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

    @property
    def diverged_at(self) -> int | None:
        """The first checkpoint line whose state differed, if any."""
        return next((line for line, ok in self.checks if not ok), None)

    def verdict(self) -> tuple[bool, str, str]:
        """(matches, recorded hash, replayed hash), after the replay reached the end; a
        checkpoint that differed on the way makes it not match either."""
        recorded = str(self.rec.end.get("hash", ""))
        end_steps = self.rec.end.get("steps")
        if end_steps is not None and end_steps != self.steps:
            raise UserError(f"{self.rec.path}: recorded {end_steps} steps, replayed {self.steps}")
        replayed = state_hash(self.world)
        return replayed == recorded and self.diverged_at is None, recorded, replayed
