"""`tamp bench shoe-sim`, online frames: the foot moves 5 cm and turns 20 degrees half-way through a motion.

The motion is regenerated from the current tool state for the moved foot (``generate_online``) and
ruckig bridges onto the new reference. Measured: the final position error to the from-scratch
primitive's end, the final heading error (a parallel gripper: modulo 180 degrees), for a primitive
learned with orientation the final orientation error of the tool and of the shoe it holds, and
jerk-limit violations. The path, two ways:

- Against the primitive generated from the motion's start for the moved foot (the issue's measure as
  first written): nearest points over the whole motion and after the move, and time-aligned from the
  move on and from when the foot came to rest, with the seconds until the tool stays within 1 cm.
  This includes geometry: the first half went toward the foot where it was, so the tool is
  ``gap_to_scratch_at_move_m`` off that path when the foot begins to move and
  ``gap_to_scratch_at_foot_rest_m`` when it comes to rest; ``..._one_bridge_floor_m`` is what that
  gap alone leaves in the measure if one ideal bridge closed it.
- Re-planned (``replanned_rmse_from_*``): from a re-evaluation on, the executed path against the
  primitive generated anew, independently of the world, from the tool's state at that tick for the
  final frames (``generate_online``, time-aligned): what the primitive does from there had the frames
  been where they are. From the last regeneration (the foot at rest, the frames final) this is the
  measure the robot can be held to; from the first one the foot still moves for ``MOVE_SECONDS``,
  which that counterfactual does not know.
"""

from __future__ import annotations

import math

import numpy as np

MOVE = np.array([0.03, 0.04, 0.0])  # m: 5 cm, in the foot's workspace
TURN = math.radians(20.0)
MOVE_SECONDS = 0.3  # the person moves the leg over this long, starting half-way through the motion
BEFORE = {"approach_foot": [("grasp_shoe", ("shoe",))],
          "insert_shoe": [("grasp_shoe", ("shoe",)), ("approach_foot", ("shoe", "right_foot"))]}


def _move_person(world, foot0: np.ndarray, base0, yaw0: float, s: float) -> None:
    """The whole seated person turned by ``s * TURN`` about the vertical through the foot and shifted by ``s * MOVE``."""
    body = world.session.person
    c, si = math.cos(s * TURN), math.sin(s * TURN)
    rot = np.array([[c, -si, 0.0], [si, c, 0.0], [0.0, 0.0, 1.0]])
    base = foot0 + rot @ (np.asarray(base0) - foot0) + s * MOVE
    body.base_xyz, body.base_yaw = tuple(base), yaw0 + s * TURN
    body.set_posture(body.posture)
    world.session.sync()


def _nearest_rmse(path: np.ndarray, ref: np.ndarray) -> float:
    d2 = np.min(np.sum((path[:, None, :] - ref[None, :, :]) ** 2, axis=2), axis=1)
    return float(np.sqrt(np.mean(d2)))


def _aligned(path: np.ndarray, ref: np.ndarray, start: int) -> np.ndarray:
    """Distance per tick from ``start`` on between the executed tool (``path[i]`` at t = (i + 1) dt) and the
    from-scratch reference at the same time (its last sample once it has ended)."""
    idx = np.minimum(np.arange(start, len(path)) + 1, len(ref) - 1)
    return np.linalg.norm(path[start:] - ref[idx], axis=1)


def _run(domain, user, action: str, level: str):
    """Execute ``action`` while the foot moves: the executed tool poses per tick and what is needed to
    generate the primitive anew for the moved frames."""
    from ..sdk import Step, WorldConfig
    from ..symbolic.worlds.sim import SimWorld
    from .shoe_sim import calm_user

    world = SimWorld(domain.model, WorldConfig("sim", calm_user(domain, user, level), np.random.default_rng(0)))
    try:
        for name, args in BEFORE[action]:
            world.execute(Step(name, args, level, None))
        s = world.session
        tool0 = s.robot.tool_pose()
        offset = tool0[:3, 3] - s.object_pose("shoe")[:3, 3]
        body = s.person
        foot0, base0, yaw0 = body.frames["right_foot"][:3, 3].copy(), body.base_xyz, body.base_yaw
        foot_R0, shoe0 = body.frames["right_foot"][:3, :3].copy(), s.object_pose("shoe")[:3, :3].copy()
        world.start(Step(action, ("shoe", "right_foot"), level, None))
        poses, moved_at, move_ticks = [], None, int(round(MOVE_SECONDS / s.dt))
        while True:
            tick = world.update()
            if tick.status.ended:
                break
            poses.append(s.robot.tool_pose().copy())
            if moved_at is None and tick.progress >= 0.5:
                moved_at = len(poses)
            if moved_at is not None and len(poses) - moved_at <= move_ticks:
                _move_person(world, foot0, base0, yaw0, (len(poses) - moved_at) / move_ticks)
        return {"result": world.result(), "poses": np.array(poses), "final": s.robot.tool_pose(), "tool0": tool0,
                "offset": offset, "foot0": foot0, "foot_R0": foot_R0, "shoe0": shoe0, "foot": body.frames["right_foot"].copy(),
                "shoe": s.object_pose("shoe")[:3, :3].copy(), "moved_at": moved_at, "settled": moved_at + move_ticks,
                "dt": s.dt, "model": world._primitive(action)}
    finally:
        world.close()


def _replanned(run: dict, targets, factor: float, tick: int) -> np.ndarray:
    """The primitive generated anew, independently of the world, for the moved frames from the tool's
    state at executed ``tick`` (``poses[tick]``, at t = (tick + 1) dt): what the primitive does from
    there had the frames been where they are now. Positions per tick from ``tick + 1`` on."""
    poses, dt = run["poses"], run["dt"]
    velocity = (poses[tick, :3, 3] - poses[tick - 1, :3, 3]) / dt
    rest = targets.model.generate_online(targets.frames(run["foot"]), targets.state(poses[tick], velocity),
                                         (tick + 1) * dt, duration_scale=factor, dt=dt, on_schedule=True)
    return rest.x[1:]


