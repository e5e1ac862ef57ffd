"""The world: every entity and the scene-wide state the systems share."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from game.config.schema import (
    RenderConfig,
    RenderView,
    SceneConfig,
    SceneSettings,
    SimulationConfig,
)
from game.world.components import (
    Camera,
    CameraRig,
    Clock,
    DirectionalLight,
    Entity,
    EntityKind,
    Requests,
    RunStats,
    SwingBody,
    UiState,
)
from game.world.grab import Grab
from game.world.plots import PlotBuffer


@dataclass
class World:
    """Plain data shared by the systems; no system reaches another except through this."""

    entities: list[Entity]
    lights: list[DirectionalLight]
    camera: Camera
    #: The scene file's [render] and [scene] tables as edited (an edit replaces the whole).
    render: RenderConfig
    scene: SceneSettings
    #: The scene's simulation table as edited (the user's ball-speed multiplier included).
    simulation: SimulationConfig
    #: The validated config the world was built from (for reset and for relative paths).
    config: SceneConfig
    clock: Clock = field(default_factory=Clock)
    stats: RunStats = field(default_factory=RunStats)
    ui: UiState = field(default_factory=UiState)
    #: The renderer's debug views (`render.shadow_debug`, `render.physics_debug`); not saved.
    view: RenderView = field(default_factory=RenderView)
    requests: Requests = field(default_factory=Requests)
    #: The follow camera's and view glides' state (`game.world.rig`); not saved.
    rig: CameraRig = field(default_factory=CameraRig)
    #: Incremented whenever entities or lights are added or removed (the methods below) and
    #: when a reset is requested, so systems holding per-entity or per-light resources know
    #: to look again. Editing a value in place (a material, a light's power) leaves it.
    revision: int = 0
    #: Contact points (x, y, normal_x, normal_y) from the last physics step, for the debug
    #: overlay; physics fills it only while `view.physics_debug` is on.
    contacts: list[tuple[float, float, float, float]] = field(default_factory=list)
    #: What the mouse holds (a spring the physics applies each step), if anything.
    grab: Grab | None = None
    #: The live plots' ring buffers, filled by the physics (None until it runs).
    plots: PlotBuffer | None = None

    @property
    def source(self) -> Path | None:
        return self.config.source

    def _first(self, kind: EntityKind) -> Entity | None:
        return next((e for e in self.entities if e.kind is kind), None)

    @property
    def ball(self) -> Entity | None:
        return self._first(EntityKind.BALL)

    @property
    def swings(self) -> list[Entity]:
        """Swings in travel order."""
        return [e for e in self.entities if e.kind is EntityKind.SWING]

    @property
    def swing_bodies(self) -> list[SwingBody]:
        """The swings' bodies, in travel order."""
        return [e.swing for e in self.swings if e.swing is not None]

    @property
    def floor(self) -> Entity | None:
        return self._first(EntityKind.FLOOR)

    # -- structure: every change here bumps `revision` ---------------------------------
    def replace_lights(self, lights: list[DirectionalLight]) -> None:
        """Swap in a whole light list (undo of an add or remove); the selection stays valid."""
        self.lights[:] = lights
        self.ui.light_index = min(self.ui.light_index, max(len(lights) - 1, 0))
        self.revision += 1

    def replace_swings(self, swings: list[Entity]) -> None:
        """Make these the chain's swings, in travel order, where the old ones were (before the
        ball when there were none)."""
        kinds = [e.kind for e in self.entities]
        place = EntityKind.SWING if EntityKind.SWING in kinds else EntityKind.BALL
        first = kinds.index(place) if place in kinds else len(kinds)
        others = [e for e in self.entities if e.kind is not EntityKind.SWING]
        self.entities[:] = [*others[:first], *swings, *others[first:]]
        self.revision += 1
