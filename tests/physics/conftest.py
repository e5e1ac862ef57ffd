"""Physics fixtures: worlds built from small TOML scenes through the real loader."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from game.config import load_scene
from game.world import World, build_world


@pytest.fixture
def world_from(write_scene) -> Callable[[str], World]:
    """Validate TOML text with load_scene and build a fresh world from it."""

    def build(text: str) -> World:
        return build_world(load_scene(write_scene(text)))

    return build


def ball_on_board_toml(
    theta_deg: float,
    *,
    mu_ball: float = 0.9,
    mu_board: float = 0.9,
    step_hz: float = 240,
    iterations: int = 10,
    radius: float = 0.05,
    thickness: float = 0.05,
    start: float = -1.5,
    length: float = 4.0,
    velocity: tuple[float, float] = (0.0, 0.0),
) -> str:
    """A ball touching a long fixed board whose right end is `theta_deg` lower."""
    th = math.radians(theta_deg)
    lift = radius + thickness / 2
    x = start * math.cos(th) + lift * math.sin(th)
    y = -start * math.sin(th) + lift * math.cos(th)
    return f"""
[simulation]
step_hz = {step_hz}
iterations = {iterations}
stall_seconds = 3600
[ball]
radius = {radius}
mass = 0.2
friction = {mu_ball}
elasticity = 0.0
position = [{x!r}, {y + 1.0!r}]
velocity = [{velocity[0]!r}, {velocity[1]!r}]
[[swing]]
kind = "fixed"
center = [0.0, 1.0]
board = [{length}, {thickness}, 0.3]
corner_radius = 0.0
tilt = {-theta_deg!r}
friction = {mu_board}
elasticity = 0.0
"""


def swing_toml(
    amplitude_deg: float,
    *,
    step_hz: float = 240,
    rod_length: float = 1.0,
    damping: float = 0.0,
    drive: float = 0.0,
    tilt: float = 10.0,
) -> str:
    """One pendulum swing, no ball, released at rest at `amplitude_deg`."""
    return f"""
[simulation]
step_hz = {step_hz}
[[swing]]
kind = "pendulum"
mount = [0.0, 3.0]
rod_length = {rod_length}
angle = {amplitude_deg}
damping = {damping}
drive = {drive}
board = [1.0, 0.05, 0.3]
tilt = {tilt}
mass = 2.0
"""


@pytest.fixture
def ball_board(world_from) -> Callable[..., World]:
    """World with a ball touching a tilted fixed board (see ball_on_board_toml)."""
    return lambda theta_deg, **kw: world_from(ball_on_board_toml(theta_deg, **kw))


@pytest.fixture
def swing_world(world_from) -> Callable[..., World]:
    """World with one ball-less pendulum swing (see swing_toml)."""
    return lambda amplitude_deg, **kw: world_from(swing_toml(amplitude_deg, **kw))