def _one_bridge_floor(gap0: float, ticks: int, dt: float) -> float:
    """The time-aligned RMSE over ``ticks`` of a tool ``gap0`` off the from-scratch path that closed the gap
    in one ideal minimum-jerk bridge of ``BRIDGE_SECONDS`` and was exactly on that path afterwards: what
    the geometry alone leaves in the measure from the foot's rest on (the real rest also has to track)."""
    from robots.follow import BRIDGE_SECONDS

    u = np.minimum(1.0, np.arange(ticks) * dt / BRIDGE_SECONDS)
    share = u ** 3 * (10.0 - 15.0 * u + 6.0 * u * u)
    return float(gap0 * np.sqrt(np.mean((1.0 - share) ** 2)))


def _rms_rows(a: np.ndarray, b: np.ndarray) -> float:
    n = min(len(a), len(b))
    tail = b[-1:] if len(b) < len(a) else b  # a reference that ended: its last sample (the motion is at rest there)
    b = np.vstack([b[:n], np.repeat(tail, len(a) - n, axis=0)]) if len(a) > n else b[:len(a)]
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def moved_foot(domain, user, action: str, level: str = "medium") -> dict:
    from robots.cartesian import heading_of

    from ..symbolic.worlds.sim_targets import PrimitiveTargets, rotation_angle, rotations

    run = _run(domain, user, action, level)
    res, foot, final, tool0, dt = run["result"], run["foot"], run["final"], run["tool0"], run["dt"]
    factor = dict(domain.model.speed.duration_factors)[level]
    targets = PrimitiveTargets(run["model"], tool0, run["offset"])
    from_scratch = targets.generate(foot, factor, dt)
    scratch = from_scratch.x
    path = run["poses"][:, :3, 3]
    moved_at, settled = run["moved_at"], run["settled"]
    heading_err = math.degrees(abs(math.remainder(heading_of(final) - heading_of(foot), math.pi)))
    orientation = {}
    if targets.oriented:  # the shoe is held rigidly: its orientation error is the tool's
        wanted = rotations(from_scratch.q[-1:])[0] @ targets.flip
        orientation = {"final_orientation_error_deg": round(math.degrees(rotation_angle(final[:3, :3], wanted)), 3),
                       "shoe_orientation_error_deg": round(math.degrees(rotation_angle(
                           run["shoe"], wanted @ tool0[:3, :3].T @ run["shoe0"])), 3),
                       "foot_turned_deg": round(math.degrees(rotation_angle(foot[:3, :3], run["foot_R0"])), 2)}
    m = res.motion
    gap = _aligned(path, scratch, settled)
    within = np.flatnonzero(gap > 0.01)
    # re-planned: from the first re-evaluation (the foot began to move) and from the last (the foot at rest,
    # the frames final), against the primitive generated anew from the tool's state there for the final frames
    ticks = [int(round(t / dt)) - 1 for t in m.get("regenerated_at_s") or []]
    replanned = {f"replanned_rmse_from_{name}_m": round(_rms_rows(path[tick + 1:], _replanned(run, targets, factor, tick)), 4)
                 for name, tick in (("first_regeneration", ticks[0]), ("last_regeneration", ticks[-1]))} if ticks else {}
    if ticks:
        replanned["last_regeneration_after_foot_rest_s"] = round((ticks[-1] + 1 - settled) * dt, 3)
    return {"status": res.status.value, "foot_moved_m": round(float(np.linalg.norm(foot[:3, 3] - run["foot0"])), 4),
            "regenerations": m.get("regenerations"), "final_position_error_m": round(float(np.linalg.norm(final[:3, 3] - scratch[-1])), 4),
            "final_heading_error_deg": round(heading_err, 2), **orientation,
            # the measure as first written: the whole executed path against the primitive generated from
            # the motion's start for the moved frames (nearest points); it includes the first half, which went
            # toward the foot where it was
            "path_rmse_to_scratch_m": round(_nearest_rmse(path, scratch), 4),
            "path_rmse_to_scratch_after_move_m": round(_nearest_rmse(path[moved_at:], scratch), 4),
            # where the tool was when the foot began to move, from the from-scratch path: the
            # executed first half went toward the old foot, so the rest starts this far off it
            "gap_to_scratch_at_move_m": round(_nearest_rmse(path[moved_at:moved_at + 1], scratch), 4),
            "gap_to_scratch_at_foot_rest_m": round(float(gap[0]), 4),
            # the same time window for both, from the foot move on (time-aligned), and from when the
            # foot came to rest: how fast the regenerated rest closes the gap the first half left
            "aligned_rmse_after_move_m": round(float(np.sqrt(np.mean(_aligned(path, scratch, moved_at) ** 2))), 4),
            "aligned_rmse_after_foot_rest_m": round(float(np.sqrt(np.mean(gap ** 2))), 4),
            "aligned_after_foot_rest_one_bridge_floor_m": round(_one_bridge_floor(float(gap[0]), len(gap), dt), 4),
            "seconds_to_within_1cm_after_foot_rest": round(float((within[-1] + 1 if within.size else 0) * dt), 2),
            **replanned,
            "jerk_violations": m.get("jerk_violations"), "safety_violations": len(m.get("violations", []) or []),
            "duration_s": m.get("duration")}


def run(domain, user) -> dict:
    return {action: moved_foot(domain, user, action) for action in BEFORE}
