"""Building the chain: add a swing after the selected one, remove one, check a swing's value.

A new swing takes its rod, tilt and board from its neighbours and hangs with the spacing the
chain already has: its entry end sits from the previous board's exit end (the ends at rest,
hanging straight down) as the next board's entry end sat from it, the gap it splits (or the
gap before it, at the end of the chain; 10 cm behind and 25 cm below when there is none, or
when that gap is not one a ball falls across). The swings after it move along by its run
and drop, keeping their own layout, so the one after it again sits at that gap; removing a
swing closes up the same way. The default scene's spacing (10-11 cm behind, 30 cm below)
lands a ball leaving an edge on the next board in any swing phase.

Values are the scene file's (degrees, metres) and are held in the ranges the loader accepts:
the same declarations (`game.config.schema.PARAMS`) and the same cross-key rule (a corner
radius at most half the board's thickness).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from game.config.params import Kind, Param
from game.config.schema import MAX_COORD, MAX_SWINGS, SwingConfig, SwingKind, param_at
from game.world import state
from game.world.build import swing_body
from game.world.components import Selection, SwingBody, Target, Vec2
from game.world.selection import Refused
from game.world.world import World

#: The gap used when the chain has none to copy: the next board's entry end this far behind
#: (m, against the travel) and below the previous board's exit end.
OVERLAP = 0.10
DROP = 0.25
#: A gap copied from the chain must be one a ball falls across: entry end at most this far
#: ahead of (or behind) the exit end and below it by at most FALL_MAX.
AHEAD_MAX, BEHIND_MAX, FALL_MAX = 0.2, 1.0, 1.0
#: A gap: (how far the entry end is ahead of the exit end along the travel, how far below).
Gap = tuple[float, float]
DEFAULT_GAP: Gap = (-OVERLAP, DROP)
#: Metres are rounded to this many decimals (0.1 mm), as the parameters declare.
_DECIMALS = 4
#: A new swing's start angle, drive and damping when no neighbour swings (the default
#: scene's), and how much steeper than its drive its board is tilted at least (degrees).
_ANGLE, _DRIVE, _DAMPING, _ROD = 5.0, 5.0, 0.8, 1.0
_TILT_MARGIN = 3.0
#: What a new swing takes from the fixed board before it when no pendulum is near: the
#: board itself and what it is made of.
_BOARD_KEYS = ("board", "corner_radius", "mass", "friction", "elasticity", "material")


# -- geometry --------------------------------------------------------------------------------
def _ends(swing: SwingBody) -> tuple[Vec2, Vec2]:
    """(left, right) ends of a board's centre line at rest (a pendulum hanging down)."""
    pose = swing.board_pose(0.0)
    half = swing.cfg.board[0] / 2
    c, s = math.cos(pose.angle), math.sin(pose.angle)
    return (pose.x - half * c, pose.y - half * s), (pose.x + half * c, pose.y + half * s)


def travel(swing: SwingBody, following: SwingBody | None = None) -> int:
    """+1 if a ball runs off this board to the right (+x), -1 to the left: downhill at rest,
    or toward the following board for a level one."""
    angle = swing.board_pose(0.0).angle
    if abs(math.sin(angle)) > 1e-9:
        return 1 if math.sin(angle) < 0 else -1
    if following is not None:
        here = _ends(swing)[0][0] + _ends(swing)[1][0]
        there = _ends(following)[0][0] + _ends(following)[1][0]
        return 1 if there >= here else -1
    return 1


def entry_end(swing: SwingBody, direction: int) -> Vec2:
    return _ends(swing)[0 if direction > 0 else 1]


def exit_end(swing: SwingBody, direction: int) -> Vec2:
    return _ends(swing)[1 if direction > 0 else 0]


def next_entry(previous: SwingBody, direction: int, gap: Gap = DEFAULT_GAP) -> Vec2:
    """Where the following board's entry end belongs: `gap` from the previous exit end."""
    x, y = exit_end(previous, direction)
    return (x + direction * gap[0], y - gap[1])


