"""Measurements behind ``tamp bench workbench`` (tamp/bench/workbench.py): learning runs, baselines,
leader switch, rejections, profile visits, and the issue's checks computed from them."""

from __future__ import annotations

import json
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from .baselines import best_fixed_mapping, no_assistance, oracle_mapping, run_fixed
from .domain import LeaderSwitch
from .learner import SIBLING_BONUS
from .model import WAIT
from .simulation import read_sim_settings

WINDOW = 3


def _fresh(user):
    return replace(user, memory="{}")


def _run_episodes(domain, user, world: str, seed: int, n: int, events: tuple = ()) -> tuple[list, list]:
    from ..executive import run_seeded

    learner = domain.learner(user)
    times, subtasks = [], []
    for e in range(n):
        before = len(learner.absorbed)
        ep = run_seeded(domain, user, world, seed * 1000 + e, events=events)
        subs = learner.absorbed[before:]
        times.append(float(sum(s.duration for s in subs)) if ep.succeeded else float("nan"))
        subtasks.append(subs)
    return times, subtasks


def learning_run(domain, user, world: str, seed: int, n_ep: int) -> dict:
    settings = read_sim_settings(domain.model)
    best = oracle_mapping(domain.model, user, settings)
    u = _fresh(user)
    times, subtasks = _run_episodes(domain, u, world, seed, n_ep)
    rates = []
    for subs in subtasks:
        ok = [s.attempts[0].behaviour == best[s.skill][0] for s in subs if s.attempts]
        rates.append(float(np.mean(ok)) if ok else 0.0)
    return {"seed": seed, "times": times, "rates": rates, "subtasks": subtasks, "learner": domain.learner(u),
            "user": u}


def _episodes_to(rates: np.ndarray, level: float) -> int | None:
    for e in range(len(rates) - WINDOW + 1):
        if np.all(rates[e:e + WINDOW] >= level):
            return e + 1
    return None


def convergence(runs: list[dict], alpha: float, updates: int = 15) -> dict:
    """R_duration after ``updates`` updates (replayed from the observed d's, as the layer computed it)
    against -E[d] (the mean of every d of that transition in the run)."""
    errs, checked = [], 0
    for r in runs:
        seqs: dict[tuple[str, str], list[float]] = {}
        for subs in r["subtasks"]:
            for s in subs:
                last = s.attempts[-1]
                if len(s.attempts) == 1 and last.outcome in ("helped", "waited"):
                    seqs.setdefault((s.skill, last.instantiation), []).append(s.transition_seconds()[0])
        for key, ds in seqs.items():
            if len(ds) < max(updates, 20):
                continue
            v = -ds[0]
            for d in ds[1:updates]:
                v = alpha * v + (1 - alpha) * (-d)
            final = r["learner"].layers.duration.get("|".join((r["user"].name, *key)))
            assert final is not None
            errs.append(abs(v - (-np.mean(ds))) / np.mean(ds))
            checked += 1
    e = np.array(errs) if errs else np.array([np.nan])
    return {"transitions": checked, "within_5pct": float(np.mean(e <= 0.05)), "median_rel_error": float(np.median(e)),
            "max_rel_error": float(np.max(e))}


def summarise(domain, users, runs: dict, world: str, seeds) -> dict:
    settings = read_sim_settings(domain.model)
    fixed = best_fixed_mapping(domain.model, list(users.values()), settings)
    out = {}
    for w, rs in runs.items():
        rates = np.mean([r["rates"] for r in rs], axis=0)
        times = np.array([r["times"] for r in rs])
        n = times.shape[1]
        late = times[:, min(30, n - 10):]
        base = {}
        for name, mapping in (("none", no_assistance(domain.model)), ("best_fixed", fixed),
                              ("oracle", oracle_mapping(domain.model, users[w], settings))):
            base[name] = float(np.mean([run_fixed(domain, users[w], mapping, world, 50_000 + s * 100 + k)
                                        for s in seeds for k in range(10)]))
        learned = float(np.nanmean(late))
        out[w] = {"episodes_to_90pct_choice": _episodes_to(rates, 0.9),
                  "choice_rate_after_20": float(np.mean(rates[20:])) if n > 20 else float(np.mean(rates[-5:])),
                  "choice_rate_per_episode": [round(float(x), 3) for x in rates],
                  "task_time_per_episode": [round(float(x), 2) for x in np.nanmean(times, axis=0)],
                  "learned_time_after_30": learned, "no_assistance_time": base["none"],
                  "best_fixed_time": base["best_fixed"], "oracle_time": base["oracle"],
                  "cut_vs_none": 1 - learned / base["none"], "gain_vs_best_fixed": 1 - learned / base["best_fixed"],
                  "gap_to_oracle": learned / base["oracle"] - 1}
    out["duration_convergence"] = convergence([r for rs in runs.values() for r in rs], domain.model.layers.alpha)
    out["best_fixed_mapping"] = {k: v[1] for k, v in fixed.items()}
    return out


