"""`tamp bench shoe-sim`: shoe-fitting episodes in the pybullet sim world, per shipped user.

For every user in domains/shoe_fitting/users over N seeds: goal rate, safety
violations, real-time factor (simulated / wall seconds of the world's steps; the
CPU-time version is given too because the machine is shared), the speed levels
the planner chose against the user's preference, and motion durations per speed
level. A controlled sweep runs every motion primitive from the same state at each
speed level, so the duration ratios can be compared with the domain's duration
factors. A few episodes on the KUKA iiwa (the scene's robot line overridden)
show the domain is portable.
"""

from __future__ import annotations

import statistics
import time
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from . import moving_foot

SHOE = Path(__file__).resolve().parents[2] / "domains" / "shoe_fitting" / "domain.yaml"


def _episode(domain, user, seed: int, robot: str | None = None, dynamics: bool = False) -> dict:
    from ..sdk import StepStatus, WorldConfig
    from ..executive import run_episode
    from ..symbolic.worlds.sim import SimWorld

    world = SimWorld(domain.model, WorldConfig("sim", user, np.random.default_rng(seed), dynamics=dynamics), robot=robot)
    try:
        cpu0 = time.process_time()
        ep = run_episode(domain, user, world)
        cpu = time.process_time() - cpu0
        violations = sum(len(l.result.motion.get("violations", []) or []) for l in ep.lines)
        stopped = sum(l.result.status is StepStatus.STOPPED for l in ep.lines)
        motions = [(l.step.action, l.step.speed, l.result.motion.get("duration")) for l in ep.lines
                   if l.step.speed is not None and l.result.motion.get("duration") is not None]
        min_dist = [l.result.motion["min_person_distance"] for l in ep.lines
                    if l.result.motion.get("min_person_distance") is not None]
        tracking = [l.result.motion["tracking_rmse_m"] for l in ep.lines if "tracking_rmse_m" in l.result.motion]
        contact = [l.result.motion["peak_person_contact_n"] for l in ep.lines if "peak_person_contact_n" in l.result.motion]
        return {"goal": ep.succeeded, "status": ep.status.value, "steps": ep.steps, "replans": ep.replans,
                "violations": violations + stopped, "sim_s": world.sim_time, "wall_s": world.wall_time,
                "cpu_s": cpu, "motions": motions, "min_person_distance": min(min_dist) if min_dist else None,
                "tracking": tracking, "contact": contact,
                "reason": ep.reason}
    finally:
        world.close()


def _speed_sweep(domain, user) -> dict:
    """Each primitive from the same state at every speed level: durations and ratios to medium."""
    from ..sdk import Step, WorldConfig
    from ..symbolic.worlds.sim import SimWorld

    sequence = [("grasp_shoe", ("shoe",)), ("approach_foot", ("shoe", "right_foot")),
                ("insert_shoe", ("shoe", "right_foot")), ("release_shoe", ("shoe", "right_foot"))]
    levels = domain.model.speed.levels
    durations: dict[str, dict[str, float]] = defaultdict(dict)
    retimed: dict[str, dict[str, float]] = defaultdict(dict)
    path_rmse: dict[str, dict[str, float]] = defaultdict(dict)
    for level in levels:
        # a person who never reacts, so every level sees the same geometry
        world = SimWorld(domain.model, WorldConfig("sim", calm_user(domain, user, level), np.random.default_rng(0)))
        try:
            for action, args in sequence:
                res = world.execute(Step(action, args, level, None))
                durations[action][level] = round(float(res.motion.get("duration", float("nan"))), 3)
                retimed[action][level] = res.motion.get("retimed_fraction")
                path_rmse[action][level] = res.motion.get("path_rmse_m")
        finally:
            world.close()
    factors = dict(domain.model.speed.duration_factors)
    ratios = {a: {lv: round(d[lv] / d["medium"], 3) for lv in levels if "medium" in d and d["medium"] > 0}
              for a, d in durations.items()}
    worst = {lv: round(max(abs(r[lv] / factors[lv] - 1.0) for r in ratios.values()), 4) for lv in levels}
    return {"durations_s": dict(durations), "ratio_to_medium": ratios,
            "duration_factors": {lv: factors.get(lv) for lv in levels},
            "worst_ratio_error_vs_factor": worst,
            "retimed_fraction": dict(retimed), "path_rmse_m": dict(path_rmse),
            "max_path_rmse_m": max(v for d in path_rmse.values() for v in d.values() if v is not None)}


