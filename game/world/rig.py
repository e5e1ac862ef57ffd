"""The camera rig, run once a frame: glide to the view asked for, and follow the ball.

**Follow** (`camera.cfg.follow`): the camera keeps its orbit (distance, yaw, pitch: the user's
drags and wheel still turn and zoom it) and moves its target toward a goal: the ball, led
by its low-passed velocity times the spring's lag (2 / omega, so a rolling ball stays near
the middle instead of trailing), pulled a little toward the centre of the board it is on
(that board at rest, so a swaying board does not sway the view), and held so that the
ball sits within GOAL_LIMIT of the view's middle. The target follows the goal critically
damped (`follow`): a bounce's jitter does not pass and nothing overshoots.
Only if the ball would leave the middle HARD_LIMIT of the view (a fall, fast forward) is
the target pushed along with it. A respawn, a reset or any teleport of the ball is a cut:
the view starts afresh at the new goal in one frame, instead of lurching across the scene.

**Glides**: the view actions set `rig.turn` (front, side, top) or `rig.frame` (the whole
chain, focus on the selection); the camera then moves there critically damped (distance
in log scale, the short way round in yaw) and the goal is dropped once reached.

`update(world, dt, aspect)` is pure data in, data out; the app calls it once a frame with
the frame's wall time and the viewport's aspect.
"""

from __future__ import annotations

import math

from game.world import framing, view
from game.world.components import CameraRig, Vec3
from game.world.world import World

#: The follow spring (1/s): 95 % of a jump in the goal in about 0.8 s.
FOLLOW_OMEGA = 6.0
#: View glides (1/s): 95 % of the way in about 0.4 s.
GLIDE_OMEGA = 12.0
#: The ball's velocity is low-passed with this time constant (s) before the lead uses it.
LEAD_SMOOTHING = 0.2
#: The lead is at most this long (m).
MAX_LEAD = 1.5
#: The goal sits this fraction of the way from the ball to its board's centre.
BOARD_WEIGHT = 0.3
#: The ball's centre is held within this fraction of the view's half-width and half-height.
HARD_LIMIT = 0.75
#: The goal (ball, lead and board pull) keeps the ball within this fraction of the view's
#: half-width and half-height: room for the spring's lag inside the hard limit.
GOAL_LIMIT = 0.3
#: A ball that moves further than this (m) in one frame was teleported: cut.
JUMP = 1.0
#: A glide is over when every part is this close (log distance, radians, metres x distance).
SETTLED = 1e-3


def follow(x: float, v: float, goal: float, omega: float, dt: float) -> tuple[float, float]:
    """(value, rate) after `dt` seconds of following `goal` from value `x` at rate `v`,
    critically damped: x'' = w^2 (goal - x) - 2 w x', a spring with exactly the damping that
    stops it overshooting. The step is the exact solution for a goal held over it, so it is
    stable for any frame time and lands the same after one long frame as after several
    short ones; with `omega` w, the value covers 95 % of a jump in the goal in about
    4.74 / w seconds and never passes it."""
    if dt <= 0.0:
        return x, v
    e = x - goal
    j = v + omega * e
    decay = math.exp(-omega * dt)
    return goal + (e + j * dt) * decay, (v - omega * j * dt) * decay


def follow3(x: Vec3, v: Vec3, goal: Vec3, omega: float, dt: float) -> tuple[Vec3, Vec3]:
    """`follow` for each coordinate of a point."""
    out = [follow(x[i], v[i], goal[i], omega, dt) for i in range(3)]
    return (out[0][0], out[1][0], out[2][0]), (out[0][1], out[1][1], out[2][1])


def update(world: World, dt: float, aspect: float) -> None:
    """Advance the camera by `dt` wall seconds for a viewport of `aspect` (width / height)."""
    rig, camera = world.rig, world.camera
    gliding = rig.turn is not None or rig.frame is not None
    if world.grab is not None and not gliding:
        return  # the hand holds something: the view holds still, so what is under it does
    dt = max(dt, 0.0)
    cut = _teleported(world, rig)
    following = camera.cfg.follow and world.ball is not None
    if not following:
        rig.look, rig.look_rate, rig.limit = camera.target, (0.0, 0.0, 0.0), None
        if not gliding:
            return  # a still camera is left exactly as it is
    r, yaw, pitch = view.spherical(camera)
    target = camera.target
    offset = None if gliding else follow_offset(world)
    if gliding:
        r, yaw, pitch, target = _glide(rig, camera.cfg.fov_y, aspect, dt, (r, yaw, pitch), target)
    if following:
        target = _follow(world, rig, dt, aspect, cut, (r, yaw, pitch))
    camera.target = target
    if offset is None:
        view.place(camera, r, yaw, pitch)
        offset = view.sub(camera.position, camera.target)
    else:
        camera.position = view.add(target, offset)
    rig.offset, rig.placed = offset, (camera.position, camera.target)


def follow_offset(world: World) -> Vec3:
    """The camera's offset from its target: kept exactly while only the rig moves it."""
    rig, camera = world.rig, world.camera
    if rig.offset is not None and rig.placed == (camera.position, camera.target):
        return rig.offset
    return view.sub(camera.position, camera.target)


def cancel_glide(rig: CameraRig) -> None:
    """Drop the view goals (the user turned, zoomed or panned the camera meanwhile)."""
    rig.turn = rig.frame = None
    rig.orbit_rate = rig.target_rate = (0.0, 0.0, 0.0)


