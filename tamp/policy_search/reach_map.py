"""Where the Panda can hold the object out: a grid of tool positions (relative to the base's rail position)
at which pybullet's IK finds an offer pose for one of the sim world's orientation profiles, within the
joint limits and their margin, without self-collision. The kinematic (symbolic) world reads it so that the
paths it learns are paths the arm can execute in the sim world; a ball around the shoulder is more generous
than the Panda (low in front of a sitting person the gripper cannot point along the arm).

    python -m tamp.policy_search.reach_map --scene domains/handover/scene.yaml --out domains/handover/reach/panda_offer.npz
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from safeio import ArraySpec, InputProblem, read_npz

from ..errors import InputError

LOWER = (0.10, -0.56, 0.35)  # m, the grid's first cell centre (x, y relative to the base; z above the floor)
UPPER = (0.94, 0.28, 1.40)
STEP = 0.07


class ReachMap:
    """Nearest-cell lookup of the reachable grid; outside the grid is unreachable."""

    def __init__(self, origin: np.ndarray, step: float, reachable: np.ndarray):
        self.origin, self.step, self.reachable = np.asarray(origin, float), float(step), np.asarray(reachable, bool)

    def contains(self, rel: np.ndarray) -> np.ndarray:
        """(T,) whether each tool position ``rel`` (T, 3), relative to the base, is reachable."""
        idx = np.rint((np.atleast_2d(rel) - self.origin) / self.step).astype(int)
        inside = np.all((idx >= 0) & (idx < np.array(self.reachable.shape)), axis=1)
        out = np.zeros(len(idx), bool)
        i = idx[inside]
        out[inside] = self.reachable[i[:, 0], i[:, 1], i[:, 2]]
        return out


_MAPS: dict = {}


def load_reach_map(path: Path) -> ReachMap:
    if path not in _MAPS:
        try:
            data = read_npz(path, "reach map", {"origin": ArraySpec(shape=(3,)), "step": ArraySpec(shape=()),
                                                "reachable": ArraySpec(shape=(None, None, None))})
        except InputProblem as exc:
            raise InputError.at(exc.file, None, None, exc.message, exc.fix) from None
        _MAPS[path] = ReachMap(data["origin"], float(data["step"]), data["reachable"])
    return _MAPS[path]


def build(scene_path: Path, start: tuple[float, float, float], shoulder_height: float) -> dict[str, np.ndarray]:
    """Try every grid cell with pybullet's IK for each distinct offer orientation of the sim world's profiles,
    seeded by the neighbouring cell's solution, the one above, then the start configuration."""
    from dataclasses import replace

    from robots.robot import Robot
    from robots.scene import load_scene
    from robots.sim import SimSession

    from .sim_world import LIMIT_MARGIN, PITCHES, radial_frames, start_configuration

    scene = load_scene(scene_path)
    # the arm's own reach: the person out of the way, only fixed objects (the held object moves with the tool)
    scene = replace(scene, objects=tuple(o for o in scene.objects if not o.movable))
    if scene.person is not None:
        scene = replace(scene, person=replace(scene.person, pose=replace(scene.person.pose, xyz=(6.0, 6.0, 0.0))))
    xs, ys, zs = (np.arange(lo, hi + 1e-9, STEP) for lo, hi in zip(LOWER, UPPER))
    reachable = np.zeros((len(xs), len(ys), len(zs)), np.uint8)
    above: dict[tuple[int, int], np.ndarray] = {}  # the solution one cell higher (the sweep goes down)
    shoulder = np.array([0.0, 0.0, shoulder_height])
    with SimSession(scene) as session:
        robot = Robot(session, np.random.default_rng(0))
        home = np.array(scene.robot.home, float)
        q_start = start_configuration(robot, np.array(start), shoulder, home)
        lo, hi = robot.lower + LIMIT_MARGIN, robot.upper - LIMIT_MARGIN
        for k in range(len(zs) - 1, -1, -1):
            last = q_start
            for j in range(len(ys)):
                for i in (range(len(xs)) if j % 2 == 0 else range(len(xs) - 1, -1, -1)):  # a snake
                    point = np.array([xs[i], ys[j], zs[k]])
                    frames = {radial_frames(point[None], shoulder, pitch)[0].tobytes(): pitch for pitch in PITCHES}
                    seeds = [last] + [q for q in (above.get((i, j)), q_start) if q is not None]
                    q = _first_solution(robot, point, frames.values(), shoulder, seeds, lo, hi)
                    above[(i, j)] = q if q is not None else above.get((i, j))
                    if q is not None:
                        reachable[i, j, k], last = 1, q
    return {"origin": np.array(LOWER), "step": np.array(STEP), "reachable": reachable}


def _first_solution(robot, point, pitches, shoulder, seeds, lo, hi) -> np.ndarray | None:
    """An offer pose's IK solution at ``point`` for one of the orientation profiles from one of the seeds."""
    from .sim_world import radial_frames

    for pitch in pitches:  # the distinct orientations only: profiles agree where the radial pitch is unclipped
        goal = np.eye(4)
        goal[:3, :3], goal[:3, 3] = radial_frames(point[None], shoulder, pitch)[0], point
        for seed in seeds:
            res = robot.kin.ik(goal, rest=seeds[-1], seed=seed, iterations=20, restarts=0, solver_iterations=50)
            if res.success and np.all((res.q >= lo) & (res.q <= hi)) and robot.checker.valid(res.q):
                return res.q
    return None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", type=Path, default=Path("domains/handover/scene.yaml"))
    ap.add_argument("--start", type=float, nargs=3, default=(0.42, 0.0, 0.90))
    ap.add_argument("--shoulder-height", type=float, default=0.63)
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args(argv)
    data = build(a.scene, tuple(a.start), a.shoulder_height)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez(a.out, **data)
    print(f"{int(data['reachable'].sum())} of {data['reachable'].size} cells reachable -> {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
