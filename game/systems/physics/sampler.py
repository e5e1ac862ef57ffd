"""Fill the live plots' ring buffers (`game.world.plots.PlotBuffer`) from the running space.

Every `stride` fixed steps the sampler writes the step's time, the ball's speed and energy,
each swing's energy and angle and the total into the buffer's next slot, read straight from
the pymunk bodies with the same formulas as `energy.py` (so a sample equals what
`PhysicsSystem.energy` reports at that step, bit for bit). It writes into arrays made once;
a sample allocates nothing beyond the floats pymunk hands back.
"""

from __future__ import annotations

import math

import pymunk

from game.systems.physics.energy import ball_energy_at, one_swing_energy
from game.systems.physics.space import PhysicsScene
from game.world.components import BallBody, SwingBody
from game.world.plots import PlotBuffer, capacity_for, stride_for
from game.world.world import World


def fit_buffer(world: World) -> PlotBuffer:
    """The world's plot buffer, made anew (keeping the panel's choices) if the chain's size
    or the physics rate changed."""
    step_hz = world.simulation.step_hz
    capacity, swings, stride = capacity_for(step_hz), len(world.swings), stride_for(step_hz)
    old = world.plots
    if old is not None and old.fits(capacity, swings, stride):
        return old
    buffer = PlotBuffer(capacity, swings, stride)
    if old is not None:
        buffer.view = old.view
    world.plots = buffer
    return buffer


class PlotSampler:
    """Writes samples of one space into a world's plot buffer."""

    def __init__(self, world: World, scene: PhysicsScene) -> None:
        self.buffer = fit_buffer(world)
        self.scene = scene
        entity = world.ball
        self.ball: BallBody | None = entity.ball if entity is not None else None
        #: (row, swing, body) of each pendulum; a fixed board's row is its tilt and no energy,
        #: written into every slot once here.
        self.pendulums: list[tuple[int, SwingBody, pymunk.Body]] = []
        for row, (swing, model) in enumerate(zip(world.swing_bodies, scene.swings, strict=True)):
            if swing.is_pendulum:
                self.pendulums.append((row, swing, model.body))
            else:
                self.buffer.angle[row, :] = swing.tilt
                self.buffer.swing_energy[row, :] = 0.0
        self.gravity = world.simulation.gravity

    def due(self) -> bool:
        """Count one step; True when this step's state is to be sampled."""
        buffer = self.buffer
        if buffer.view.paused:
            return False
        buffer.countdown -= 1
        return buffer.countdown <= 0

    def sample(self, time: float) -> None:
        """Write the space's state now as the sample at `time` (s)."""
        buffer, g = self.buffer, self.gravity
        slot = buffer.head
        buffer.time[slot] = time
        body, spec = self.scene.ball, self.ball
        speed = ball = 0.0
        if body is not None and spec is not None:
            vx, vy = body.velocity
            y = body.position.y
            speed = math.hypot(vx, vy)
            ball = ball_energy_at(spec, g, y, body.angle, vx, vy, body.angular_velocity)
        buffer.speed[slot] = speed
        buffer.ball_energy[slot] = ball
        swings = 0.0
        for row, swing, pendulum in self.pendulums:
            angle = pendulum.angle
            energy = one_swing_energy(swing, g, angle, pendulum.angular_velocity)
            swings += energy
            buffer.angle[row, slot] = angle
            buffer.swing_energy[row, slot] = energy
        buffer.total_energy[slot] = ball + swings
        buffer.advance()
