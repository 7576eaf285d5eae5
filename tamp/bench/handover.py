"""``tamp bench handover``: the seed's 8 scenarios x 4 simulated subjects x seeds with the paper's schedule
(8 iterations x 10 rollouts, 20 in the first), SLSPS against the full-dimensional learner and CMA-ES, the
jerk cost, time-correlated exploration, conditioning on the observed person, and the issue's checks computed
from the measurements.

The sweep runs in the kinematic (symbolic) world; pybullet replays the learned policies of a subset (see
``handover_sim``). Subjects 1-2 with seeds 0-1 are the runs the settings were tuned on; every other run is
held out and reported separately.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from primitives.handover.costs import jerk_cost
from primitives.handover.teacher import ARRIVAL
from primitives.handover.trajectory import BasisTrajectory, min_jerk

from ..kinds import load_domain
from ..policy_search.experiment import KinematicWorld, Run, learn
from ..policy_search.joint_space import LATENT_DIM, joint_groups, learn_joint_space
from ..policy_search.model import plan_rollout
from ..policy_search.users import condition_of

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "handover"
SUBJECTS = ("subject1", "subject2", "subject3", "subject4")
TUNED_SUBJECTS, TUNED_SEEDS = ("subject1", "subject2"), (0, 1)
SCENARIOS = tuple(condition_of(standing, sling, mobile) for mobile in (False, True) for standing in (True, False)
                  for sling in (False, True))
GOOD = 0.15  # m: a good solution
AT = 4  # evaluation after iteration 4 = 50 rollouts (20 + 3 x 10)
CORRELATION_WEIGHT = 0.02  # of R in [0, 1]: its whole range costs about as much as ending 10 cm off (D ~ 0.008)
# the jerk prior on the mean update that goes with C = D + 0.5 S (slsps.smoothed_step), chosen on subjects 1-2
# with seeds 0-1: max jerk after iteration 1 / imitation 1.59 -> 1.05 there (held-out subjects 3-4, seeds
# 2-3: 1.49 -> 0.98) at the same final distance; 30 gave 1.04 / 0.98 with 0.3-0.5 cm more at 50 rollouts
JERK_SMOOTHING = 10.0
WINDOW = 5  # rollouts in the per-rollout learning curve's running median (Run.rollouts_to_by_rollout)


def _runs(spec, users, seeds, method, learner=learn, **kw) -> list[tuple[str, str, int, Run]]:
    out = []
    for cond in SCENARIOS:
        for name in SUBJECTS:
            for seed in seeds:
                user = replace(users[name], condition=cond)
                out.append((cond.label, name, seed, learner(spec, user, method, seed, **kw)))
    return out


def _joint_space(spec, users, seeds, budget: int) -> dict:
    """The same sweep with the policy in the Panda's joint space (70-80 parameters): the setting in which the
    latent space can matter. Subjects 1-2 with seeds 0-1 are where it was developed; the rest is held out."""
    runs = {m: _runs(spec, users, seeds, m, learner=learn_joint_space) for m in ("slsps", "full-dimensional", "cma-es")}
    out = {"parameters": {"fixed": 7 * spec.basis.count, "mobile": 8 * spec.basis.count},
           "groups": [name for name, _ in joint_groups(True)], "latent_dim": LATENT_DIM, "seeds": list(seeds)}
    for part, pick in (("all", lambda x: True), ("held_out", lambda x: not (x[1] in TUNED_SUBJECTS and x[2] in TUNED_SEEDS))):
        out[part] = {}
        for m, rs in runs.items():
            sel = [x for x in rs if pick(x)]
            summ = _summary(sel, budget)
            summ.pop("per_scenario")
            summ["mean_rollouts_to_0.10"] = round(statistics.mean(_rollouts_to(r, budget, 0.10) for *_, r in sel), 2)
            out[part][m] = summ
    out["safety_violations"] = int(sum(rec.violations for rs in runs.values() for *_, r in rs for rec in r.records))
    return out


def _dist(run: Run, iteration: int) -> float:
    return run.evaluation[min(iteration, len(run.evaluation) - 1)].final_distance


def _rollouts_to(run: Run, budget: int, threshold: float = GOOD) -> int:
    r = run.rollouts_to(threshold)
    return budget + 10 if r is None else r  # never: counted as the budget plus one iteration


def _by_rollout(run: Run, budget: int, threshold: float = GOOD) -> int:
    r = run.rollouts_to_by_rollout(threshold, WINDOW)
    return budget + 10 if r is None else r  # never: as for _rollouts_to


def _summary(runs, budget: int) -> dict:
    at50 = [_dist(r, AT) for *_, r in runs]
    final = [_dist(r, 99) for *_, r in runs]
    per_scenario = {}
    for label in dict.fromkeys(lab for lab, *_ in runs):
        sel = [r for lab, *_, r in runs if lab == label]
        per_scenario[label] = {"median_at_50": round(statistics.median(_dist(r, AT) for r in sel), 4),
                               "mean_final": round(statistics.mean(_dist(r, 99) for r in sel), 4),
                               "best_within_5_iterations": round(min(min(e.final_distance for e in r.evaluation[:AT + 2])
                                                                     for r in sel), 4)}
    return {"runs": len(runs), "median_at_50_rollouts": round(statistics.median(at50), 4),
            "mean_at_50_rollouts": round(statistics.mean(at50), 4), "mean_final": round(statistics.mean(final), 4),
            "mean_true_at_50_rollouts": round(statistics.mean(r.evaluation[min(AT, len(r.evaluation) - 1)].true_distance
                                                              for *_, r in runs), 4),
            "median_rollouts_to_0.15": statistics.median(_rollouts_to(r, budget) for *_, r in runs),
            "mean_rollouts_to_0.15": round(statistics.mean(_rollouts_to(r, budget) for *_, r in runs), 2),
            "never_reached_0.15": sum(1 for *_, r in runs if r.rollouts_to(GOOD) is None),
            "mean_rollouts_to_0.15_by_rollout": round(statistics.mean(_by_rollout(r, budget) for *_, r in runs), 2),
            "never_reached_0.15_by_rollout": sum(1 for *_, r in runs if r.rollouts_to_by_rollout(GOOD, WINDOW) is None),
            "distance_per_iteration": [round(statistics.median(_dist(r, k) for *_, r in runs), 4) for k in range(9)],
            "jerk_per_iteration": [round(statistics.mean(r.evaluation[min(k, len(r.evaluation) - 1)].jerk
                                                         for *_, r in runs), 5) for k in range(9)],
            "correlation_cost_per_iteration": [round(statistics.mean(r.evaluation[min(k, len(r.evaluation) - 1)].correlation
                                                                     for *_, r in runs), 4) for k in range(9)],
            "per_scenario": per_scenario}


def _floors(runs, first: int) -> dict:
    """The fewest rollouts to 0.15 m any learner could need under the schedule. Per iteration: 0 where the
    imitation is already within, else the first update (``first`` rollouts). Per rollout: inside iteration 1
    the rollouts are drawn from the initial distribution, the same for every learner, so the run's own
    running median there; else 3 rollouts after the first update (3 of the window of 5)."""
    per_it, per_roll = [], []
    for *_, r in runs:
        per_it.append(0 if r.evaluation[0].final_distance <= GOOD else first)
        d = [rec.final_distance for rec in r.records[:first]]
        k = next((k for k in range(WINDOW, first + 1) if float(np.median(d[k - WINDOW:k])) <= GOOD), first + 3)
        per_roll.append(k)
    return {"imitation_within_0.15": sum(1 for x in per_it if x == 0), "runs": len(per_it),
            "floor_rollouts_to_0.15": round(statistics.mean(per_it), 2),
            "floor_rollouts_to_0.15_by_rollout": round(statistics.mean(per_roll), 2)}


def _paired(a, b, at: int = AT) -> dict:
    """Mean and standard error of the per-run difference a - b of the true final distance after ``at``
    iterations (the same scenario, subject and seed)."""
    d = np.array([ra.evaluation[min(at, len(ra.evaluation) - 1)].true_distance
                  - rb.evaluation[min(at, len(rb.evaluation) - 1)].true_distance for (*_, ra), (*_, rb) in zip(a, b)])
    return {"mean_m": round(float(d.mean()), 4), "standard_error_m": round(float(d.std(ddof=1) / np.sqrt(len(d))), 4),
            "runs": len(d)}


def _latent_space(main, full, cmaes, first: int, budget: int) -> dict:
    """Why the latent space cannot show its 60 % here: the schedule's floor against the full-dimensional
    learner's count, and the paired differences at 50 rollouts, on the development and held-out runs."""
    out = {}
    for part, pick in (("development", lambda x: x[1] in TUNED_SUBJECTS and x[2] in TUNED_SEEDS),
                       ("held_out", lambda x: not (x[1] in TUNED_SUBJECTS and x[2] in TUNED_SEEDS))):
        m, f, c = ([x for x in rs if pick(x)] for rs in (main, full, cmaes))
        floors = _floors(f, first)
        full_it = statistics.mean(_rollouts_to(r, budget) for *_, r in f)
        full_roll = statistics.mean(_by_rollout(r, budget) for *_, r in f)
        out[part] = {**floors,
                     "best_possible_ratio_to_full": round(floors["floor_rollouts_to_0.15"] / full_it, 3),
                     "best_possible_ratio_to_full_by_rollout": round(floors["floor_rollouts_to_0.15_by_rollout"] / full_roll, 3),
                     "slsps_minus_full_at_50": _paired(m, f), "slsps_minus_cmaes_at_50": _paired(m, c)}
    return out


