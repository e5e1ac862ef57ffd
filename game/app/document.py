"""The scene as a document: its file, unsaved edits, opening, reloading, watching, the guard.

The app serves `world.requests` (save, open, reload, quit, answers) through `Document.serve`.
"Dirty" is the scene document against the one last saved or loaded
(`game.world.history.History.dirty`); the window title shows the file's name and `*` while
dirty. Quitting, opening and reloading with unsaved edits first ask (save / discard /
cancel): the app shows the question as an ImGui modal, or without the panel as a HUD prompt
answered with keys. Watching polls the file's modification time and size twice a second;
a change reloads the scene unless it has unsaved edits (then the HUD says so). A file that
does not load leaves the running scene as it is and puts the loader's one-line error in the
HUD.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import replace
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any

from game.assets import SHIPPED_TEXTURES
from game.assets.image import load_image
from game.config.loader import load_scene, read_bytes
from game.config.writer import save_scene
from game.errors import UserError
from game.world.build import build_world, world_to_config
from game.world.components import Answer, Prompt
from game.world.edits import Editor, Env
from game.world.history import History
from game.world.world import World

if TYPE_CHECKING:
    from game.app.loop import App

#: How often a watched file is looked at (seconds).
WATCH_PERIOD = 0.5
APP_NAME = "SwingBall"
#: The action each key fires while the unsaved-edits question is open in the HUD (fixed
#: keys: they only mean this then).
UNSAVED_KEYS: dict[str, tuple[str, Answer | None]] = {
    **dict.fromkeys(("S", "RETURN", "ENTER"), ("answer", Answer.SAVE)),
    "D": ("answer", Answer.DISCARD),
    **dict.fromkeys(("C", "ESCAPE"), ("back", None)),
}
#: What a loaded scene takes over from the running one's `world.ui`: what the user looks at.
KEPT_ON_LOAD = ("show_panel", "show_help", "hud", "watch", "messages")


class Pending(Enum):
    """What waits for the answer to the unsaved-edits question (as the question says it)."""

    QUIT = "quitting"
    OPEN = "opening"
    RELOAD = "reloading"


def editing(save_path: Path, shots: Callable[[], Path] | None = None) -> tuple[History, Editor]:
    """An undo history and the editor every edit goes through (keys, mouse, panel, drops,
    a replay's entries), recording into it; `shots` names the screenshots."""
    history = History()
    env = Env(list(SHIPPED_TEXTURES), load_image, save_path=save_path, history=history)
    editor = Editor(env if shots is None else replace(env, screenshot_path=shots))
    editor.listeners.append(history.record)
    return history, editor


Stamp = tuple[int, int, int] | None
#: A scene read from a file: its path, the world built from it, the bytes it was read from.
Loaded = tuple[Path, World, bytes]


def stamp(path: Path) -> Stamp:
    """(mtime ns, size, inode) of a file, None if it is not there: cheap to poll."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime_ns, st.st_size, st.st_ino)


class Document:
    """The running scene's file and history, and the requests that concern them: it acts
    on its app (the world, the undo history, the recorder, the HUD's messages, closing)."""

    def __init__(self, app: App) -> None:
        self.app = app
        self.path = app.world.source
        #: The file's `stamp` as the app last read, wrote or polled it, and when (on the
        #: app's clock) to poll it next: at most every WATCH_PERIOD s.
        self._stamp: Stamp = None if self.path is None else stamp(self.path)
        self._due = 0.0
        self.pending: tuple[Pending, Loaded | None] | None = None
        self.saved: list[Path] = []

    @property
    def title(self) -> str:
        """The window title: the scene file's name, `*` while there are unsaved edits."""
        name = self.path.name if self.path is not None else "untitled"
        return f"{name}{' *' if self.app.history.dirty else ''} - {APP_NAME}"

    # -- requests --------------------------------------------------------------------------
    def serve(self) -> None:
        """Serve the file requests of `world.requests` (after the frame was drawn)."""
        req = self.app.world.requests
        if req.save is not None:
            path, req.save = req.save, None
            self.save(path)
        if req.answer is not None:
            answer, req.answer = req.answer, None
            self._answer(answer)
        if req.open is not None:
            path, req.open = req.open, None
            self._guarded(Pending.OPEN, path)
        if req.reload:
            req.reload = False
            self._guarded(Pending.RELOAD, None)
        if req.quit:
            req.quit = False
            self.ask_to_quit()

    def ask_to_quit(self) -> None:
        """Quit now, or ask first if there are unsaved edits."""
        self._guarded(Pending.QUIT, None)

    def _guarded(self, what: Pending, path: Path | None) -> None:
        """Do `what`, asking first over unsaved edits. A scene to open or reload is read
        first: a file that does not load is said at once, with no question."""
        target: Loaded | None = None
        if what is not Pending.QUIT:
            target = self._read(self.path if what is Pending.RELOAD else path)
            if target is None:
                return
        if self.app.history.dirty:
            self.pending = (what, target)
            self.app.world.ui.prompt = Prompt.UNSAVED
        else:
            self._go(what, target)

    def _go(self, what: Pending, target: Loaded | None) -> None:
        self.pending = None
        if what is Pending.QUIT:
            self.app.close()
        elif target is not None:
            self._install(target, "reloaded" if what is Pending.RELOAD else "opened")

    def _answer(self, answer: Answer) -> None:
        pending, self.pending = self.pending, None
        self.app.world.ui.prompt = None
        if pending is None or answer is Answer.CANCEL:
            return
        if answer is Answer.SAVE:
            if not self.save(self.app.editor.env.save_path):
                return  # the save failed (said in the HUD): stay
            if pending[0] is Pending.RELOAD:
                pending = (Pending.RELOAD, self._read(self.path))  # the file as it is now
        self._go(*pending)

    # -- files -----------------------------------------------------------------------------
    def save(self, path: Path) -> bool:
        """Save the scene to `path`; it becomes the document's file. False if it failed."""
        try:
            saved = save_scene(world_to_config(self.app.world), path)
        except UserError as exc:
            self.app.say(str(exc))
            return False
        self.saved.append(saved)
        self.app.history.mark_saved()
        self._follow(saved)
        self.app.say(f"saved scene to {saved}")
        return True

    def _read(self, path: Path | None) -> Loaded | None:
        """The scene in `path` as a fresh world (and the bytes it was built from), or None
        after saying why it cannot be used."""
        if path is None:
            self.app.say("no scene file to reload")
            return None
        path = Path(path).expanduser().resolve()
        try:
            data = read_bytes(path)
            return path, build_world(load_scene(path, data)), data
        except UserError as exc:
            self.app.say(str(exc))
        except Exception as exc:  # noqa: BLE001 - a running app never crashes on a file
            self.app.say(f"{path}: cannot open the scene ({type(exc).__name__}: {exc})")
        return None

    def _install(self, target: Loaded, verb: str) -> None:
        """Swap the loaded world in, keeping what the user was looking at (panel, help)."""
        path, world, data = target
        old = self.app.world
        for name in KEPT_ON_LOAD:
            setattr(world.ui, name, getattr(old.ui, name))
        if self.app.recorder is not None:
            self.app.recorder.loaded(path, data, old)
        self.app.set_world(world)  # the history starts afresh with it
        self._follow(path)
        self.app.say(f"{verb} {path.name}")

    def _follow(self, path: Path) -> None:
        """`path` is now the document's file (title, reload, watch), as it is on disk now."""
        if path != self.path:
            self._due = 0.0  # another file: poll it at once
        self.path = path
        self._stamp = stamp(path)

    # -- each frame ------------------------------------------------------------------------
    def update(self, now: float) -> None:
        """Drop a question that was closed (Esc), and poll a watched file."""
        world = self.app.world
        if self.pending is not None and world.ui.prompt is not Prompt.UNSAVED:
            self.pending = None
        path = self.path
        if not world.ui.watch or path is None or now < self._due:
            return
        self._due = now + WATCH_PERIOD
        current = stamp(path)
        if current == self._stamp:
            return
        self._stamp = current
        if current is None:  # said once: it stays None until the file is back
            self.app.say(f"{path.name} is gone from {path.parent}")
        elif self.app.history.dirty:
            self.app.say(
                f"{path.name} changed on disk; reload (Ctrl+R) to take it "
                "and drop the unsaved edits here"
            )
        elif (target := self._read(path)) is not None:  # else it said why
            self._install(target, "reloaded")

    # -- prompts ---------------------------------------------------------------------------
    def prompt_lines(self) -> list[str]:
        """What the HUD prompt shows for the open question (empty: none)."""
        ui = self.app.world.ui
        if ui.prompt is Prompt.UNSAVED:
            name = self.path.name if self.path is not None else "the scene"
            doing = self.pending[0].value if self.pending is not None else "going on"
            return [
                f"{name} has unsaved edits ({doing} drops them).",
                f"S: save to {self.app.editor.env.save_path.name}   D: discard   Esc: cancel",
            ]
        if ui.prompt is Prompt.OPEN:
            return [f"open scene: {ui.prompt_text}_", "Enter: open   Esc: cancel"]
        return []

    def on_key(self, key: str, fire: Callable[[str, Any], object], typing: bool) -> bool:
        """A key (pyglet's name for it) while a question is open; True if it was taken: all
        keys are, so none fires its binding behind the question. `typing`: the HUD's open
        line takes the keys (there is no panel field to type into)."""
        ui = self.app.world.ui
        if ui.prompt is Prompt.UNSAVED:
            if key in UNSAVED_KEYS:
                fire(*UNSAVED_KEYS[key])
            return True
        if ui.prompt is Prompt.OPEN and typing:
            if key in ("RETURN", "ENTER"):
                fire("open_file", ui.prompt_text)
            elif key == "ESCAPE":
                fire("back", None)
            elif key == "BACKSPACE":
                ui.prompt_text = ui.prompt_text[:-1]
            return True
        return False

    def on_text(self, text: str, typing: bool) -> bool:
        """Typed text while the HUD's open line is shown goes into it."""
        ui = self.app.world.ui
        if ui.prompt is Prompt.OPEN and typing:
            ui.prompt_text += "".join(ch for ch in text if ch.isprintable())
            return True
        return ui.prompt is Prompt.UNSAVED