def gap_between(a: SwingBody, b: SwingBody) -> Gap:
    """The gap from a's exit end to b's entry end (at rest), if a ball falls across it, else
    DEFAULT_GAP."""
    direction = travel(a, b)
    ex, ey = exit_end(a, direction)
    nx, ny = entry_end(b, direction)
    ahead, down = (nx - ex) * direction, ey - ny
    if -BEHIND_MAX <= ahead <= AHEAD_MAX and 0.0 < down <= FALL_MAX:
        return (ahead, down)
    return DEFAULT_GAP


def chain_gap(swings: list[SwingBody], after: int) -> Gap:
    """The gap to copy for a swing hung after `after`: the one it splits, else the one
    before it, else DEFAULT_GAP."""
    if 0 <= after < len(swings) - 1:
        return gap_between(swings[after], swings[after + 1])
    if after >= 1:
        return gap_between(swings[after - 1], swings[after])
    return DEFAULT_GAP


def _round(p: Vec2) -> Vec2:
    return (round(p[0], _DECIMALS), round(p[1], _DECIMALS))


def position_key(cfg: SwingConfig) -> str:
    """The key of a swing's place in the plane: its mount, or a fixed board's centre."""
    return "mount" if cfg.kind is SwingKind.PENDULUM else "center"


def _shifted(cfg: SwingConfig, delta: Vec2) -> SwingConfig:
    key = position_key(cfg)
    x, y = getattr(cfg, key)
    moved: dict[str, Any] = {key: _round((x + delta[0], y + delta[1]))}
    return replace(cfg, **moved)


def _within(cfg: SwingConfig) -> bool:
    return all(abs(c) <= MAX_COORD for c in getattr(cfg, position_key(cfg)))


# -- the new swing ---------------------------------------------------------------------------
def _pendulums(*bodies: SwingBody | None) -> list[SwingBody]:
    return [b for b in bodies if b is not None and b.is_pendulum]


def new_swing(world: World, after: int, gap: Gap = DEFAULT_GAP) -> SwingConfig:
    """The table of a swing to hang `gap` after swing `after` (-1: first), its rod, tilt and
    board from its neighbours."""
    bodies = world.swing_bodies
    prev = bodies[after] if 0 <= after < len(bodies) else None
    nxt = bodies[after + 1] if after + 1 < len(bodies) else None
    around = _pendulums(prev, nxt) or _pendulums(*bodies)
    if around:  # the first pendulum of prev, nxt and the chain
        base = replace(around[0].cfg, kind=SwingKind.PENDULUM)
    else:
        base = SwingConfig(kind=SwingKind.PENDULUM, damping=_DAMPING, drive=_DRIVE)
        if prev is not None:
            base = replace(base, **{k: getattr(prev.cfg, k) for k in _BOARD_KEYS})
    rod = sum(s.cfg.rod_length for s in around) / len(around) if around else _ROD
    tilt = sum(s.cfg.tilt for s in around) / len(around) if around else 0.0
    drive = base.drive
    direction = 1 if prev is None else travel(prev, nxt)
    if -direction * tilt < drive + 1e-9:  # not downhill beyond its swing: steepen it
        tilt = -direction * (drive + _TILT_MARGIN if drive > 0 else 8.0)
    angle = abs(base.angle) or (drive if drive > 0 else _ANGLE)
    if prev is not None and prev.is_pendulum:
        angle = -math.copysign(angle, prev.cfg.angle or 1.0)
    cfg = replace(base, rod_length=round(rod, _DECIMALS), tilt=round(tilt, 3), angle=angle)
    t = math.radians(cfg.tilt)
    ex, ey = _first_entry(world) if prev is None else next_entry(prev, direction, gap)
    half = cfg.board[0] / 2
    mount = (ex + direction * half * math.cos(t), ey + direction * half * math.sin(t) + rod)
    return replace(cfg, mount=_round(mount))


def _first_entry(world: World) -> Vec2:
    """Where the first swing's entry end goes: under the ball's spawn point."""
    ball = world.ball
    if ball is not None and ball.ball is not None:
        x, y = ball.ball.cfg.position
        return (x, y - ball.ball.cfg.radius - DROP)
    return (0.0, 2.0)


def _chain(world: World) -> list[tuple[int, SwingConfig]]:
    return [(e.id, e.swing.cfg) for e in world.swings if e.swing is not None]


def _apply(world: World, chain: list[tuple[int, SwingConfig]]) -> None:
    """Make `chain` the world's chain (its listed swings keep their entity and motion)."""
    world.grab = None  # swings renumber; whatever the mouse held is let go
    state.set_chain(world, chain)


