"""The system libraries the app loads on Linux (EGL, GL, X11, and FreeType and fontconfig for
the HUD's text), each named with the package that provides it.

When a GL context or a window cannot be made, `missing()` tells whether the cause is a
library that cannot be loaded, so the command says in one line what to install instead of
repeating a loader's error; `explain_import_error()` does the same for the libraries pyglet
loads on first use. The lookup is the one moderngl's loader (glcontext) makes: its
GLCONTEXT_LINUX_LIB* variable if set, else `ctypes.util.find_library`. macOS and Windows ship
their OpenGL libraries with the system, so nothing is checked there.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import re
import sys
from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class Library:
    """A shared library: its `find_library` name, what it is for, and its Debian package."""

    name: str
    purpose: str
    #: The environment variable that names another file for it ("" if none).
    variable: str
    debian_package: str


EGL = Library("EGL", "headless OpenGL", "GLCONTEXT_LINUX_LIBEGL", "libegl1")
GL = Library("GL", "OpenGL", "GLCONTEXT_LINUX_LIBGL", "libgl1")
X11 = Library("X11", "X11 windows", "GLCONTEXT_LINUX_LIBX11", "libx11-6")
FREETYPE = Library("freetype", "the HUD's text", "", "libfreetype6")
FONTCONFIG = Library("fontconfig", "finding the HUD's font", "", "libfontconfig1")
BY_NAME = {lib.name: lib for lib in (EGL, GL, X11, FREETYPE, FONTCONFIG)}

#: What each way of drawing loads.
HEADLESS = (EGL, GL)
WINDOW = (X11, GL)
#: pyglet's ImportError when it cannot load a library (pyglet/lib.py).
_PYGLET_MISSING = re.compile(r'Library "([^"]+)" not found')


def load_problem(library: Library) -> str | None:
    """Why `library` cannot be loaded (None when it can, or off Linux)."""
    if not sys.platform.startswith("linux"):
        return None
    name = os.environ.get(library.variable) or ctypes.util.find_library(library.name)
    if not name:
        return f"lib{library.name}.so.* is not installed"
    try:
        ctypes.CDLL(name)
    except OSError:
        return f"cannot load {name}"
    return None


def missing(libraries: Iterable[Library]) -> str | None:
    """One line naming the first of `libraries` that cannot be loaded and its package."""
    for library in libraries:
        problem = load_problem(library)
        if problem is not None:
            package = library.debian_package
            return (
                f"{problem} (the {library.name} library, for {library.purpose}): install "
                f"{package} (Debian/Ubuntu: sudo apt-get install {package}; other systems: "
                "docs/install.md)"
            )
    return None


def explain_import_error(exc: ImportError) -> str | None:
    """One line for pyglet's 'Library "X" not found' (None for any other ImportError)."""
    found = _PYGLET_MISSING.search(str(exc))
    if found is None:
        return None
    library = BY_NAME.get(found[1])
    line = missing([library]) if library is not None else None
    return line or (
        f"pyglet cannot load the {found[1]} library (lib{found[1]}.so.*): install the "
        "package that provides it (see docs/install.md)"
    )
