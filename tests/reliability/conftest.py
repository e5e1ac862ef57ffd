"""Reliability set-up: pyglet in headless mode before any window module loads.

The helpers live in cli_runs.py, not here: a test module's `from conftest import` gets
whichever conftest pytest loaded last, another folder's when several are named at once.
"""

import pyglet

pyglet.options["headless"] = True