def calm_user(domain, user, level: str):
    """``user`` preferring ``level`` who never reacts, so every run sees the same geometry."""
    from ..symbolic.model import Prob

    return type(user)(name="calm", speed=level, verbosity=user.verbosity, responses=tuple(
        (a.name, tuple((o.name, Prob("const", 0.0)) for o in a.outcomes if o.person)) for a in domain.model.actions))


def run(quick: bool = False, domain_path: Path | None = None, seeds: int | None = None) -> dict:
    from ..kinds import load_domain

    domain = load_domain(domain_path or SHOE)
    users_dir = Path(domain.source).parent / "users"
    n = seeds or (3 if quick else 20)
    per_user = {}
    for path in sorted(users_dir.glob("*.yaml")):
        user = domain.load_user(path)
        runs = [_episode(domain, user, seed) for seed in range(n)]
        speeds = Counter(s for r in runs for _, s, _ in r["motions"])
        by_level: dict[str, list[float]] = defaultdict(list)
        for r in runs:
            for _, s, d in r["motions"]:
                by_level[s].append(d)
        sim, wall, cpu = (sum(r[k] for r in runs) for k in ("sim_s", "wall_s", "cpu_s"))
        dists = [r["min_person_distance"] for r in runs if r["min_person_distance"] is not None]
        per_user[user.name] = {
            "episodes": n, "preferred_speed": user.speed,
            "goal_rate": round(sum(r["goal"] for r in runs) / n, 4),
            "safety_violations": sum(r["violations"] for r in runs),
            "real_time_factor": round(sim / wall, 2) if wall else None,
            "real_time_factor_cpu": round(sim / cpu, 2) if cpu else None,
            "speeds_used": dict(speeds),
            "speed_match_rate": round(speeds.get(user.speed, 0) / max(1, sum(speeds.values())), 4),
            "mean_motion_duration_s": {k: round(statistics.mean(v), 3) for k, v in by_level.items()},
            "mean_steps": round(statistics.mean(r["steps"] for r in runs), 2),
            "mean_replans": round(statistics.mean(r["replans"] for r in runs), 2),
            "min_person_distance_m": round(min(dists), 4) if dists else None,
            "failures": [f"seed {i}: {r['status']} ({r['reason']})" for i, r in enumerate(runs) if not r["goal"]][:5],
        }
    dynamics = {}
    for path in sorted(users_dir.glob("*.yaml")):
        user = domain.load_user(path)
        runs = [_episode(domain, user, seed, dynamics=True) for seed in range(n)]
        tracking = [t for r in runs for t in r["tracking"]]
        sim, wall, cpu = (sum(r[k] for r in runs) for k in ("sim_s", "wall_s", "cpu_s"))
        dynamics[user.name] = {
            "episodes": n, "goal_rate": round(sum(r["goal"] for r in runs) / n, 4),
            "safety_violations": sum(r["violations"] for r in runs),
            "tracking_rmse_m_median": round(statistics.median(tracking), 5) if tracking else None,
            "tracking_rmse_m_max": round(max(tracking), 5) if tracking else None,
            "peak_person_contact_n": round(max((c for r in runs for c in r["contact"]), default=0.0), 3),
            "real_time_factor": round(sim / wall, 2) if wall else None,
            "real_time_factor_cpu": round(sim / cpu, 2) if cpu else None,
            "failures": [f"seed {i}: {r['status']} ({r['reason']})" for i, r in enumerate(runs) if not r["goal"]][:5]}
    default = domain.default_user()
    iiwa_runs = [_episode(domain, default, seed, robot="iiwa") for seed in range(2 if quick else 5)]
    return {
        "domain": str(domain.source), "seeds_per_user": n, "users": per_user,
        "speed_sweep": _speed_sweep(domain, default),
        "dynamics": dynamics,
        "moving_foot": moving_foot.run(domain, default),
        "iiwa": {"episodes": len(iiwa_runs), "goal_rate": round(sum(r["goal"] for r in iiwa_runs) / len(iiwa_runs), 4),
                 "safety_violations": sum(r["violations"] for r in iiwa_runs),
                 "failures": [f"seed {i}: {r['status']} ({r['reason']})" for i, r in enumerate(iiwa_runs) if not r["goal"]][:5]},
        "quick": quick,
    }
