"""`tamp bench motion`: the robot layer's speed and reliability on the shoe-fitting scene.

Collision-check time; OMPL transit (RRTConnect + simplification) over random
queries between the table and the person, against the straight joint-space line
as the baseline; toppra time per 100 grid points; ruckig update time; IK success
and time. The Panda is measured in full, the iiwa (same scene, other robot) on a
smaller sample to show the stack is portable.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

SCENE = Path(__file__).resolve().parents[2] / "domains" / "shoe_fitting" / "scene.yaml"

# Regions the queries start and end in (tool positions, m): above the table, and above and on
# either side of the person's raised foot; going from one side of the foot to the other
# must get around the leg. Goals in collision are dropped before planning.
REGIONS = {"table": ((0.40, -0.45, 0.46), 0.08), "above_foot": ((0.58, 0.10, 0.62), 0.06),
           "right_of_foot": ((0.58, 0.34, 0.45), 0.06), "left_of_foot": ((0.58, -0.14, 0.45), 0.05)}
PAIRS = (("table", "above_foot"), ("table", "right_of_foot"), ("right_of_foot", "left_of_foot"),
         ("table", "left_of_foot"), ("right_of_foot", "above_foot"))


def _tool_goal(rng: np.random.Generator, region: str) -> np.ndarray:
    centre, spread = REGIONS[region]
    g = np.eye(4)
    yaw = rng.uniform(-np.pi / 2, np.pi / 2)
    c, s = np.cos(yaw), np.sin(yaw)
    g[:3, :3] = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])  # pointing down, any heading
    g[:3, 3] = np.array(centre) + rng.uniform(-spread, spread, 3)
    return g


def _med_us(values: list[float]) -> float:
    return round(statistics.median(values) * 1e6, 2) if values else float("nan")


def _measure(robot_name: str, n_queries: int, n_ik: int, n_checks: int, seed: int) -> dict:
    from robots.collision import CollisionChecker
    from robots.kinematics import Kinematics
    from robots.scene import load_scene
    from robots.sim import SimSession
    from robots.timing import densify, scaled_limits, time_path
    from robots.tracking import OnlineTracker
    from robots.transit import _segment_free, path_length, plan_transit

    rng = np.random.default_rng(seed)
    scene = load_scene(SCENE, robot_override=robot_name)
    with SimSession(scene) as s:
        desc = scene.robot
        lo, hi = np.array(desc.limits.lower), np.array(desc.limits.upper)
        cc, kin = CollisionChecker(s, scene.scene_margin, scene.person_margin), Kinematics(s.robot)
        # collision checks at random configurations
        times = []
        for _ in range(n_checks):
            q = rng.uniform(lo, hi)
            t0 = time.perf_counter()
            cc.valid(q)
            times.append(time.perf_counter() - t0)
        out: dict = {"collision_check_median_us": _med_us(times), "collision_checks": n_checks}
        # IK at random poses in the task regions (success = within 2 mm / 0.02 rad and inside the limits)
        ik_ok, ik_t, goals = 0, [], {r: [] for r in REGIONS}
        names = list(REGIONS)
        for i in range(n_ik):
            region = names[i % len(names)]
            g = _tool_goal(rng, region)
            t0 = time.perf_counter()
            res = kin.ik(g, rng=rng)
            ik_t.append(time.perf_counter() - t0)
            ik_ok += res.success
            if res.success and cc.valid(res.q):
                goals[region].append(res.q)
        # IK on poses known to be reachable (forward kinematics of random configurations),
        # started from home: this measures the solver, the task regions above measure the scene
        reach_ok, reach_t = 0, []
        for _ in range(n_ik):
            pose = kin.fk(rng.uniform(lo, hi))
            t0 = time.perf_counter()
            reach_ok += kin.ik(pose, seed=np.array(desc.home), rng=rng).success
            reach_t.append(time.perf_counter() - t0)
        out.update({"ik_success_rate": round(reach_ok / n_ik, 4), "ik_median_ms": round(statistics.median(reach_t) * 1e3, 3),
                    "ik_task_region_success_rate": round(ik_ok / n_ik, 4),
                    "ik_task_region_median_ms": round(statistics.median(ik_t) * 1e3, 3), "ik_queries": n_ik})
        # transit queries between the regions, cycling through PAIRS
        plan_t, simp_t, total_t, ok, direct_ok, lengths = [], [], [], 0, 0, []
        person_regions = [r for r in names if r != "table" and goals[r]]
        pairs = [p for p in PAIRS if goals[p[0]] and goals[p[1]]]
        for i in range(n_queries):
            ra, rb = pairs[i % len(pairs)]
            k = i // len(pairs)
            a, b = goals[ra][k % len(goals[ra])], goals[rb][(k + 1) % len(goals[rb])]
            if i % 2:
                a, b = b, a
            direct_ok += _segment_free(cc.valid, a, b, 0.05)
            t0 = time.perf_counter()
            res = plan_transit(cc.valid, a, b, lo, hi, rng, "RRTConnect", 2.0, simplify=True, try_direct=False)
            total_t.append(time.perf_counter() - t0)
            if res.success:
                ok += 1
                plan_t.append(res.plan_time)
                simp_t.append(res.simplify_time)
                lengths.append(path_length(res.path))
        out.update({
            "transit_queries": n_queries, "transit_planner": "RRTConnect", "transit_time_budget_s": 2.0,
            "transit_success_rate": round(ok / n_queries, 4),
            "transit_median_ms": round(statistics.median(total_t) * 1e3, 2),
            "transit_plan_median_ms": round(statistics.median(plan_t) * 1e3, 2) if plan_t else None,
            "transit_simplify_median_ms": round(statistics.median(simp_t) * 1e3, 2) if simp_t else None,
            "transit_path_length_median_rad": round(statistics.median(lengths), 3) if lengths else None,
            "baseline_straight_line_free_rate": round(direct_ok / n_queries, 4),
        })
        # toppra: time per solve with 100 grid points, on the joint paths of the transit queries
        v, a = scaled_limits(desc.limits, 1.0)
        tp_t = []
        for i in range(min(20, n_queries)):
            path = densify(np.vstack([goals["table"][i % len(goals["table"])], desc.home,
                                      goals[person_regions[0]][i % len(goals[person_regions[0]])]]))
            tp_t.append(time_path(path, v, a, 0.01, gridpoints=100, check=False).solve_time)
        out["toppra_ms_per_100_gridpoints"] = round(statistics.median(tp_t) * 1e3, 3)
        # ruckig: one update per control cycle while the target jumps (a moving frame); the first
        # update after each jump recomputes the whole jerk-limited trajectory
        tr = OnlineTracker(desc.dof, s.dt, v, a, np.asarray(desc.limits.jerk) * 0.5)
        tr.start(np.array(desc.home))
        targets = [goals[r][i % len(goals[r])] for i in range(12) for r in ("table", person_regions[i % len(person_regions)])]
        targets.append(np.array(desc.home))
        for k, target in enumerate(targets):
            tr.retarget(target)
            for _ in range(25 if k < len(targets) - 1 else 10_000):
                tr.step()
                if tr.finished:
                    break
        out["ruckig_update_median_us"] = _med_us(tr.update_times)
        out["ruckig_retarget_median_us"] = _med_us(tr.retarget_times)
        out["ruckig_retarget_max_us"] = round(max(tr.retarget_times) * 1e6, 2)
        out["ruckig_updates"] = len(tr.update_times)
        out["ruckig_retargets"] = len(tr.retarget_times)
    return out


def run(quick: bool = False) -> dict:
    panda = _measure("panda", n_queries=12 if quick else 60, n_ik=40 if quick else 200, n_checks=200 if quick else 1000, seed=0)
    iiwa = _measure("iiwa", n_queries=6 if quick else 20, n_ik=20 if quick else 100, n_checks=100 if quick else 500, seed=1)
    return {**panda, "robot": "panda", "scene": "domains/shoe_fitting/scene.yaml", "quick": quick,
            "portability": {"iiwa": iiwa}}
