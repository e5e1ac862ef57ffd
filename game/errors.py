"""User-facing errors: each names the file, the key and what was expected."""

from __future__ import annotations

from pathlib import Path


class UserError(Exception):
    """An error caused by user input; the CLI prints it in one paragraph and exits 2."""


#: `found` for a key the table does not know (reads "unknown key", not a value).
UNKNOWN_KEY = object()


class ConfigError(UserError):
    """A scene or key-binding file that does not validate."""

    def __init__(self, file: Path | str, key: str, found: object, expected: str) -> None:
        self.file = str(file)
        self.key = key
        self.found = found
        self.expected = expected
        where = f"{self.file}: {key}" if key else self.file
        what = "unknown key" if found is UNKNOWN_KEY else f"found {_show(found)}"
        super().__init__(f"{where}: {what}, expected {expected}")


class AssetKeyError(ConfigError):
    """A scene key names a file that exists but cannot be used: the `AssetError` in the
    config's voice, `scene.toml: ball.mesh: horse.ply: problem`."""

    def __init__(self, file: Path | str, key: str, problem: AssetError) -> None:
        super().__init__(file, key, problem.file, "a usable file")
        self.problem = problem.problem
        self.args = (f"{self.file}: {key}: {problem}",)  # the asset's words, not "found ..."


class AssetError(UserError):
    """A mesh or image file that cannot be used."""

    def __init__(self, file: Path | str, problem: str) -> None:
        self.file = str(file)
        self.problem = problem
        super().__init__(f"{self.file}: {problem}")


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."