def leader_switch(domain, users, n_ep: int, seeds) -> dict:
    """ana leads the first two subtasks of every episode, then ben (a scripted event); over seeds."""
    runs = [_leader_switch(domain, users, n_ep, s) for s in seeds]
    below = [x for r in runs for x in r.pop("_below")]
    above = [x for r in runs for x in r.pop("_above")]
    return {"runs": runs, "own_chosen_below_crossover": float(np.mean(below)) if below else None,
            "fastest_chosen_above_crossover": float(np.mean(above)) if above else None,
            "n_below": len(below), "n_above": len(above)}


def _leader_switch(domain, users, n_ep: int, seed: int) -> dict:
    u = _fresh(users["ana"])
    events = (LeaderSwitch(2, users["ben"]),)
    learner = domain.learner(u)
    _, subtasks = _run_episodes(domain, u, "symbolic", seed, n_ep, events)
    hold = domain.model.behaviour("hold_part")
    demos = sum(i.examples for i in hold.instantiations)
    s = domain.model.layers
    trace, counts = [], {}
    for e, subs in enumerate(subtasks):
        for sub in subs:
            first = sub.attempts[0] if sub.attempts else None
            if sub.leader == "ben" and first is not None and first.behaviour == "hold_part" and first.target in ("", sub.skill):
                n = demos + counts.get(sub.skill, 0)  # the learner's count: demonstrations + executions by anyone
                nominal = domain.model.task.skill(sub.skill).nominal
                trace.append({"episode": e + 1, "skill": sub.skill, "instantiation": first.instantiation,
                              "examples": n, "incentive": round(s.incentive * s.decay_of(n), 3),
                              "crossover": round(s.crossover(SIBLING_BONUS * nominal), 2)})
            for a in sub.attempts:  # as Learner.absorb counts examples
                if a.behaviour == "hold_part" and a.outcome != "rejected" and a.target in ("", sub.skill):
                    counts[sub.skill] = counts.get(sub.skill, 0) + 1
    own_early = [t["instantiation"] == "hold_part_ben" for t in trace if t["examples"] < t["crossover"] - 0.5]
    fastest_late = [t["instantiation"] == "hold_part_ana" for t in trace if t["examples"] > t["crossover"] + 2.5]
    return {"seed": seed, "trace": trace, "_below": own_early, "_above": fastest_late}


def _drops_in(domain, subtasks, learner) -> tuple[list[tuple[str, str]], bool, int]:
    """(skill, behaviour) pairs rejected ``drop_after`` times in a row, whether the learner dropped
    exactly those, and how often a dropped behaviour was chosen again for that state."""
    runs_of: dict[tuple[str, str], int] = {}
    dropped: list[tuple[str, str]] = []
    again = 0
    for subs in subtasks:
        for sub in subs:
            for a in sub.attempts:
                if a.behaviour == WAIT or sub.skill.split("(")[0] not in domain.model.behaviour(a.behaviour).skills \
                        or (a.target and a.target != sub.skill):
                    continue
                key = (sub.skill, a.behaviour)
                if key in dropped:
                    again += 1
                if a.outcome == "rejected":
                    runs_of[key] = runs_of.get(key, 0) + 1
                    if runs_of[key] == domain.model.layers.drop_after:
                        dropped.append(key)
                else:
                    runs_of[key] = 0
    learned = sorted((sk, b) for (_, sk, b) in learner.drops)
    return dropped, learned == sorted(dropped), again


