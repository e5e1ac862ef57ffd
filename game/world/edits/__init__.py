"""Every edit of the world goes through `Editor.perform(world, action, value)`.

Keys, the wheel, drags, clicks, panel widgets and file drops all call it with an action of
`game.config.actions.ACTIONS` and, for actions that take one, a value. It returns an
`Outcome`: the HUD message and the `Change`s (path, old value, new value) the edit made,
found by snapshotting the world's editable values before and after (`game.world.state`).
An action that cannot be done raises `Refused` and leaves the world as it was. Listeners
registered on the editor see every outcome: that is where undo/redo and recording hook in.

Pure data edits: no pyglet, no GL, no physics. Ranges and steps come from the parameter
declarations (`game.config.schema.PARAMS`), the same ones the loader checks files against.
One module a subject (lights, materials, the camera, ...) holds its actions' handlers, each
registered on its action (`game.world.edits.registry`); importing this package imports them
all and checks that every action has exactly one.
"""

from game.world.edits import app, camera, lights, materials, selecting, settings, swings, values
from game.world.edits.editor import Editor, Outcome, following_horizon
from game.world.edits.lights import aimed_direction, light_angles
from game.world.edits.registry import Env, seal
from game.world.edits.values import Assign
from game.world.selection import Refused
from game.world.state import Change

seal()
del app, camera, lights, materials, selecting, settings, swings, values

__all__ = [
    "Assign",
    "Change",
    "Editor",
    "Env",
    "Outcome",
    "Refused",
    "aimed_direction",
    "following_horizon",
    "light_angles",
]