def _teleported(world: World, rig: CameraRig) -> bool:
    """Whether the ball jumped since last frame (respawn, reset, a first frame)."""
    ball = world.ball
    pos = None
    if ball is not None:
        p = ball.transform.at(world.clock.alpha)
        pos = (p.x, p.y, ball.transform.z)
    cut = rig.look is None or world.stats.respawns != rig.respawns or world.clock.time < rig.time
    if pos is not None and rig.ball is not None:
        cut = cut or view.length(view.sub(pos, rig.ball)) > JUMP
    rig.ball, rig.respawns, rig.time = pos, world.stats.respawns, world.clock.time
    return cut


def _glide(
    rig: CameraRig, fov_y: float, aspect: float, dt: float, orbit: view.Orbit, target: Vec3
) -> tuple[float, float, float, Vec3]:
    """One step of the glide toward `rig.turn` / `rig.frame`: (distance, yaw, pitch, target)."""
    r, yaw, pitch = orbit
    goal_yaw, goal_pitch = rig.turn if rig.turn is not None else (yaw, pitch)
    goal_yaw = yaw + ((goal_yaw - yaw + math.pi) % math.tau - math.pi)  # the short way round
    goal_r, goal_target = r, target
    if rig.frame is not None:
        goal_target, goal_r = framing.fit_view(rig.frame, goal_yaw, goal_pitch, fov_y, aspect)
    lr, r_rate = follow(math.log(r), rig.orbit_rate[0], math.log(goal_r), GLIDE_OMEGA, dt)
    yaw, yaw_rate = follow(yaw, rig.orbit_rate[1], goal_yaw, GLIDE_OMEGA, dt)
    pitch, pitch_rate = follow(pitch, rig.orbit_rate[2], goal_pitch, GLIDE_OMEGA, dt)
    target, rig.target_rate = follow3(target, rig.target_rate, goal_target, GLIDE_OMEGA, dt)
    rig.orbit_rate = (r_rate, yaw_rate, pitch_rate)
    r = math.exp(lr)
    settled = (
        abs(lr - math.log(goal_r)) < SETTLED
        and abs(yaw - goal_yaw) < SETTLED
        and abs(pitch - goal_pitch) < SETTLED
        and view.length(view.sub(target, goal_target)) < SETTLED * goal_r
    )
    if settled:
        r, yaw, pitch, target = goal_r, goal_yaw, goal_pitch, goal_target
        cancel_glide(rig)
    return r, yaw, pitch, target


def _follow(
    world: World, rig: CameraRig, dt: float, aspect: float, cut: bool, orbit: view.Orbit
) -> Vec3:
    """The follow camera's target this frame."""
    ball, b = world.ball, rig.ball  # b: where the ball is drawn this frame (`_teleported`)
    assert ball is not None and ball.ball is not None and b is not None
    velocity = (*ball.ball.velocity, 0.0)
    if cut:
        rig.lead = velocity
    else:
        k = 1.0 - math.exp(-dt / LEAD_SMOOTHING)
        rig.lead = view.add(rig.lead, view.scale(view.sub(velocity, rig.lead), k))
    lead = view.scale(rig.lead, 2.0 / FOLLOW_OMEGA)
    if view.length(lead) > MAX_LEAD:
        lead = view.scale(view.normalize(lead), MAX_LEAD)
    goal = view.add(b, lead)
    support = framing.support_index(world)
    if support is not None:
        board = framing.centre(framing.board_rest_box(world.swings[support]))
        goal = view.add(goal, view.scale(view.sub(board, b), BOARD_WEIGHT))
    held = (GOAL_LIMIT, GOAL_LIMIT)
    goal, _ = _keep_in_view(goal, b, orbit, world.camera.cfg.fov_y, aspect, held, GOAL_LIMIT)
    if cut or rig.look is None:
        look, rig.look_rate = goal, (0.0, 0.0, 0.0)
        rig.limit = (HARD_LIMIT, HARD_LIMIT)
    else:
        look, rig.look_rate = follow3(rig.look, rig.look_rate, goal, FOLLOW_OMEGA, dt)
    rig.look, rig.limit = _keep_in_view(look, b, orbit, world.camera.cfg.fov_y, aspect, rig.limit)
    return rig.look


def _keep_in_view(
    look: Vec3,
    ball: Vec3,
    orbit: view.Orbit,
    fov_y: float,
    aspect: float,
    limit: tuple[float, float] | None,
    least: float = HARD_LIMIT,
) -> tuple[Vec3, tuple[float, float]]:
    """`look` moved across the view just enough that the ball stays within `limit` of the
    view's middle (fractions of its half-width and half-height). The limit shrinks to
    `least` as the ball comes in, so after follow is turned on far from the ball the view
    glides onto it instead of jumping. (look, new limit)."""
    r, yaw, pitch = orbit
    forward, right, up = framing.orbit_basis(yaw, pitch)
    rel = view.sub(ball, look)
    half_h = max(r + view.dot(rel, forward), 1e-6) * math.tan(math.radians(fov_y) / 2)
    shift: Vec3 = (0.0, 0.0, 0.0)
    out = []
    was_x, was_y = limit or (math.inf, math.inf)
    for axis, half, was in ((right, half_h * aspect, was_x), (up, half_h, was_y)):
        along = view.dot(rel, axis)
        fraction = max(least, min(was, abs(along) / half))
        bound = fraction * half
        shift = view.add(shift, view.scale(axis, along - max(-bound, min(bound, along))))
        out.append(fraction)
    return view.add(look, shift), (out[0], out[1])