def rejection_study(domain, users, dev_runs: dict, normal_episodes: int) -> dict:
    """ben learns for 20 episodes; on a later visit (profile recalled) he takes the stabilised part
    away every time (ben_sore.yaml): hold_part, his best behaviour so far, must be dropped per state
    after 3 rejections in a row. Then false rejections over normal episodes of ana and ben."""
    from .domain import AssistPolicy

    sore = domain.load_user(domain.source.parent / "users" / "ben_sore.yaml")
    u1 = _fresh(users["ben"])
    _run_episodes(domain, u1, "symbolic", 777, 20)
    profile = domain.remember(u1, AssistPolicy(domain, domain.learner(u1), None))
    u2 = domain.recall(_fresh(sore), json.loads(json.dumps(profile)))
    _, subtasks = _run_episodes(domain, u2, "symbolic", 778, 10)
    dropped, same, again = _drops_in(domain, subtasks, domain.learner(u2))
    rej = {"dropped": [f"{sk}: {b}" for sk, b in dropped], "learner_dropped_exactly_these": same,
           "chosen_after_drop": again, "n_dropped": len(dropped),
           "hold_part_states": sorted({s.skill for subs in subtasks for s in subs if s.skill.split("(")[0] in
                                       domain.model.behaviour("hold_part").skills})}
    cai_drops = [_drops_in(domain, r["subtasks"], r["learner"]) for r in dev_runs["cai"]]
    rej["cai_dropped"] = sorted({f"{sk}: {b}" for d, _, _ in cai_drops for sk, b in d})
    rej["cai_chosen_after_drop"] = sum(a for _, _, a in cai_drops)
    # false rejections: normal workers (who reject nothing), 100 episodes
    false_eps, total = 0, 0
    for w in ("ana", "ben"):
        u = _fresh(users[w])
        _, subtasks = _run_episodes(domain, u, "symbolic", 900 + len(w), normal_episodes // 2)
        for subs in subtasks:
            total += 1
            if any(a.outcome == "rejected" and sub.skill.split("(")[0] in domain.model.behaviour(a.behaviour).skills
                   and a.target in ("", sub.skill) for sub in subs for a in sub.attempts if a.behaviour != WAIT):
                false_eps += 1
    rej["normal_episodes"] = total
    rej["false_rejection_rate"] = false_eps / max(total, 1)
    rej["n_dropped"] = len(rej["dropped"])
    return rej


def profile_visits(domain, users, seeds, n_ep: int) -> dict:
    """Visit 1 from nothing, then visit 2 recalled through the person-profile store."""
    from ..profiles import ProfileStore, recall, remember

    out = {}
    settings = read_sim_settings(domain.model)
    with tempfile.TemporaryDirectory() as tmp:
        store = ProfileStore(Path(tmp))
        for w in ("ana", "ben", "cai"):
            best = oracle_mapping(domain.model, users[w], settings)
            first, second = [], []
            for s in seeds:
                person = f"{w}-{s}"
                u1 = _fresh(users[w])
                _, subs1 = _run_episodes(domain, u1, "symbolic", 300 + s, n_ep)
                remember(store, person, domain, u1, _policy_of(domain, u1))
                u2 = recall(store, person, domain, _fresh(users[w]))
                _, subs2 = _run_episodes(domain, u2, "symbolic", 400 + s, n_ep)
                for subs_all, acc in ((subs1, first), (subs2, second)):
                    acc.append([float(np.mean([x.attempts[0].behaviour == best[x.skill][0] for x in subs])) for subs in subs_all])
            r1, r2 = np.mean(first, axis=0), np.mean(second, axis=0)
            out[w] = {"visit1_episodes_to_90": _episodes_to(r1, 0.9), "visit2_episodes_to_90": _episodes_to(r2, 0.9),
                      "visit1_rates": [round(float(x), 3) for x in r1], "visit2_rates": [round(float(x), 3) for x in r2]}
    return out


def _policy_of(domain, user):
    from .domain import AssistPolicy

    return AssistPolicy(domain, domain.learner(user), None)


def sim_full(domain, users, quick: bool) -> dict:
    try:
        from .world_sim import sim_bench
    except ImportError:
        return {"available": False, "why": "no sim world"}
    return sim_bench(domain, users, quick)


def checks(r: dict) -> dict:
    held = r["held_out"]
    out = {}
    conv = held["duration_convergence"]
    out["r_duration_within_5pct_after_15"] = bool(conv["transitions"] > 0 and conv["within_5pct"] >= 0.9)
    out["fastest_chosen_90pct_within_20_episodes"] = all(
        held[w]["episodes_to_90pct_choice"] is not None and held[w]["episodes_to_90pct_choice"] <= 20 for w in ("ana", "ben", "cai"))
    out["within_5pct_of_oracle_after_30"] = all(held[w]["gap_to_oracle"] <= 0.05 for w in ("ana", "ben", "cai"))
    src = r["sim"] if r["sim"].get("available") else None
    tab = src["workers"] if src else held
    out["assistance_cuts_20pct_vs_none"] = all(tab[w]["cut_vs_none"] >= 0.20 for w in tab if w in ("ana", "ben", "cai"))
    out["beats_best_fixed_10pct_per_worker"] = all(tab[w]["gain_vs_best_fixed"] >= 0.10 for w in tab if w in ("ana", "ben", "cai"))
    out["in_pybullet"] = bool(src)
    out["zero_safety_violations"] = bool(src and src.get("safety_violations", 1) == 0)
    out["sim_no_failed_or_stopped_steps"] = bool(src and src["failed_steps"] == 0 and src["stopped_steps"] == 0)
    out["sim_sensed_atoms_match_progress"] = bool(src and src["sensing"]["subtasks_checked"] > 0
                                                  and src["sensing"]["sensed_equals_progress"] == src["sensing"]["subtasks_checked"])
    hold = (src or {}).get("stabilisation")
    out["sim_holds_under_contact_force"] = bool(hold and hold["settled"] == hold["holds"]
                                                and abs(hold["mean_force"] - hold["target_force"]) <= 0.2 * hold["target_force"])
    ls = r["leader_switch"]
    out["leader_switch_own_then_fastest"] = bool(ls["own_chosen_below_crossover"] is not None and ls["own_chosen_below_crossover"] >= 0.9
                                                 and ls["fastest_chosen_above_crossover"] is not None
                                                 and ls["fastest_chosen_above_crossover"] >= 0.8)
    rej = r["rejection"]
    out["rejected_3_times_dropped"] = bool(rej["n_dropped"] > 0 and rej["learner_dropped_exactly_these"]
                                           and rej["chosen_after_drop"] == 0 and rej["cai_chosen_after_drop"] == 0)
    out["false_rejections_below_5pct"] = bool(rej["normal_episodes"] >= 100 and rej["false_rejection_rate"] < 0.05) \
        if rej["normal_episodes"] >= 100 else bool(rej["false_rejection_rate"] < 0.05)
    p = r["profiles"]
    out["second_visit_third_of_episodes"] = all(
        p[w]["visit1_episodes_to_90"] is not None and p[w]["visit2_episodes_to_90"] is not None
        and p[w]["visit2_episodes_to_90"] <= p[w]["visit1_episodes_to_90"] / 3 for w in p)
    return out


def plot(runs: dict, result: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), sharey=True)
    for ax, w in zip(axes, ("ana", "ben", "cai")):
        times = np.array([r["times"] for r in runs[w]])
        x = np.arange(1, times.shape[1] + 1)
        for row in times:
            ax.plot(x, row, color="tab:blue", alpha=0.25, lw=0.8)
        ax.plot(x, np.nanmean(times, axis=0), color="tab:blue", lw=2, label="learning assistant (mean)")
        h = result["held_out"][w]
        for key, colour, name in (("no_assistance_time", "tab:red", "no assistance"),
                                  ("best_fixed_time", "tab:orange", "best fixed (non-personalised)"),
                                  ("oracle_time", "tab:green", "oracle (knows durations)")):
            ax.axhline(h[key], color=colour, ls="--", lw=1.2, label=name)
        ax.set_title(f"{w}")
        ax.set_xlabel("task episode")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("task time [s] (symbolic world, held-out seeds)")
    axes[0].legend(fontsize=8)
    fig.suptitle("Workbench assistant: task time per episode per worker")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
