"""The handover policy in the Panda's joint space: the high-dimensional setting in which a latent space can
matter (the benchmark's test of the claim that SLSPS needs fewer rollouts than the full-dimensional search).

The seed expresses the policy in the person's frame because that needs fewer parameters (3 or 4 per basis
function) than joint coordinates; with 3-4 rows a latent space of 2 barely reduces anything, so the
comparison does not discriminate there. Here each basis function carries the 7 joint angles (and the rail
position with a mobile base), 70-80 parameters in all, grouped a priori by the arm's segments. The
imitation policy is the demonstrations (person frame) placed at the person's position and solved joint by
joint with numpy IK (robots.panda_dh); a rollout's joint path is blended from the start configuration into
the basis path, clipped to the joint limits, and its tool point (numpy FK) is what the person sees. Points
inside the person's torso clearance, or lower than the pedestal's top, are not entered (the arm holds its
previous configuration there), like the Cartesian world's safety filter.

Conditioning on the observed person is a translation in the person frame and has no exact joint-space
counterpart, so this setting runs without it (the person stays where the rollouts found them).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from primitives.handover.slsps import SearchSettings, make_search
from primitives.handover.trajectory import BasisTrajectory, time_correlation
from robots.panda_dh import LOWER, UPPER, ik_position, tool_points
from robots.reaching import ReachingPerson

from .experiment import Run
from .learner import read_demos
from .model import TORSO_CLEARANCE, Plan, RolloutRecord, simulate_kinematic, to_person, to_world
from .spec import Spec
from .users import HandoverUser

HOME = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])  # robots/panda.yaml
LINK0_TO_SHOULDER = 0.333  # the pedestal's top (link 0) is this far below the arm's shoulder
JOINT_GROUPS = (("shoulder", (0, 1)), ("elbow", (2, 3)), ("wrist", (4, 5, 6)))
LATENT_DIM = 3  # the task-relevant space: the hand's position
FLOOR = 0.05  # m above the pedestal's top: the tool stays above it


def joint_groups(mobile: bool) -> tuple[tuple[str, tuple[int, ...]], ...]:
    return JOINT_GROUPS + ((("base", (7,)),) if mobile else ())


def settings(spec: Spec, mobile: bool) -> SearchSettings:
    L = spec.learning
    return SearchSettings(joint_groups(mobile), LATENT_DIM, L.initial_std, L.min_std, L.beta, L.keep,
                          L.vb_iterations, L.correlation)


def _link0_height(spec: Spec) -> float:
    return spec.robot.shoulder_height - LINK0_TO_SHOULDER


@lru_cache(maxsize=8)
def start_configuration(start: tuple[float, float, float], link0: float) -> np.ndarray:
    q, _ = ik_position(np.array(start) - np.array([0.0, 0.0, link0]), HOME, rest=HOME, iterations=300)
    return q


def _solve_path(points: np.ndarray, q0: np.ndarray) -> np.ndarray:
    """Joint path through ``points`` (T, 3) in the arm's base frame, each solve seeded by the previous one."""
    out, q = [], q0
    for p in points:
        q, _ = ik_position(p, q, rest=q0, iterations=30, tol=2e-3)  # 2 mm is plenty for a demonstration
        out.append(q)
    return np.array(out)


def imitation_mean(spec: Spec, mobile: bool, distance: float) -> np.ndarray:
    """Theta ((7 or 8) x b): the demonstrations, placed at the person's ``distance``, solved in joint space and
    fitted to the basis functions, averaged over the demonstrations (cached: the IK is the slow part)."""
    key = (str(spec.demos), spec.basis, tuple(spec.robot.start), spec.robot.shoulder_height, mobile, round(distance, 6))
    if key not in _IMITATIONS:
        _IMITATIONS[key] = _imitation(spec, mobile, distance)
    return _IMITATIONS[key].copy()


_IMITATIONS: dict = {}