def _split(runs) -> tuple[list, list]:
    tuned = [x for x in runs if x[1] in TUNED_SUBJECTS and x[2] in TUNED_SEEDS]
    held = [x for x in runs if not (x[1] in TUNED_SUBJECTS and x[2] in TUNED_SEEDS)]
    return tuned, held


def _table2(runs) -> dict:
    """Final distance per scenario and subject (seed 0), the paper's Table 2."""
    table: dict[str, dict[str, float]] = {}
    for label, name, seed, r in runs:
        if seed == 0:
            table.setdefault(label, {})[name] = round(_dist(r, 99), 3)
    return table


def _shifted(spec, users, runs, shift: float, n: int = 10) -> dict:
    """The trained policies of the mobile scenarios (seed 0) served to the person standing ``shift`` m further,
    against the trained place, with and without conditioning on the observed person."""
    out = {}
    for conditioned in (True, False):
        gaps = []
        for label, name, seed, r in runs:
            if seed != 0 or not label.startswith("mobile"):
                continue
            s = r.session
            base_cond = replace(users[name], condition=condition_of(*_flags(label)))
            moved = replace(base_cond, condition=replace(base_cond.condition, distance=base_cond.condition.distance + shift))
            dists = []
            for user in (base_cond, moved):
                w = KinematicWorld(spec, user, np.random.default_rng(seed + 77))
                d = []
                for _ in range(n):
                    hand, x = w.observe()
                    theta = s.condition(s.mean(), hand, x) if conditioned else s.mean()
                    d.append(w.rollout(theta, x if conditioned else base_cond.condition.distance).true_distance)
                dists.append(float(np.mean(d)))
            gaps.append(dists[1] - dists[0])
        key = "conditioned" if conditioned else "unconditioned"
        out[key] = {"mean_gap_m": round(float(np.mean(gaps)), 4), "max_gap_m": round(float(np.max(gaps)), 4)}
    return out


