"""`make` on a machine whose Python cannot create a virtual environment stops with one line
saying what to install, before it creates anything.

Debian and Ubuntu ship `venv`'s pip bootstrap (ensurepip) in python3-venv; the fake Python
here is the real interpreter with an `ensurepip` that cannot be imported, which is how that
machine's Python looks from the Makefile.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")


def _make(folder: Path, python: str) -> subprocess.CompletedProcess[str]:
    for name in ("Makefile", "pyproject.toml"):
        shutil.copy2(REPO / name, folder / name)
    return subprocess.run(
        ["make", "--no-print-directory", f"PYTHON={python}", ".venv/.installed"],
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=60,
    )


def _own_lines(stderr: str) -> list[str]:
    """stderr without make's own '*** [target] Error 1' line."""
    return [line for line in stderr.splitlines() if "***" not in line]


def test_python_without_ensurepip_is_one_line_naming_the_package(tmp_path: Path) -> None:
    shadow = tmp_path / "shadow" / "ensurepip"
    shadow.mkdir(parents=True)
    (shadow / "__init__.py").write_text('raise ModuleNotFoundError("No module named ensurepip")\n')
    fake = tmp_path / "python3"
    fake.write_text(f'#!/bin/sh\nPYTHONPATH="{shadow.parent}" exec "{sys.executable}" "$@"\n')
    fake.chmod(0o755)
    work = tmp_path / "work"
    work.mkdir()
    proc = _make(work, str(fake))
    assert proc.returncode != 0
    version = f"{sys.version_info[0]}.{sys.version_info[1]}"
    (line,) = _own_lines(proc.stderr)
    assert "has no venv/ensurepip module" in line and f"python{version}-venv" in line
    assert not (work / ".venv").exists()


def test_missing_python_is_one_line(tmp_path: Path) -> None:
    proc = _make(tmp_path, str(tmp_path / "no-such-python"))
    assert proc.returncode != 0
    (line,) = _own_lines(proc.stderr)
    assert "is not Python 3.11 or newer, or is not installed" in line
    assert not (tmp_path / ".venv").exists()