def _imitation(spec: Spec, mobile: bool, distance: float) -> np.ndarray:
    data = read_demos(spec)
    arm, base = data["arm"], data["base"]
    link0 = _link0_height(spec)
    q0 = start_configuration(tuple(spec.robot.start), link0)
    traj = BasisTrajectory(spec.basis.count, arm.shape[1], spec.basis.duration, spec.basis.width)
    paths = []
    for k in range(len(arm)):
        world = to_world(arm[k], distance)  # fitted blended from its own start, like the Cartesian policy
        b = base[k][:, 0] if mobile else np.zeros(len(world))
        rel = world - np.column_stack([b, np.zeros(len(b)), np.full(len(b), link0)])
        q = _solve_path(rel, q0)
        paths.append(np.column_stack([q, b]) if mobile else q)
    return traj.fit(np.array(paths)).mean(axis=0).T  # (D, b)


def plan_joint_rollout(spec: Spec, theta: np.ndarray, mobile: bool, distance: float) -> Plan:
    """The tool path of joint-space parameters ``theta`` (D x b): blended from the start configuration,
    joint limits and rail range clipped, unsafe points not entered."""
    traj = BasisTrajectory(spec.basis.count, spec.basis.steps, spec.basis.duration, spec.basis.width)
    link0 = _link0_height(spec)
    q0 = start_configuration(tuple(spec.robot.start), link0)
    p0 = np.concatenate([q0, [0.0]]) if mobile else q0
    path = traj.path(np.asarray(theta, float).T, p0)  # (T, D), the policy's own trajectory
    q = np.clip(path[:, :7], LOWER, UPPER)
    base = np.clip(path[:, 7], *spec.robot.base_range) if mobile else np.zeros(len(q))
    tool = tool_points(q) + np.column_stack([base, np.zeros(len(base)), np.full(len(base), link0)])
    p = to_person(tool, distance)
    ok = (np.hypot(p[:, 0], p[:, 1]) >= TORSO_CLEARANCE + 0.05) & (tool[:, 2] >= link0 + FLOOR)
    for k in range(1, len(tool)):
        if not ok[k]:
            tool[k] = tool[k - 1]
    return Plan(np.arange(spec.basis.steps) * traj.dt, tool, base, path, 0.0, mobile)


@dataclass
class JointSpaceWorld:
    """The kinematic world for joint-space parameters: the person where the condition puts them."""

    spec: Spec
    user: HandoverUser
    rng: np.random.Generator

    def __post_init__(self) -> None:
        c = self.user.condition
        self.person = ReachingPerson(self.user.subject, c.standing, c.sling)

    def rollout(self, theta: np.ndarray) -> RolloutRecord:
        c = self.user.condition
        plan = plan_joint_rollout(self.spec, theta, c.mobile, c.distance)
        return simulate_kinematic(self.spec, plan, self.person, c.distance, self.rng)


def learn_joint_space(spec: Spec, user: HandoverUser, method: str, seed: int) -> Run:
    """The paper's schedule with joint-space parameters; the mean policy is evaluated after every iteration
    (not counted toward the budget), as in ``experiment.learn``."""
    c = user.condition
    rng = np.random.default_rng(seed)
    world = JointSpaceWorld(spec, user, np.random.default_rng(seed + 10_000))
    mean = imitation_mean(spec, c.mobile, c.distance)
    st = settings(spec, c.mobile)
    L = spec.learning
    if method == "cma-es":
        from .cmaes import CmaSearch

        search = CmaSearch(mean, st, int(rng.integers(1, 2 ** 31 - 1)), L.rollouts, time_correlation(mean.shape[1], st.correlation))
    else:
        search = make_search(method, mean, time_correlation(mean.shape[1], st.correlation), st, rng)
    run = Run()
    run.evaluation.append(world.rollout(search.M))
    for it in range(L.iterations):
        batch = []
        for _ in range(L.first_rollouts if it == 0 else L.rollouts):
            t0 = time.process_time()
            theta = search.sample(rng)
            t_sample = time.process_time() - t0
            rec = world.rollout(theta)
            if hasattr(search, "observe"):
                search.observe(theta, rec.cost)
            batch.append((theta, rec.cost))
            run.records.append(rec)
            run.iterations.append(it + 1)
            run.learn_seconds.append(t_sample)
        t0 = time.process_time()
        search.update([t for t, _ in batch], [cost for _, cost in batch])
        run.learn_seconds[-1] += time.process_time() - t0
        run.evaluation.append(world.rollout(search.M))
    return run
