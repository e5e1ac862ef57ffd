"""Physics: pymunk, planar, fixed-step; reads and writes the plain-data world only."""

from game.systems.physics.energy import total_energy
from game.systems.physics.system import PhysicsSystem, StepReport

__all__ = ["PhysicsSystem", "StepReport", "total_energy"]