def add_swing(world: World) -> str:
    """Hang a new swing after the selected one (after the last when none is selected)."""
    swings = world.swings
    if len(swings) >= MAX_SWINGS:
        raise Refused(f"at most {MAX_SWINGS} swings")
    sel = world.ui.selected
    after = sel.index if sel.target is Target.SWING and sel.index < len(swings) else len(swings) - 1
    gap = chain_gap(world.swing_bodies, after)
    cfg = new_swing(world, after, gap)
    chain = _chain(world)
    new_id = max((e.id for e in world.entities), default=0) + 1  # an id no entity has
    chain.insert(after + 1, (new_id, cfg))
    moved = _close_up(chain, after + 1, gap)
    if not all(_within(c) for _, c in chain):
        raise Refused(f"no room: the chain would leave the +-{MAX_COORD:g} m a scene allows")
    _apply(world, chain)
    world.ui.selected = Selection.swing(after + 1)
    tail = f"; the {moved} after it moved along" if moved else ""
    return f"added swing {after + 1}{tail}"


def remove_swing(world: World) -> str:
    """Take the selected swing out; the swings after it move up to close the gap."""
    sel = world.ui.selected
    if sel.target is not Target.SWING or not 0 <= sel.index < len(world.swings):
        raise Refused("select one swing to remove (3, or click it)")
    index = sel.index
    gap = chain_gap(world.swing_bodies, index)  # the last one removed: no swing after it moves
    chain = _chain(world)
    del chain[index]
    moved = _close_up(chain, index - 1, gap)  # the first one removed: the rest stay
    _apply(world, chain)
    left = len(chain)
    world.ui.selected = Selection.swing(min(index, left - 1)) if left else Selection(Target.BALL)
    tail = f"; the {moved} after it moved up" if moved else ""
    return f"removed swing {index}{tail}"


def _close_up(chain: list[tuple[int, SwingConfig]], placed: int, gap: Gap) -> int:
    """Move every swing after `placed` by one offset so the one right after it sits `gap`
    after it; how many moved."""
    if not 0 <= placed < len(chain) - 1:
        return 0
    here, after = swing_body(chain[placed][1]), swing_body(chain[placed + 1][1])
    direction = travel(here, after)
    wx, wy = next_entry(here, direction, gap)
    ex, ey = entry_end(after, direction)
    delta = (wx - ex, wy - ey)
    for i, (entity_id, cfg) in enumerate(chain[placed + 1 :], placed + 1):
        chain[i] = (entity_id, _shifted(cfg, delta))
    return len(chain) - placed - 1


# -- one value, as the loader would take it --------------------------------------------------
def finite(p: Param, value: Any) -> float:
    """`value` as a float for `p`, or Refused if it is not a finite number."""
    number = float(value)
    if not math.isfinite(number):
        raise Refused(f"{p.name} must be a finite number, not {value!r}")
    return number


def settled(p: Param, value: Any) -> float:
    """A number for `p` as an edit stores it (`Param.settle`), or Refused if not finite."""
    return p.settle(finite(p, value))


def checked_value(world: World, path: str, value: Any) -> Any:
    """A swing layout value held in the loader's range, or Refused (a key the swing's kind
    does not have); keeps the corner radius at most half the board's thickness."""
    p = param_at(path)
    owner = path.rpartition(".")[0]
    index = int(owner[owner.index("[") + 1 : owner.index("]")])
    swing = world.swing_bodies[index]
    if p.only is not None and p.only != swing.cfg.kind.value:
        kind = "a fixed board" if swing.cfg.kind is SwingKind.FIXED else "a pendulum"
        raise Refused(f"swing {index} is {kind}: it has no {p.name}")
    if p.kind is Kind.VECTOR:
        items = tuple(value)
        if len(items) != p.size:
            raise Refused(f"{p.name} takes {p.size} numbers ({p.unit}), not {len(items)}")
        out = tuple(settled(p, v) for v in items)
        if p.key == "board":
            thinnest = 2 * swing.cfg.corner_radius
            out = (out[0], max(out[1], thinnest), out[2])
        return out
    number = settled(p, value)
    if p.key == "corner_radius":
        number = min(number, swing.cfg.board[1] / 2)
    return number
