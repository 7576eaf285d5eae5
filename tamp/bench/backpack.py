"""Backpack request MDP (seed 000), pybullet first.

- ``sim``: the deployed policy (what `tamp learn` caches: stages 1-3, Q(EXECUTE) as the domain's
  ``exact_execute`` sets it: exact in the shipped domain) run by the executive in the pybullet world,
  100 seeds per shipped person, with the paper's Table I beside 10-trial blocks; the fraction of start
  poses already feasible.
- ``variants``: the paper's variant and the exact variant (Q(EXECUTE) = its average cost) frozen,
  side by side on the same pybullet seeds; the baseline executes at once (no requests).
- ``classifier``: the deployed and the stage-1 classifiers on 200 fresh pybullet-labelled poses
  (precision, recall, calibration).
- ``fig4``: the paper's Fig. 4 protocol in the simulation model (40 runs, p in {10, 50, 100, 150},
  30,000 iterations, 2,500 evaluation episodes every 2,500 iterations), both variants at p = 150.
- ``second_visit``: the broken-arm person over two visits through the person-profile store.

Every comparison with the paper is two-sided: a policy that solves an easier problem fails it too.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "backpack" / "domain.yaml"
# The paper: Fig. 4 (text) "reward and number of actions converge to values close to -1 and 2.5";
# its error bars are not given as numbers, so the spread is Table I's standard deviation (0.67).
PAPER_FIG4 = {"reward": -1.0, "actions": 2.5, "spread": 0.67}
PAPER_TABLE1 = {"reward": {"mean": -1.5, "std": 0.67}, "actions": {"mean": 3.5, "std": 0.67}, "success": 1.0}
ACTIONS_RANGE = (1.5, 3.5)  # the paper's range of actions per episode, 2.5 +- 1.0
TARGETS = {"cooperative": 0.97, "noisy": 0.93, "reluctant": 0.93, "broken_arm": 0.90}
FIG4_SEEDS = range(1000, 1040)  # never used while choosing settings (seeds 0-3 were)


def run(quick: bool = False, plot: bool = False, out: Path | None = None) -> dict:
    from ..kinds import load_domain
    from ..request_mdp.learn import load_or_train

    domain = load_domain(DOMAIN)
    spec = domain.spec
    t0 = time.process_time()
    q, s1 = load_or_train(spec)  # trains and caches stages 1-3 when missing, as `tamp learn` would
    result: dict = {"setting": {"p": spec.features.p, "iterations": spec.learning.iterations,
                                "exact_execute": spec.learning.exact_execute,
                                "active_labels": spec.learning.active_labels},
                    "load_or_train_cpu_seconds": round(time.process_time() - t0, 2)}
    seeds = range(10) if quick else range(100)
    result["sim"] = sim_block(domain, seeds)
    result["variants"] = variants_block(domain, s1, seeds)
    result["classifier"] = classifier_block(spec, s1, 40 if quick else 200)
    result["fig4"] = fig4_block(spec, s1, quick)
    result["second_visit"] = second_visit_block(domain, 10 if quick else 50)
    result["claims"] = _claims(result)
    if plot:
        result["plot"] = str(_plot(result["fig4"]["curves"], out or Path("out") / "backpack_fig4.png").resolve())
    return result


def _episode_reward(spec, user, episode) -> tuple[float, int, int]:
    """Reward (units of C, with the person's costs), actions and raise requests of one executive episode."""
    costs = {**spec.request_costs, **dict(user.costs)}
    actions = [line.step.action for line in episode.lines if line.step is not None]
    requests = sum(costs[a] for a in actions if a in costs)
    executed = spec.execute.name in actions
    outcome = (-spec.cost.success if episode.succeeded else -spec.cost.failed) if executed else 0.0
    return outcome - requests, len(actions), actions.count("raise_right_arm")


def sim_block(domain, seeds) -> dict:
    """`tamp run --world sim --seed s` for every shipped person and seed (with in-episode refinement),
    each episode a sweep job (:func:`sim_episode`)."""
    from ..sweep.distribute import map_jobs

    spec = domain.spec
    users = {}
    t0, w0 = time.process_time(), time.perf_counter()  # CPU of this process: with workers, most is theirs
    paths = sorted(spec.users.glob("*.yaml"))
    episodes = map_jobs(sim_episode, [(str(path), s) for path in paths for s in seeds])
    for k, path in enumerate(paths):
        user = domain.load_user(path)
        mine = episodes[k * len(seeds):(k + 1) * len(seeds)]
        r, a, raises, ok = (np.array(c, dtype=float) for c in zip(*(e[:4] for e in mine)))
        start_ok = [e[4] for e in mine]
        causes = [e[5] for e in mine if e[5]]
        p_exec = np.array([e[6] for e in mine])
        ran = ~np.isnan(p_exec)
        blocks = [{"reward": _ms(r[i:i + 10], "std"), "actions": _ms(a[i:i + 10], "std"),
                   "success": round(float(ok[i:i + 10].mean()), 2)} for i in range(0, len(r) - 9, 10)]
        users[path.stem] = {"episodes": len(r), "success": round(float(ok.mean()), 4),
                            "success_se": round(float(ok.std(ddof=1) / np.sqrt(len(ok))), 4),
                            "actions": _ms(a), "reward": _ms(r), "raise_requests": round(float(raises.mean()), 3),
                            "start_feasible_in_pybullet": round(float(np.mean(start_ok)), 3),
                            "declared_costs": dict(user.costs), "table1_blocks": blocks,
                            "failures": {c: causes.count(c) for c in FAILURE_CAUSES if c in causes},
                            "mean_p_success_where_executed": {
                                "succeeded": _mean(p_exec[ran & (ok > 0)]), "failed": _mean(p_exec[ran & (ok == 0)])}}
    return {"world": "sim (pybullet, executive, in-episode refinement)", "seeds_per_user": len(seeds),
            "paper_table1": PAPER_TABLE1, "users": users,
            "cpu_seconds": round(time.process_time() - t0, 1), "wall_seconds": round(time.perf_counter() - w0, 1)}


def _worker_domain():
    from ..kinds import load_domain
    from ..sweep.distribute import resource

    return resource(("domain", str(DOMAIN)), lambda: load_domain(DOMAIN))


def _worker_check(spec):
    from ..request_mdp.simrefine import StrapCheck
    from ..sweep.distribute import resource

    return resource(("strap check", str(spec.root)), lambda: StrapCheck(spec))


def sim_episode(item: tuple[str, int]) -> tuple:
    """One pybullet episode (user file, seed) as a sweep job: (reward, actions, raise requests, success,
    whether the start pose was feasible, why it failed (:func:`failure_cause`, "" on success), the deployed
    classifier's p(success) where EXECUTE ran (nan when it did not)); the world and its pybullet client
    are the episode's, the strap check's client the worker's."""
    from ..executive import run_seeded
    from ..request_mdp.learn import load_or_train

    path, seed = item
    domain = _worker_domain()
    spec = domain.spec
    user = domain.load_user(Path(path))
    ep = run_seeded(domain, user, "sim", seed)
    first = ep.lines[0].state
    feasible = _worker_check(spec).feasible(_pose(first))
    cause = failure_cause(spec, ep)
    executed = [line for line in ep.lines if line.step is not None and line.step.action == spec.execute.name]
    p_exec = float(load_or_train(spec)[1].classifier.probability(_pose(executed[-1].state)[None])[0]) if executed else float("nan")
    return (*_episode_reward(spec, user, ep), bool(ep.succeeded), bool(feasible), cause, p_exec)


def _pose(state: dict) -> np.ndarray:
    return np.array(state["shoulder"] + state["elbow"] + state["hand"])


# Why a pybullet episode failed, from the EXECUTE step's result (SimWorld.run_strap): the strap check
# said no at the pose the policy executed at (the classifier was wrong there), the transit to the arm,
# the safety monitor, a motion that ran but left the strap off, or no EXECUTE within max_steps.
FAILURE_CAUSES = ("strap check infeasible where executed", "no path to the arm", "safety stop",
                  "motion ran, strap not on", "stopped by the executive", "no execute within max_steps")


def failure_cause(spec, episode) -> str:
    """One of FAILURE_CAUSES for a failed episode, "" for a successful one."""
    if episode.succeeded:
        return ""
    runs = [line for line in episode.lines if line.step is not None and line.step.action == spec.execute.name]
    if not runs:
        return FAILURE_CAUSES[5]
    r = runs[-1].result
    status = r.status.value
    if status == "failed":
        return FAILURE_CAUSES[1] if r.reason.startswith("no path to the arm") else FAILURE_CAUSES[0]
    return {"stopped": FAILURE_CAUSES[2], "preempted": FAILURE_CAUSES[4]}.get(status, FAILURE_CAUSES[3])


def variants_block(domain, s1, seeds) -> dict:
    """Frozen policies on the same pybullet seeds: the paper's variant (Q(EXECUTE) approximated), the
    exact one (its average cost), both stage 2 on the deployed stage-3 models, and executing at once."""
    from ..sweep.distribute import map_jobs

    users = sorted(domain.spec.users.glob("*.yaml"))
    jobs = [VariantRun(s1, str(path), variant, tuple(seeds)) for path in users for variant in VARIANTS]
    rows = iter(map_jobs(variant_run, jobs))  # one (person, variant) per job, in job order
    return {path.stem: {variant: next(rows) for variant in VARIANTS} for path in users}


VARIANTS = ("paper_approximated", "exact", "execute_at_once")


@dataclass(frozen=True)
class VariantRun:
    """One person's frozen ``variant`` (one of VARIANTS) on the pybullet ``seeds``, stage 2 trained on ``stage1``."""

    stage1: Any
    user: str  # the person's file
    variant: str
    seeds: tuple[int, ...]


def variant_run(run: VariantRun) -> dict:
    """A sweep job: train the variant's stage-2 policy (none to execute at once) and run it frozen."""
    from ..request_mdp.learn import train_policy
    from ..request_mdp.qlearn import CostModel, Lookahead

    domain = _worker_domain()
    spec = domain.spec
    user = domain.load_user(Path(run.user))
    check = _worker_check(spec)
    if run.variant == "execute_at_once":
        return _frozen(spec, None, user, run.seeds, check)
    exact = run.variant == "exact"
    q = train_policy(spec, spec.learning.seed, stage1=run.stage1, exact=exact, costs=dict(user.costs)).q
    look = Lookahead(run.stage1.displacements, CostModel.of(spec, dict(user.costs)))
    return _frozen(spec, q, user, run.seeds, check, look)


def _frozen(spec, q, person, seeds, check, look=None) -> dict:
    """``q`` frozen, deciding as the deployed policy does (after ``look``'s backup through the response model)."""
    ok, acts = [], []
    for s in seeds:
        rng = np.random.default_rng(s)
        body, steps, success = person.random_body(rng), 0, False
        while steps < spec.learning.max_steps:
            x = np.array(body.pose())
            a = len(spec.requests) if q is None else int(look.greedy(q, x)[0])
            steps += 1
            if a == len(spec.requests):
                success = check.feasible(x)
                break
            body, _ = person.respond(body, spec.requests[a].name, rng)
        ok.append(success)
        acts.append(steps)
    return {"success": round(float(np.mean(ok)), 3), "actions": round(float(np.mean(acts)), 3)}


HOLDOUT_SEEDS = (13, 29, 41)  # fresh pose draws: no pool or training draw uses them; 13 is the headline, 29 and 41 more checks


def classifier_block(spec, s1, n: int) -> dict:
    """The deployed and the stage-1 classifiers on ``n`` fresh pybullet-labelled poses per hold-out seed,
    overall and per posture (each posture has its own SVM)."""
    from ..request_mdp.models import fit_stage1, hanging
    from ..request_mdp.simrefine import holdout_poses, metrics

    stage1 = fit_stage1(spec, int(np.random.default_rng(spec.learning.seed).integers(2 ** 31))).classifier
    out = {"fresh_poses": "every shipped person's start area, arm raised and hanging in equal parts"}
    for seed in HOLDOUT_SEEDS:
        xs, truth = holdout_poses(spec, n, seed=seed)
        down = hanging(xs)
        posture = {name: metrics(s1.classifier, xs[sel], truth[sel]) for name, sel in (("raised", ~down), ("hanging", down))}
        out[f"seed_{seed}"] = {"deployed": metrics(s1.classifier, xs, truth), "stage1_96_labels": metrics(stage1, xs, truth),
                               "deployed_by_posture": {k: {m: v[m] for m in ("poses", "feasible_fraction", "precision", "recall")}
                                                       for k, v in posture.items()}}
    out["deployed"] = out[f"seed_{HOLDOUT_SEEDS[0]}"]["deployed"]
    return out


def fig4_block(spec, s1, quick: bool) -> dict:
    """Fig. 4 in the simulation model with the deployed stage-3 models; the baseline executes at once."""
    from ..request_mdp.qlearn import CostModel
    from ..sweep.distribute import map_jobs

    seeds = FIG4_SEEDS[:2] if quick else FIG4_SEEDS
    iterations = 5000 if quick else spec.learning.iterations
    episodes = 300 if quick else 2500
    costs = CostModel.of(spec)
    variants = {"10": (10, False), "50": (50, False), "100": (100, False), "150": (150, False), "150-exact": (150, True)}
    if quick:
        variants = {k: variants[k] for k in ("10", "150", "150-exact")}
    t0, w0 = time.process_time(), time.perf_counter()  # CPU of this process: with workers, most is theirs
    jobs = [Fig4Run(spec, s1, p, exact, seed, iterations, episodes) for p, exact in variants.values() for seed in seeds]
    runs = map_jobs(fig4_run, jobs)  # one training run per job, in job order
    curves = {name: _curve_stats(runs[k * len(seeds):(k + 1) * len(seeds)]) for k, name in enumerate(variants)}
    starts = s1.starts
    p_start = s1.classifier.probability(starts)
    baseline = float(np.mean(p_start * -costs.success + (1 - p_start) * -costs.failed))
    final = {k: c[-1] for k, c in curves.items()}
    return {"runs": len(seeds), "iterations": iterations, "episodes_per_checkpoint": episodes,
            "model": "stage-1 KDE responses, deployed (stage-3) classifier, hanging-arm start poses",
            "start_feasible_in_model": {"mean_p_success": round(float(p_start.mean()), 3),
                                        "predicted_feasible": round(float((p_start >= 0.5).mean()), 3)},
            "baseline_execute_at_once_reward": round(baseline, 3), "paper": PAPER_FIG4,
            "final_p150": {"paper_approximated": final["150"], "exact": final["150-exact"]},
            "curves": curves, "cpu_seconds": round(time.process_time() - t0, 1), "wall_seconds": round(time.perf_counter() - w0, 1)}


@dataclass(frozen=True)
class Fig4Run:
    """One Fig. 4 training run: stage 2 from ``seed`` with ``p`` features on the given stage-1 models,
    evaluated in the model every 2,500 iterations from its own generator (seed 10,000 + ``seed``)."""

    spec: Any
    stage1: Any
    p: int
    exact: bool
    seed: int
    iterations: int
    episodes: int  # evaluation episodes per checkpoint


def fig4_run(run: Fig4Run) -> list[dict]:
    """The learning curve of one run (a sweep job): a point per checkpoint."""
    from ..request_mdp.learn import train_policy
    from ..request_mdp.qlearn import CostModel, Simulator, evaluate_model

    spec, s1 = run.spec, run.stage1
    sim, costs, points = Simulator.of(s1), CostModel.of(spec), []

    def checkpoint(it, qf):
        r = evaluate_model(qf, sim, costs, run.episodes, spec.learning.max_steps, np.random.default_rng(10_000 + run.seed))
        points.append({"iteration": it, **r.summary()})

    train_policy(spec, run.seed, p=run.p, iterations=run.iterations, stage1=s1, every=2500, on_checkpoint=checkpoint,
                 exact=run.exact)
    return points


def second_visit_block(domain, episodes: int) -> dict:
    """The broken-arm person in pybullet: a first visit of ``episodes`` runs and a second of as many,
    each run recalling and remembering through the person-profile store (``tamp run --person``); the
    same first visit without the declared limitation for comparison (the two are sweep jobs)."""
    from ..sweep.distribute import map_jobs

    declared, undeclared = map_jobs(two_visits, [(True, episodes), (False, episodes)])
    first, second = float(np.mean(declared[:episodes])), float(np.mean(declared[episodes:]))
    return {"episodes_per_visit": episodes, "seeds": "5000 on (never used elsewhere)",
            "raise_requests_per_episode": {"first_visit": round(first, 3), "second_visit": round(second, 3),
                                           "first_visit_without_declared_costs": round(float(np.mean(undeclared[:episodes])), 3),
                                           "second_visit_without_declared_costs": round(float(np.mean(undeclared[episodes:])), 3)},
            "ratio": round(second / first, 3) if first > 0 else None}


def two_visits(item: tuple[bool, int]) -> list[int]:
    """A sweep job: the broken-arm person's raise requests per episode over two visits of ``episodes`` runs
    (seeds 5000 on) through a fresh profile store, with the limitation declared or not."""
    from ..executive import run_seeded
    from ..profiles import ProfileStore, recall, remember

    declared, episodes = item
    domain = _worker_domain()
    spec = domain.spec
    person = domain.load_user(spec.users / "broken_arm.yaml")
    if not declared:
        person = replace(person, costs=())
    raises = []
    with tempfile.TemporaryDirectory() as folder:
        store = ProfileStore(Path(folder))
        for k in range(2 * episodes):
            u = recall(store, "broken-arm-person", domain, person)
            ep = run_seeded(domain, u, "sim", 5000 + k)
            remember(store, "broken-arm-person", domain, ep.user, ep.policy)
            raises.append(_episode_reward(spec, u, ep)[2])
    return raises


def _claims(r: dict) -> dict:
    users = r["sim"]["users"]
    claims = {f"sim_{u}_success>={t}": users[u]["success"] >= t for u, t in TARGETS.items() if u in users}
    claims["broken_arm_limitation_declared"] = bool(users.get("broken_arm", {}).get("declared_costs"))
    lo, hi = ACTIONS_RANGE
    claims["sim_actions_within_2.5+-1_every_user"] = all(lo <= u["actions"]["mean"] <= hi for u in users.values())
    prec = r["classifier"]["deployed"]["precision"]
    claims["classifier_precision>=0.9_fresh"] = prec is not None and prec >= 0.9
    second = r["classifier"][f"seed_{HOLDOUT_SEEDS[1]}"]["deployed"]["precision"]
    claims[f"classifier_precision>=0.9_fresh_seed{HOLDOUT_SEEDS[1]}"] = second is not None and second >= 0.9
    f = r["fig4"]["final_p150"]["paper_approximated"]
    s = PAPER_FIG4["spread"]
    claims["fig4_p150_reward_within_paper+-spread"] = abs(f["reward"] - PAPER_FIG4["reward"]) <= s
    claims["fig4_p150_actions_within_paper+-spread"] = abs(f["actions"] - PAPER_FIG4["actions"]) <= s
    v = r["second_visit"]["raise_requests_per_episode"]
    claims["second_visit_raises<=half_first"] = v["second_visit"] <= 0.5 * v["first_visit"]
    return claims


def _mean(a) -> float | None:
    return round(float(np.mean(a)), 3) if len(a) else None


def _ms(a, spread: str = "se") -> dict:
    a = np.asarray(a, dtype=float)
    s = float(a.std(ddof=1)) if len(a) > 1 else 0.0
    return {"mean": round(float(a.mean()), 3), spread: round(s if spread == "std" else s / np.sqrt(len(a)), 3)}


def _curve_stats(runs: list[list[dict]]) -> list[dict]:
    out = []
    for k in range(len(runs[0])):
        r = np.array([run[k]["reward"] for run in runs])
        a = np.array([run[k]["actions"] for run in runs])
        se = (lambda v: float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else 0.0)
        out.append({"iteration": runs[0][k]["iteration"], "reward": round(float(r.mean()), 4), "reward_se": round(se(r), 4),
                    "reward_std": round(float(r.std(ddof=1)) if len(r) > 1 else 0.0, 4),
                    "actions": round(float(a.mean()), 4), "actions_se": round(se(a), 4),
                    "actions_std": round(float(a.std(ddof=1)) if len(a) > 1 else 0.0, 4),
                    "success": round(float(np.mean([run[k]["success"] for run in runs])), 4)})
    return out


def _plot(curves: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    for p, pts in curves.items():
        it = [x["iteration"] for x in pts]
        exact = p.endswith("-exact")
        label = "p = 150, Q(EXECUTE) exact" if exact else f"p = {p}"
        style = {"linestyle": "--", "color": "black"} if exact else {}
        axes[0].errorbar(it, [x["reward"] for x in pts], yerr=[x["reward_se"] for x in pts], label=label, capsize=2, **style)
        axes[1].errorbar(it, [x["actions"] for x in pts], yerr=[x["actions_se"] for x in pts], label=label, capsize=2, **style)
    for ax, key in zip(axes, ("reward", "actions")):
        ax.axhline(PAPER_FIG4[key], color="grey", linewidth=0.8)
        ax.axhspan(PAPER_FIG4[key] - PAPER_FIG4["spread"], PAPER_FIG4[key] + PAPER_FIG4["spread"], color="grey", alpha=0.12)
    axes[0].set(xlabel="iterations", ylabel="average reward", title="(a) Average reward (grey: paper +- spread)")
    axes[1].set(xlabel="iterations", ylabel="number of actions", title="(b) Number of actions (grey: paper +- spread)")
    for ax in axes:
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