def _retargeted_jerk(spec, label: str, run: Run) -> float:
    """S of the imitation policy re-targeted to where the learned policy ends: the demonstrated motion with its
    own timing, moved by s(t) (e' - e), s the demonstrations' minimum-jerk arrival. A policy that must end
    elsewhere than the demonstrations cannot be smoother than this (jerk grows with the distance travelled)."""
    mobile = label.startswith("mobile")
    cond = condition_of(*_flags(label))
    s = run.session
    start = np.array(spec.robot.start)
    imit = plan_rollout(spec, s.imitation, mobile, cond.distance, start).person_path
    learned = plan_rollout(spec, s.mean(), mobile, cond.distance, start).person_path
    traj = BasisTrajectory(spec.basis.count, spec.basis.steps, spec.basis.duration, spec.basis.width)
    ramp = min_jerk(traj.phase / ARRIVAL)[:, None]
    return jerk_cost(imit + ramp * (learned[-1] - imit[-1]), traj.dt, spec.costs.jerk_unit)


def _flags(label: str) -> tuple[bool, bool, bool]:
    base, posture, sling = label.split("/")
    return posture == "standing", sling == "sling", base == "mobile"


def run(quick: bool = False, plot: bool = False, out: Path | None = None) -> dict:
    t_start = time.process_time()
    domain = load_domain(DOMAIN)
    spec = domain.spec
    users = {name: domain.load_user(spec.users / f"{name}.yaml") for name in SUBJECTS}
    seeds = (0, 1) if quick else (0, 1, 2, 3, 4)
    L = spec.learning
    budget = L.first_rollouts + L.rollouts * (L.iterations - 1)

    main = _runs(spec, users, seeds, "slsps")
    full = _runs(spec, users, seeds, "full-dimensional")
    cmaes = _runs(spec, users, seeds, "cma-es")
    jerk_spec = replace(spec, costs=replace(spec.costs, jerk_weight=0.5),
                        learning=replace(spec.learning, smoothing=JERK_SMOOTHING))
    ab_seeds = seeds[:2]
    with_jerk = _runs(jerk_spec, users, ab_seeds, "slsps")
    corr_spec = replace(spec, costs=replace(spec.costs, correlation_weight=CORRELATION_WEIGHT))
    with_corr = _runs(corr_spec, users, ab_seeds, "slsps")
    distance_only = [x for x in main if x[2] in ab_seeds]
    uncorrelated = _runs(spec, users, ab_seeds[:1], "slsps", correlation=0.0)
    correlated = [x for x in main if x[2] == ab_seeds[0]]

    tuned, held = _split(main)
    methods = {"slsps": _summary(main, budget), "full-dimensional": _summary(full, budget),
               "cma-es": _summary(cmaes, budget)}
    records = [rec for *_, r in main + full + cmaes + with_jerk + with_corr + uncorrelated for rec in r.records]
    learn_ms = [1000 * t for *_, r in main for t in r.learn_seconds]

    def explore_jerk(runs):  # S of the exploratory rollouts of iteration 1 (before any update)
        return statistics.mean(rec.jerk for *_, r in runs for rec, it in zip(r.records, r.iterations) if it == 1)

    jerk_final = {k: statistics.mean(r.evaluation[-1].jerk for *_, r in v) for k, v in
                  (("distance_only", distance_only), ("with_jerk", with_jerk))}
    dist_final = {k: statistics.mean(_dist(r, 99) for *_, r in v) for k, v in
                  (("distance_only", distance_only), ("with_jerk", with_jerk))}
    imitation_jerk = statistics.mean(r.evaluation[0].jerk for *_, r in main)
    retargeted = {k: statistics.mean(_retargeted_jerk(spec, lab, r) for lab, *_, r in v)
                  for k, v in (("distance_only", distance_only), ("with_jerk", with_jerk))}
    after1 = {k: max(statistics.mean(r.evaluation[i].jerk for *_, r in v) for i in range(1, 9))
              for k, v in (("distance_only", distance_only), ("with_jerk", with_jerk))}
    shifted = _shifted(spec, users, main, 0.20)
    joint = _joint_space(spec, users, seeds[:1] if quick else seeds[:3], budget)
    seed0 = [x for x in main if x[2] == 0]
    m, f, c = methods["slsps"], methods["full-dimensional"], methods["cma-es"]
    held_s = _summary(held, budget)
    result = {
        "world": "symbolic (kinematic reaching person, 2 cm tracking noise per axis); pybullet subset: handover_sim",
        "schedule": {"iterations": L.iterations, "first": L.first_rollouts, "per_iteration": L.rollouts,
                     "budget": budget, "seeds": list(seeds), "subjects": list(SUBJECTS)},
        "methods": methods,
        "tuned": _summary(tuned, budget) if tuned else None,
        "held_out": held_s,
        "table2_final_distance_seed0": _table2(main),
        "jerk_cost": {"smoothing_with_0.5S": JERK_SMOOTHING,
                      "final_jerk_distance_only": round(jerk_final["distance_only"], 5),
                      "final_jerk_with_0.5S": round(jerk_final["with_jerk"], 5),
                      "jerk_reduction": round(1 - jerk_final["with_jerk"] / jerk_final["distance_only"], 3),
                      "final_distance_distance_only": round(dist_final["distance_only"], 4),
                      "final_distance_with_0.5S": round(dist_final["with_jerk"], 4),
                      "imitation_jerk": round(imitation_jerk, 5),
                      "retargeted_imitation_jerk_distance_only": round(retargeted["distance_only"], 5),
                      "retargeted_imitation_jerk_with_0.5S": round(retargeted["with_jerk"], 5),
                      "max_mean_jerk_after_iteration_1_distance_only": round(after1["distance_only"], 5),
                      "max_mean_jerk_after_iteration_1_with_0.5S": round(after1["with_jerk"], 5)},
        "correlation_cost": {"weight": CORRELATION_WEIGHT,
                             **{f"{key}_{k}": round(statistics.mean(f(r) for *_, r in v), 4)
                                for k, v in (("distance_only", distance_only), ("with_R", with_corr))
                                for key, f in (("final_R", lambda r: r.evaluation[-1].correlation),
                                               ("final_distance", lambda r: _dist(r, 99)),
                                               ("final_jerk", lambda r: r.evaluation[-1].jerk))},
                             "imitation_R": round(statistics.mean(r.evaluation[0].correlation for *_, r in main), 4)},
        "exploration_jerk": {"correlated": round(explore_jerk(correlated), 5),
                             "uncorrelated": round(explore_jerk(uncorrelated), 5)},
        "person_20cm_further": shifted,
        "latent_space": _latent_space(main, full, cmaes, L.first_rollouts, budget),
        "joint_space": joint,
        "safety_violations": int(sum(rec.violations for rec in records)),
        "learning_ms_per_rollout": {"mean": round(statistics.mean(learn_ms), 3), "max": round(max(learn_ms), 3)},
        "cpu_seconds": None,
    }
    checks = {
        "good_within_5_iterations_every_scenario": all(v["median_at_50"] <= GOOD for v in m["per_scenario"].values()),
        "mean_final_32_runs_le_0.20": statistics.mean(_dist(r, 99) for *_, r in seed0) <= 0.20,
        "below_0.10_within_a_run": any(min(e.final_distance for e in r.evaluation) < 0.10 for *_, r in main),
        "median_at_50_le_0.10": m["median_at_50_rollouts"] <= 0.10,
        "no_scenario_above_0.15": max(v["median_at_50"] for v in m["per_scenario"].values()) <= 0.15,
        "latent_le_60pct_rollouts_of_full": m["mean_rollouts_to_0.15"] <= 0.6 * f["mean_rollouts_to_0.15"],
        "latent_le_60pct_rollouts_of_full_by_rollout": m["mean_rollouts_to_0.15_by_rollout"]
        <= 0.6 * f["mean_rollouts_to_0.15_by_rollout"],
        "latent_no_worse_than_cmaes_at_50": m["mean_true_at_50_rollouts"] <= c["mean_true_at_50_rollouts"],
        "joint_space_latent_le_60pct_rollouts_of_full": joint["all"]["slsps"]["mean_rollouts_to_0.15"]
        <= 0.6 * joint["all"]["full-dimensional"]["mean_rollouts_to_0.15"],
        "joint_space_latent_no_worse_than_cmaes_at_50": joint["all"]["slsps"]["mean_true_at_50_rollouts"]
        <= joint["all"]["cma-es"]["mean_true_at_50_rollouts"],
        "jerk_cost_lowers_jerk_30pct": result["jerk_cost"]["jerk_reduction"] >= 0.30,
        "jerk_cost_distance_price_le_2cm": dist_final["with_jerk"] - dist_final["distance_only"] <= 0.02,
        "jerk_after_iteration_1_le_1.1_imitation_with_0.5S": after1["with_jerk"] <= 1.1 * imitation_jerk,
        "jerk_after_iteration_1_le_1.1_imitation_distance_only": after1["distance_only"] <= 1.1 * imitation_jerk,
        "jerk_after_iteration_1_le_1.1_retargeted_imitation_with_0.5S": after1["with_jerk"] <= 1.1 * retargeted["with_jerk"],
        "jerk_after_iteration_1_le_1.1_retargeted_imitation_distance_only":
            after1["distance_only"] <= 1.1 * retargeted["distance_only"],
        "correlated_exploration_smoother": explore_jerk(correlated) < explore_jerk(uncorrelated),
        "served_20cm_further_within_2cm": shifted["conditioned"]["max_gap_m"] <= 0.02,
        "no_safety_violations": result["safety_violations"] == 0 and joint["safety_violations"] == 0,
        "held_out_median_at_50_le_0.10": held_s["median_at_50_rollouts"] <= 0.10,
    }
    from .handover_sim import learn_in_sim, replay

    sim = {"replay": replay(domain, users, main)}
    if not quick:  # the same seed-0 sweep learned without the reach map (the ball of reach only), replayed
        from ..policy_search.domain import HandoverDomain

        ball_spec = replace(spec, robot=replace(spec.robot, reach_map=None))
        ball = _runs(ball_spec, users, (0,), "slsps")
        sim["replay_without_reach_map"] = {**replay(HandoverDomain(ball_spec), users, ball),
                                           "kinematic_mean_final": round(statistics.mean(_dist(r, 99) for *_, r in ball), 4),
                                           "kinematic_median_at_50": round(statistics.median(_dist(r, AT) for *_, r in ball), 4)}
    if not quick:
        sim["learning"] = learn_in_sim(domain, replace(users["subject1"], condition=condition_of(True, True, False)))
    result["sim"] = sim
    checks["sim_no_safety_violations"] = sim["replay"]["violations"] == 0 and sim.get(
        "replay_without_reach_map", {}).get("violations", 0) == 0 and all(
        v.get("violations", 0) == 0 for v in sim.values() if "rows" not in v)
    result["checks"] = checks
    if plot:
        from .handover_plot import plot as draw

        result["plot"] = str(draw(main, full, cmaes, distance_only, with_jerk, out or Path("out") / "handover_fig2.png").resolve())
    result["cpu_seconds"] = round(time.process_time() - t_start, 1)
    return result
