"""The key-binding file: the default is complete and resolvable; bad files fail clearly."""

from __future__ import annotations

from pathlib import Path

import pytest

from game import DEFAULT_KEYS
from game.config.actions import KEY_ACTION_NAMES, MOUSE_ACTION_NAMES
from game.config.keys import KEY_NAMES, Chord, load_key_bindings, parse_chord
from game.errors import ConfigError
from game.systems.input.keymap import key_table, symbol_of


@pytest.mark.gl
def test_default_binds_every_action_once(bindings) -> None:
    assert list(bindings.keys) == list(KEY_ACTION_NAMES)
    assert list(bindings.mouse) == list(MOUSE_ACTION_NAMES)
    assert all(bindings.keys.values()) and all(bindings.mouse.values())
    chords = [c for cs in bindings.keys.values() for c in cs]
    assert len(chords) == len(set(chords))
    assert len(key_table(bindings)) == len(chords)  # no two names share a pyglet symbol


@pytest.mark.gl
def test_every_key_name_is_a_pyglet_symbol() -> None:
    from pyglet.window import key

    for name in KEY_NAMES:
        assert key.symbol_string(symbol_of(name)) != ""


def test_parse_chord() -> None:
    assert parse_chord("ctrl+shift+s", KEY_NAMES) == Chord("S", frozenset({"CTRL", "SHIFT"}))
    assert str(parse_chord("shift+ctrl+s", KEY_NAMES)) == "SHIFT+CTRL+S"
    assert parse_chord("CTRL++", KEY_NAMES) == Chord("PLUS", frozenset({"CTRL"}))
    for bad in ("", "CTRL+", "HYPER+S", "SHIFT+SHIFT+S", "FOO"):
        assert parse_chord(bad, KEY_NAMES) is None


def _user(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "keys.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_user_file_overlays_defaults(tmp_path: Path) -> None:
    b = load_key_bindings(
        _user(tmp_path, '[keys]\nreset = ["P"]\nhelp = []\n[mouse]\npan = "CTRL+RIGHT_DRAG"\n')
    )
    assert b.keys["reset"] == (Chord("P"),)
    assert b.keys["help"] == ()
    assert Chord("P") not in b.keys["pause"] and Chord("SPACE") in b.keys["pause"]
    assert b.mouse["pan"] == (Chord("RIGHT_DRAG", frozenset({"CTRL"})),)
    assert b.mouse["orbit"] == load_key_bindings().mouse["orbit"]


@pytest.mark.parametrize(
    ("text", "key", "words"),
    [
        ('[keys]\npuase = ["P"]\n', "keys.puase", "did you mean 'pause'"),
        ('[keys]\npause = ["CTRL+"]\n', "keys.pause", 'like "P" or "CTRL+S"'),
        ("[keys]\npause = [1]\n", "keys.pause", "a chord or list of chords"),
        ('[keys]\npause = "P"\nreset = "P"\n', "keys.reset", "bound to 'pause'"),
        ('[mouse]\norbit = "WHEEL"\n', "mouse.orbit", "ending in _DRAG"),
        ('[mouse]\nzoom = "LEFT_DRAG"\n', "mouse.zoom", "ending in WHEEL"),
        ('[mouse]\norbit = "LEFT_SWIPE"\n', "mouse.orbit", "LEFT_DRAG"),
        ("[keyz]\n", "keyz", "did you mean 'keys'"),
        ("keys = 3\n", "keys", "a table"),
        ("[keys\n", "", "valid TOML"),
    ],
)
def test_bad_files_name_file_key_and_expectation(
    tmp_path: Path, text: str, key: str, words: str
) -> None:
    path = _user(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_key_bindings(path)
    assert err.value.file == str(path.resolve())
    assert err.value.key == key
    assert words in str(err.value)


def test_default_file_must_bind_everything(tmp_path: Path) -> None:
    text = DEFAULT_KEYS.read_text(encoding="utf-8").replace('step = ["O"]', "step = []")
    path = _user(tmp_path, text)
    with pytest.raises(ConfigError, match="keys.step"):
        load_key_bindings(default=path)


def test_missing_user_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such file"):
        load_key_bindings(tmp_path / "nope.toml")


def test_input_system_imports_neither_physics_nor_gl() -> None:
    import subprocess
    import sys

    code = (
        "import sys, game.systems.input.system, game.config.keys, "
        "game.systems.hud.text, game.config.writer\n"
        "bad = [m for m in sys.modules if m.split('.')[0] in ('pymunk', 'moderngl') "
        "or m.startswith(('game.systems.physics', 'game.systems.render', 'pyglet.window'))]\n"
        "print(bad)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
