"""The panel's sections that edit the scene: the selection, its material and the colours,
the simulation, the view, the lights and the render switches.

Sliders, checkboxes and combos are the widgets the parameters declare; every button performs
the same action as its key (`game.config.actions`) through `Widgets.attempt`.
"""

from __future__ import annotations

import math
from pathlib import Path

from imgui_bundle import imgui

from game.config.schema import MATERIAL_TERMS, MAX_LIGHTS, PARAMS
from game.systems.hud.widgets import Widgets
from game.world.components import Selection, Target
from game.world.edits import light_angles
from game.world.selection import (
    BACKGROUND,
    BALL,
    FLOOR,
    SWINGS,
    Refused,
    describe,
    material_paths,
    selected_materials,
)

POWER = PARAMS["light.power"]
#: The selection's radio buttons: (selection, label).
SELECTIONS = ((BALL, "ball"), (SWINGS, "swings"), (FLOOR, "floor"), (BACKGROUND, "bg"))
#: (button label, action), one row of buttons each.
VIEW_BUTTONS = (
    (("whole chain", "view_chain"), ("focus", "focus"), ("reset", "view_reset")),
    (("front", "view_front"), ("side", "view_side"), ("top", "view_top")),
)


def selection(ui: Widgets) -> None:
    """Save and screenshot, what is being edited, and which swing."""
    world = ui.world
    ui.button("save", "save scene", "save")
    imgui.same_line()
    ui.button("screenshot", "screenshot", "screenshot")
    imgui.text(f"Editing: {describe(world)}")
    for i, (sel, label) in enumerate(SELECTIONS):
        if i:
            imgui.same_line()
        ui.radio(f"select:{sel.target.value}", label, world.ui.selected == sel, "select", sel)
    count = len(world.swings)
    if count:
        selected = world.ui.selected
        index = selected.index if selected.target is Target.SWING else 0
        changed, value = imgui.slider_int("one swing", index, 0, count - 1)
        ui.rect("swing")
        if changed:
            ui.attempt("select", Selection.swing(value))


def material(ui: Widgets) -> None:
    """The selected objects' material terms and texture (a dropped file is an extra entry)."""
    world = ui.world
    if not ui.header("Material", default_open=True):
        return
    try:
        materials = selected_materials(world)
    except Refused as refusal:
        imgui.text_disabled(refusal.message)
        return
    for p in MATERIAL_TERMS:
        ui.param(p, material_paths(world, p.key), p.key, p.key)
    texture = materials[0].texture
    options: list[Path | None] = [None, *ui.editor.env.textures]
    if texture not in options:
        options.append(texture)
    names = ["none" if p is None else p.name for p in options]
    current = options.index(texture)
    chosen = None
    opened = imgui.begin_combo("texture", names[current])
    ui.rect("texture")
    if opened:
        for index, name in enumerate(names):
            if imgui.selectable(name, index == current)[0] and index != current:
                chosen = index
            ui.rect(f"texture:{name}")
        ui.close_popup_if_asked()
        imgui.end_combo()
    if chosen is not None:
        ui.attempt("texture", options[chosen], say=True)


def colours(ui: Widgets) -> None:
    """One swatch each for the ball, all swings, the floor and the background."""
    world = ui.world
    if not ui.header("Colours", default_open=True):
        return
    if world.ball is not None:
        ui.colour("ball", ["ball.material.color"])
        imgui.same_line()
    ui.colour("swings", [f"swing[{i}].material.color" for i in range(len(world.swings))])
    if world.floor is not None:
        ui.colour("floor", ["floor.material.color"])
        imgui.same_line()
    ui.colour("background", ["scene.background"])


def simulation(ui: Widgets) -> None:
    """The simulation's sliders, pause, one step and reset."""
    if not ui.header("Simulation", default_open=True):
        return
    ui.params("simulation", "clock")  # the sliders, then pause
    imgui.same_line()
    ui.button("step", "step", "step")
    imgui.same_line()
    ui.button("reset", "reset", "reset")


def view(ui: Widgets) -> None:
    """The follow camera and the views, as buttons."""
    if not ui.header("View", default_open=True):
        return
    ui.params("camera")  # follow
    for row in VIEW_BUTTONS:
        for i, (label, action) in enumerate(row):
            if i:
                imgui.same_line()
            ui.button(f"view:{action}", label, action, say=True)


def lights(ui: Widgets) -> None:
    """A row a light (select, colour, power, direction, remove) and "add light"."""
    world = ui.world
    if not ui.header("Lights", default_open=True):
        return
    remove = None
    for i, light in enumerate(world.lights):
        imgui.push_id(i)
        ui.radio(f"light:{i}:select", f"{i}", world.ui.light_index == i, "light_select", i)
        imgui.same_line()
        ui.colour(f"#light {i}", [f"light[{i}].color"])
        imgui.same_line()
        imgui.set_next_item_width(110)
        ui.param(POWER, [f"light[{i}].power"], f"light:{i}:power", "##p")
        imgui.same_line()
        az, el = light_angles(light.direction)
        imgui.text(f"{math.degrees(az):.0f}/{math.degrees(el):.0f}")
        imgui.same_line()
        if imgui.small_button("x"):
            remove = i
        ui.rect(f"light:{i}:remove")
        imgui.pop_id()
    if remove is not None:
        ui.attempt("light_remove", remove)
    count = len(world.lights)
    label = f"add light ({count}/{MAX_LIGHTS})"
    ui.button("light_add", label, "light_add", disabled=count >= MAX_LIGHTS)


def render(ui: Widgets) -> None:
    """The render parameters that declare a widget (closed at first)."""
    if not ui.header("Render", "render:header"):
        return
    ui.params("render")
