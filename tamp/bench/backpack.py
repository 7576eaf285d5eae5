"""Backpack request MDP: the paper's Fig. 4 (reward and actions vs iterations for several p), the
headline figures at p = 150, the paper's variant (Q of EXECUTE approximated too), every simulated
person, the broken-arm adaptation, stage 3 against pybullet (real strap outcomes refine the
classifier and the policy; the classifier's hold-out accuracy before and after), and ``sim``: the
shipped policy (what `tamp learn` caches, with its configured stage 3) run by the executive in the
pybullet world, every shipped user, and the deployed classifier on fresh pybullet-labelled poses.

The baseline is the policy that executes at once (no requests), measured in the same process.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "backpack" / "domain.yaml"


def run(quick: bool = False, plot: bool = False, out: Path | None = None) -> dict:
    from ..kinds import load_domain
    from ..request_mdp.adaptation import person_episodes
    from ..request_mdp.learn import train_policy
    from ..request_mdp.models import fit_stage1
    from ..request_mdp.qlearn import CostModel, Simulator, evaluate_model

    domain = load_domain(DOMAIN)
    spec = domain.spec
    ps = (10, 150) if quick else (10, 50, 100, 150)
    # evaluation seeds start at 1000, away from the seeds 0-3 used to choose step size and kernel width
    seeds = range(1000, 1002) if quick else range(1000, 1010)
    iterations = 5000 if quick else spec.learning.iterations
    every = 2500
    episodes = 300 if quick else 2500
    costs = CostModel.of(spec)
    curves: dict[int | str, list[list[dict]]] = {p: [] for p in ps}
    curves["150-paper"] = []  # Q(x, EXECUTE) approximated by the features too, as in the paper
    finals, paper_finals, stage1s, baselines = [], [], {}, []
    # stage 1 (P and c) is fitted once from the recorded data, as in the paper; the runs differ in the
    # stage-2 seed (random features, exploration, simulated responses)
    s1 = fit_stage1(spec, int(np.random.default_rng(spec.learning.seed).integers(2 ** 31)))
    sim = Simulator.of(s1)
    for seed in seeds:
        stage1s[seed] = s1
        for p in ps + ("150-paper",):
            points: list[dict] = []

            def checkpoint(it, qf, points=points, sim=sim, seed=seed):
                r = evaluate_model(qf, sim, costs, episodes, spec.learning.max_steps, np.random.default_rng(10_000 + seed))
                points.append({"iteration": it, **r.summary()})

            paper = p == "150-paper"
            t = train_policy(spec, seed, p=150 if paper else p, iterations=iterations, stage1=s1, every=every,
                             on_checkpoint=checkpoint, exact=False if paper else None)
            curves[p].append(points)
            if p == 150 or paper:
                (paper_finals if paper else finals).append(
                    (t, evaluate_model(t.q, sim, costs, episodes, spec.learning.max_steps,
                                       np.random.default_rng(20_000 + seed))))
        # baseline: EXECUTE at once from the same start poses
        starts = sim.start(episodes, np.random.default_rng(20_000 + seed))
        ok = s1.classifier.predict(starts)
        baselines.append(float(np.mean(np.where(ok, -costs.success, -costs.failed) / costs.C)))
    # the curves' runs include their checkpoint evaluations; time one clean run for the training-time claim
    t0 = time.process_time()
    train_policy(spec, seeds[0], p=150, iterations=iterations, stage1=stage1s[seeds[0]])
    clean_seconds = time.process_time() - t0
    rewards = np.array([f[1].summary()["reward"] for f in finals])
    actions = np.array([f[1].summary()["actions"] for f in finals])
    success = np.array([f[1].summary()["success"] for f in finals])
    p_exec = np.array([float(np.mean(f[1].extra["p_success"][f[1].actions > 0])) for f in finals])
    n = len(finals)

    def ms(a):
        return {"mean": round(float(a.mean()), 4), "se": round(float(a.std(ddof=1) / np.sqrt(len(a))), 4) if len(a) > 1 else 0.0}

    result = {
        "setting": {"p": 150, "iterations": iterations, "seeds": n, "episodes_per_seed": episodes, "C": spec.cost.C,
                    "discount": spec.discount, "evaluated_in": "stage-1 simulation model (KDE responses, classifier outcome)"},
        "reward": ms(rewards), "actions": ms(actions), "success": ms(success),
        "classifier_p_at_execute": ms(p_exec),
        "baseline_execute_at_once": {"reward": ms(np.array(baselines))},
        "train_seconds_one_core": round(clean_seconds, 3),
        "paper": {"reward": -1.0, "actions": 2.5},
        "curves": {str(p): _curve_stats(curves[p]) for p in curves},
        "paper_variant": {"what": "Q(x, EXECUTE) approximated by the features (exact_execute: false)",
                          "reward": ms(np.array([f[1].summary()["reward"] for f in paper_finals])),
                          "actions": ms(np.array([f[1].summary()["actions"] for f in paper_finals])),
                          "success": ms(np.array([f[1].summary()["success"] for f in paper_finals]))},
    }
    best = finals[0][0]
    result["people"] = person_episodes(spec, best.q, best.stage1, 100 if quick else 500, seed=7)
    result["adaptation"] = _adaptation(spec, best, quick)
    from ..request_mdp.simrefine import holdout_poses, refine_with_pybullet

    held = holdout_poses(spec, 20 if quick else 200, seed=13)
    result["pybullet_refinement"] = refine_with_pybullet(
        spec, best.q, best.stage1, 20 if quick else 150, 10 if quick else 100, seed=21,
        refit_every=10 if quick else 25, holdout=held)[0]
    result["sim"] = sim_block(domain, quick)
    result["claims"] = {"reward>=-1": result["reward"]["mean"] >= -1.0, "actions<=2.5": result["actions"]["mean"] <= 2.5,
                        "success>=0.97": result["success"]["mean"] >= 0.97,
                        "train<30s": clean_seconds < 30.0,
                        "adaptation_lowers_raise_rate": result["adaptation"]["raise_rate_lowered"],
                        "adaptation_success>=0.9": result["adaptation"]["success_kept_with_refinement"],
                        "sim_cooperative_success>=0.9": result["sim"]["users"]["cooperative"]["success"] >= 0.9}
    if plot:
        result["plot"] = str(_plot(result["curves"], out or Path("out") / "backpack_fig4.png").resolve())
    return result


def sim_block(domain, quick: bool = False) -> dict:
    """The shipped policy in the pybullet world: ``tamp run --world sim --seed s`` for every shipped user
    and seed (the executive, with in-episode refinement), and the stage-1 and deployed classifiers
    against fresh start poses labelled by the pybullet strap check."""
    from ..executive import run_seeded
    from ..request_mdp.learn import load_or_train
    from ..request_mdp.models import fit_stage1
    from ..request_mdp.simrefine import _metrics, holdout_poses

    spec = domain.spec
    t0 = time.perf_counter()
    _q, s1 = load_or_train(spec)  # trains (and caches) when missing, as `tamp run` would
    train_wall = time.perf_counter() - t0
    seeds = range(10) if quick else range(100)  # 100 seeds: the standard error of a ~90% rate is then 3%
    users = {}
    t0 = time.perf_counter()
    for path in sorted(spec.users.glob("*.yaml")):
        user = domain.load_user(path)
        eps = [run_seeded(domain, user, "sim", s) for s in seeds]
        ok = np.array([e.succeeded for e in eps], dtype=float)
        users[path.stem] = {"episodes": len(eps), "success": round(float(ok.mean()), 4),
                            "success_se": round(float(ok.std(ddof=1) / np.sqrt(len(ok))), 4),
                            "success_first_50_seeds": round(float(ok[:50].mean()), 4),
                            "actions": round(float(np.mean([e.steps for e in eps])), 3)}
    run_wall = time.perf_counter() - t0
    held = holdout_poses(spec, 40 if quick else 200, seed=13)
    stage1 = fit_stage1(spec, int(np.random.default_rng(spec.learning.seed).integers(2 ** 31))).classifier
    return {"world": "sim (pybullet strap check)", "seeds_per_user": len(seeds), "users": users,
            "stage3_episodes": spec.learning.sim_refinement,
            "classifier_holdout": {"deployed": _metrics(s1.classifier, *held), "stage1_48_labels": _metrics(stage1, *held),
                                   "labelled_by": "ProMP-conditioned strap motion in pybullet, fresh start poses of "
                                                  f"{spec.data.people[0]} (seed 13)"},
            "wall_seconds": {"load_or_train": round(train_wall, 2), "episodes": round(run_wall, 2)}}


def _curve_stats(runs: list[list[dict]]) -> list[dict]:
    out = []
    for k in range(len(runs[0])):
        r = np.array([run[k]["reward"] for run in runs])
        a = np.array([run[k]["actions"] for run in runs])
        se = (lambda v: float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else 0.0)
        out.append({"iteration": runs[0][k]["iteration"], "reward": round(float(r.mean()), 4), "reward_se": round(se(r), 4),
                    "actions": round(float(a.mean()), 4), "actions_se": round(se(a), 4)})
    return out


def _adaptation(spec, trained, quick: bool) -> dict:
    from ..request_mdp.adaptation import adapt

    return adapt(spec, trained.q, trained.stage1, "broken_arm", episodes=60 if quick else 300,
                 evaluate=100 if quick else 500, seed=11)


def _plot(curves: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    for p, pts in curves.items():
        it = [x["iteration"] for x in pts]
        paper = p.endswith("-paper")
        label = "p = 150, Q(EXECUTE) approximated (paper)" if paper else f"p = {p}"
        style = {"linestyle": "--", "color": "black"} if paper else {}
        axes[0].errorbar(it, [x["reward"] for x in pts], yerr=[x["reward_se"] for x in pts], label=label, capsize=2, **style)
        axes[1].errorbar(it, [x["actions"] for x in pts], yerr=[x["actions_se"] for x in pts], label=label, capsize=2, **style)
    axes[0].set(xlabel="iterations", ylabel="average reward", title="(a) Average reward")
    axes[1].set(xlabel="iterations", ylabel="number of actions", title="(b) Number of actions")
    for ax in axes:
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
