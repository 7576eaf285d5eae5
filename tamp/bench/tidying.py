"""Tidying goal selection (seed 004): the profile acquisition curve (Fig. 6) with noisy simulated
teachers, interaction efficiency per simulated user beside the paper's Table 1, the features each
profile selects against its hidden rule, planning speed and quality on 4 objects x 45 cells
(unrestricted annealing vs exhaustive search and vs the best of 20 long annealing runs; the
restricted planner alone vs the unrestricted planner, its A* paths vs breadth-first search), and
the command parser on its development set and on a held-out set. Writes out/tidying_fig6.png.

Every baseline (exhaustive enumeration, BFS, long annealing runs) is measured in the same run.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..goal_selection.acquisition import NOISE_EVENTS

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "tidying" / "domain.yaml"
PAPER_USERS = ("top_right", "pink_bottom_left")
USERS = PAPER_USERS + ("colour_groups", "yellow_beside_blue")


def _median(xs: list[float]) -> float:
    return float(np.median(xs)) if xs else float("nan")


def _curve_stats(curves: list[list[float]], target: float) -> dict:
    med = np.median(np.array(curves), axis=0)
    return {"median_success_by_interactions": [round(float(f), 3) for f in med],
            "success_by_interactions_per_repeat": [[round(f, 3) for f in c] for c in curves],
            "first_interaction_at_target_per_repeat": [next((k + 1 for k, f in enumerate(c) if f >= target), None)
                                                       for c in curves],
            "first_interaction_median_at_target": next((k + 1 for k, f in enumerate(med) if f >= target), None),
            # stricter: the interaction from which the median curve never falls below the target again
            "median_stays_at_target_from": next((k + 1 for k in range(len(med)) if (med[k:] >= target).all()), None),
            "median_success_at_last_interaction": round(float(med[-1]), 3) if len(med) else None}


# The paper's Table 1: four people instructing the real robot (Sec. 6.2).
PAPER_TABLE_1 = [
    {"gender": "male", "native": False, "interactions": 17, "robot_failures": 4, "language_failures": 4,
     "efficiency": 0.53},
    {"gender": "male", "native": True, "interactions": 17, "robot_failures": 2, "language_failures": 1,
     "efficiency": 0.82},
    {"gender": "female", "native": True, "interactions": 10, "robot_failures": 1, "language_failures": 1,
     "efficiency": 0.8},
    {"gender": "female", "native": True, "interactions": 9, "robot_failures": 1, "language_failures": 0,
     "efficiency": 0.89},
]


def _table_1(outcomes: list[list[tuple[str, ...]]], noise: list[list[list[list[str]]]]) -> dict:
    """Interaction efficiency as in the paper: instructions the robot carried out as meant over all
    instructions, from every teaching interaction of every repeat; beside it, how often each kind of
    the teacher's noise struck an instruction and how often that instruction then failed (a slip the
    parser reads right, or a placement one cell off that stays where the person meant, is no failure)."""
    flat = [o for rep in outcomes for inter in rep for o in inter]
    events = [e for rep in noise for inter in rep for e in inter]
    per_task = [len(inter) for rep in outcomes for inter in rep]
    n = len(flat)
    struck = {kind: {"instructions": sum(kind in e for e in events),
                     "failed": sum(kind in e and o != "success" for e, o in zip(events, flat))}
              for kind in NOISE_EVENTS}
    return {"instructions": n, "instructions_per_task_median": float(np.median(per_task)) if per_task else None,
            "robot_failures": flat.count("robot failure"), "language_failures": flat.count("language failure"),
            "efficiency": round(flat.count("success") / n, 3) if n else None, "noise_struck": struck}


def _features_vs_rule(user, names: list[str], selected: list[list[str]]) -> dict:
    """The features the final profiles select (narrow bandwidths; ``selected`` per repeat) against the
    ones the hidden rule names (``direct``) or fixes as a consequence (``implied``)."""
    classes = tuple(dict.fromkeys(n.split(".")[0] for n in names if "-" not in n.split(".")[0]))
    landmarks = tuple(dict.fromkeys(n.split(".to_")[1].rsplit("_", 1)[0] for n in names if ".to_" in n))
    rel = user.relevant_features(classes, landmarks)
    direct, implied = set(rel["direct"]), set(rel["implied"])
    recall, precision, outside = [], [], []
    for chosen in selected:
        sel = set(chosen)
        recall.append(len(sel & direct) / len(direct) if direct else 1.0)
        precision.append(len(sel & (direct | implied)) / len(sel) if sel else 0.0)
        outside.append(sorted(sel - direct - implied))
    return {"rule_features_direct": rel["direct"], "rule_features_implied": rel["implied"],
            "selected_per_repeat": [chosen[:10] for chosen in selected],
            "direct_recall_per_repeat": [round(x, 3) for x in recall],
            "precision_per_repeat": [round(x, 3) for x in precision],
            "selected_outside_rule_per_repeat": outside,
            "median_direct_recall": round(float(np.median(recall)), 3),
            "median_precision": round(float(np.median(precision)), 3)}


@dataclass(frozen=True)
class AcquisitionJob:
    """One acquisition repeat of one simulated teacher: everything it draws comes from ``[7, user seed, repeat]``."""

    user: str
    repeat: int
    test_scenes: int
    interactions: int
    ablations: bool  # also the two ablation curves (the paper's profiles, first repeat)


_domains: dict[str, object] = {}  # per worker process: the tidying domain is loaded once


def acquisition_repeat(job: AcquisitionJob) -> dict:
    """The record of one repeat: its success curve, its instruction outcomes, the final profile's selected
    features (and the ablation curves). Module-level and plain data: it runs as a sweep job."""
    from ..goal_selection.acquisition import AcquisitionConfig, acquire, held_out_scenes, success_rate
    from ..kinds import load_domain

    started = time.process_time()
    domain = _domains.get(str(DOMAIN)) or _domains.setdefault(str(DOMAIN), load_domain(DOMAIN))
    user = domain.load_user(DOMAIN.parent / "users" / f"{job.user}.yaml")
    base = domain.scene.with_objects(())
    anneal = domain.parts.planner.annealing
    tests = held_out_scenes(base, job.test_scenes, np.random.default_rng(2000 + user.seed),
                            AcquisitionConfig(test_objects=(3, 6)))
    seed = [7, user.seed, job.repeat]
    acq = acquire(user, base, np.random.default_rng(seed), domain.parts.profile, anneal,
                  tests=tests, until_good=False, max_interactions=job.interactions)
    record = {"user": job.user, "repeat": job.repeat, "curve": [float(f) for f in acq.curve],
              "outcomes": [list(o) for o in acq.outcomes], "noise": [[list(e) for e in inter] for inter in acq.noise],
              "names": list(acq.profile.names),
              "selected": acq.profile.selected()}
    if job.ablations:
        same = held_out_scenes(base, job.test_scenes, np.random.default_rng(1000 + user.seed))
        record["same_curve"] = [float(success_rate(user, p, same, np.random.default_rng(5), anneal)) for p in acq.profiles]
        guided = replace(anneal, shaping=0.01, tie_tolerance=0.0, polish=False)  # the earlier planner
        g = acquire(user, base, np.random.default_rng(seed), domain.parts.profile, guided,
                    tests=tests, until_good=False, max_interactions=job.interactions)
        record["guided_curve"] = [float(f) for f in g.curve]
    record["cpu_seconds"] = round(time.process_time() - started, 3)  # a timing field (left out of comparisons)
    return record


def acquisition_jobs(quick: bool, interactions: int, users=USERS, repeats: int | None = None,
                     test_scenes: int | None = None) -> list[AcquisitionJob]:
    # Eight repeats: the median of four is the mean of the 2nd and 3rd curves, so one repeat failing two of
    # the thirteen test scenes pulls it under 90 %; eight make the median a statement about the learner.
    repeats = repeats or (1 if quick else 8)
    n_tests = test_scenes or (4 if quick else 13)  # the paper's thirteen test images
    return [AcquisitionJob(name, r, n_tests, interactions, name in PAPER_USERS and r == 0 and not quick)
            for name in users for r in range(repeats)]


def _acquisition(domain, quick: bool) -> dict:
    """Fig. 6 with noisy simulated teachers: after each interaction, the fraction of held-out scenes
    whose self-selected goal the hidden profile calls tidy (judged exactly: the noise is in the
    teaching); medians over repeats with different teaching scenes and noise draws. Every repeat is
    a sweep job (:func:`acquisition_repeat`), so the figure is the same on every backend.

    Test scenes are unlike the teaching ones (3-6 objects, any mix of colours, random start
    placements; teaching always has 4 objects, one of each colour plus one). The ablations use the
    same seeds: 4-object test scenes like the teaching ones, and the earlier planner whose chains
    were guided toward the nearest demonstrated tidy state (``shaping``)."""
    from ..sweep.distribute import map_jobs

    limit = 2 if quick else domain.parts.learning.interactions
    jobs = acquisition_jobs(quick, limit, USERS[:1] if quick else USERS)
    records = map_jobs(acquisition_repeat, jobs)
    out: dict = {"criterion": "median curve stays >= target from this interaction on (strict)",
                 "profile": {"alpha0": domain.parts.profile.alpha0, "beta0": domain.parts.profile.beta0,
                             "bandwidth_bounds": [domain.parts.profile.h_min, domain.parts.profile.h_max]},
                 "paper_table_1": PAPER_TABLE_1, "users": {}}
    for name in dict.fromkeys(job.user for job in jobs):
        user = domain.load_user(DOMAIN.parent / "users" / f"{name}.yaml")
        mine = [r for r in records if r["user"] == name]
        curves = [r["curve"] for r in mine]
        entry = {"description": user.description, "paper_profile": name in PAPER_USERS, "noise": user.noise.as_dict(),
                 "test_scenes": jobs[0].test_scenes, "test_objects": [3, 6], "repeats": len(curves),
                 "target_fraction": user.target_fraction, **_curve_stats(curves, user.target_fraction),
                 "table_1": _table_1([r["outcomes"] for r in mine], [r["noise"] for r in mine]),
                 "features_vs_rule": _features_vs_rule(user, mine[0]["names"], [r["selected"] for r in mine])}
        ablated = [r for r in mine if "same_curve" in r]
        if ablated:
            entry["ablation_one_repeat"] = {
                "training_like_test_scenes_4_objects": _curve_stats([r["same_curve"] for r in ablated], user.target_fraction),
                "guided_planner_different_scenes": _curve_stats([r["guided_curve"] for r in ablated], user.target_fraction)}
        entry["cpu_seconds"] = round(sum(r["cpu_seconds"] for r in mine), 1)  # wherever the repeats ran
        out["users"][name] = entry
    return out


def _plot_fig6(acq: dict, path: Path) -> Path:
    """Fig. 6: success on held-out scenes after each interaction, one panel per hidden profile."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    users = acq["users"]
    fig, axes = plt.subplots(1, len(users), figsize=(3.6 * len(users), 3.4), sharey=True, squeeze=False)
    for ax, (name, e) in zip(axes[0], users.items()):
        med = e["median_success_by_interactions"]
        xs = np.arange(1, len(med) + 1)
        for c in e["success_by_interactions_per_repeat"]:
            ax.plot(xs, c, color="0.75", linewidth=0.8)
        ax.plot(xs, med, color="C0", marker="o", linewidth=2, label="median")
        ax.axhline(e["target_fraction"], color="C3", linestyle="--", linewidth=1, label="target")
        stays = e["median_stays_at_target_from"]
        if stays:
            ax.axvline(stays, color="C2", linestyle=":", linewidth=1, label=f"stays from {stays}")
        ax.set(title=f"{name}{' (paper)' if e['paper_profile'] else ''}", xlabel="interactions",
               ylim=(-0.02, 1.02), xticks=xs)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    axes[0][0].set_ylabel("held-out scenes tidy (3-6 objects)")
    fig.suptitle("Fig. 6 analogue: noisy simulated teachers", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _instances(domain, n_objects: int, count: int, seed: int):
    from ..goal_selection.acquisition import random_scene

    base = domain.scene.with_objects(())
    base = replace(base, grid=replace(base.grid, obstacles=frozenset()))  # the paper's 45 free cells
    rng = np.random.default_rng(seed)
    return [random_scene(base, n_objects, rng, ("block", "basket"), unique=True) for _ in range(count)]


def _profile(domain, name: str):
    return domain.profile_for(domain.load_user(DOMAIN.parent / "users" / f"{name}.yaml"))


def _unrestricted(domain, quick: bool) -> dict:
    from ..goal_selection.acquisition import select_goal
    from ..goal_selection.annealing import exhaustive
    from ..goal_selection.features import feature_map

    anneal = domain.parts.planner.annealing
    long_run = replace(anneal, restarts=32, iterations=400 if quick else 4000)
    out: dict = {"config": {"restarts": anneal.restarts, "iterations": anneal.iterations},
                 "long_runs": 3 if quick else 20, "long_run_iterations": long_run.iterations}
    ratios3, times3, ex_times, ratios4, times4 = [], [], [], [], []
    for name in PAPER_USERS:
        prof = _profile(domain, name)
        for scene, state in _instances(domain, 3, 1 if quick else 3, 11):
            t0 = time.perf_counter()
            best, n = exhaustive(prof, feature_map(scene), scene.grid.free_cells(), 3)
            ex_times.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            goal, _ = select_goal(prof, scene, state, np.random.default_rng(len(ratios3)), anneal)
            times3.append(time.perf_counter() - t0)
            ratios3.append(goal.value / best.value)
            out["exhaustive_states_3x45"] = n
        for scene, state in _instances(domain, 4, 1 if quick else 3, 12):
            t0 = time.perf_counter()
            goal, _ = select_goal(prof, scene, state, np.random.default_rng(100 + len(ratios4)), anneal)
            times4.append(time.perf_counter() - t0)
            ref = max(select_goal(prof, scene, state, np.random.default_rng(500 + r), long_run)[0].value
                      for r in range(out["long_runs"]))
            ratios4.append(goal.value / ref)
    free = 45
    out.update({
        "states_4x45": free * (free - 1) * (free - 2) * (free - 3),
        "median_seconds_3x45": round(_median(times3), 4),
        "median_exhaustive_seconds_3x45": round(_median(ex_times), 4),
        "min_value_ratio_vs_exhaustive_3x45": round(min(ratios3), 5),
        "median_seconds_4x45": round(_median(times4), 4),
        "min_value_ratio_vs_best_of_long_runs_4x45": round(min(ratios4), 5),
        "instances": {"3x45": len(ratios3), "4x45": len(ratios4)},
        "paper_seconds": 8.0,
    })
    return out


def _restricted(domain, quick: bool) -> dict:
    """The restricted planner alone (its goal test from the profile and its own search) against the
    unrestricted planner's V on the same scenes; its A* paths against breadth-first search."""
    from ..goal_selection.acquisition import select_goal
    from ..goal_selection.features import feature_map
    from ..goal_selection.restricted import RestrictedConfig, bfs_depth, restricted_plan

    cfg = domain.parts.planner
    rconf = RestrictedConfig(slack=cfg.slack)
    sizes = ((3, 1, 21), (4, 1, 22)) if quick else ((3, 3, 21), (4, 4, 22), (5, 2, 23), (6, 2, 24))
    rows, path_ratios, bfs_states = [], [], []
    for name in USERS:
        prof = _profile(domain, name)
        for n_obj, count, seed in sizes:
            for scene, state in _instances(domain, n_obj, count, seed):
                fmap = feature_map(scene)
                goal, _ = select_goal(prof, scene, state, np.random.default_rng(seed), cfg.annealing)
                t0 = time.process_time()
                plan = restricted_plan(prof, scene, fmap, state.cells, rconf)
                cpu = time.process_time() - t0
                rows.append({"user": name, "objects": n_obj, "v_restricted": round(plan.search.value, 4),
                             "v_unrestricted": round(goal.value, 4),
                             "ratio": round(plan.search.value / goal.value, 4), "cpu_seconds": round(cpu, 3),
                             "relocations": len(plan.search.path), "shortest": plan.shortest,
                             "goal_test_tau": round(plan.tau, 4)})
                if n_obj == 3 and plan.shortest:
                    depth, visited = bfs_depth(prof, scene, fmap, state.cells, plan.tau)
                    bfs_states.append(visited)
                    if depth:
                        path_ratios.append(len(plan.search.path) / depth)
    paper = [r for r in rows if r["objects"] <= 4]
    return {
        "goal_test": "V >= (1 - slack) min(V at the best state called tidy, best V its beam search reached)",
        "slack": rconf.slack, "beam": rconf.beam, "astar_budget_states": rconf.max_states,
        "scenes": len(rows), "per_scene": rows,
        "min_ratio_vs_unrestricted": min(r["ratio"] for r in rows),
        "max_cpu_seconds": max(r["cpu_seconds"] for r in rows),
        "max_cpu_seconds_3_4_objects": max(r["cpu_seconds"] for r in paper),
        "median_cpu_seconds_4x45": round(_median([r["cpu_seconds"] for r in rows if r["objects"] == 4]), 3),
        "max_path_ratio_vs_bfs_3x45": round(max(path_ratios), 4) if path_ratios else None,
        "bfs_states_visited_3x45": bfs_states,
        "primitive_steps_per_relocation": 4,
        "paper": "breadth-first search took several minutes on 4 x 45",
    }


def _score(path: Path, classes: tuple[str, ...], exclude: frozenset = frozenset()) -> dict:
    from ..goal_selection.commands import parse
    from ..yamlsource import load_file

    data = load_file(path)
    items = [i for i in data["phrasings"] if str(i["say"]).lower() not in exclude]
    missed = [item["say"] for item in items
              if [c.as_dict() for c in parse(item["say"], classes).clauses] != [dict(s) for s in item["slots"]]]
    n = len(items)
    out = {"file": path.name, "phrasings": n, "parsed_right": n - len(missed),
           "fraction": round((n - len(missed)) / n, 3), "missed": missed}
    if exclude:
        out["left_out_as_in_the_development_set"] = len(data["phrasings"]) - n
    if "garbled" in data:
        out["garbled"] = len(data["garbled"])
        out["clear_replies"] = sum(1 for text in data["garbled"] if not (p := parse(text, classes)).ok and p.reply)
    return out


def _commands(domain) -> dict:
    """The development set (the parser was written against it) and the held-out set (written
    before the parser was run on it, never tuned to)."""
    from ..yamlsource import load_file

    dev = frozenset(str(i["say"]).lower() for i in load_file(domain.parts.commands)["phrasings"])
    held = domain.parts.commands.parent / "commands_heldout.yaml"
    return {"development": _score(domain.parts.commands, domain.scene.classes),
            "held_out": _score(held, domain.scene.classes),
            "held_out_not_in_development": _score(held, domain.scene.classes, dev)}


def run(quick: bool = False, out: Path | None = None) -> dict:
    from ..kinds import load_domain

    domain = load_domain(DOMAIN)
    t0 = time.perf_counter()
    result = {
        "benchmark": "tidying",
        "quick": quick,
        "commands": _commands(domain),
        "unrestricted": _unrestricted(domain, quick),
        "restricted": _restricted(domain, quick),
        "acquisition": _acquisition(domain, quick),
    }
    acq = result["acquisition"]["users"]
    result["acquisition"]["plot"] = str(_plot_fig6(result["acquisition"],
                                                   out or Path("out") / "tidying_fig6.png").resolve())
    un, re_ = result["unrestricted"], result["restricted"]
    result["checks"] = {
        "paper_profiles_stay_90pct_from_interaction_13_or_earlier": all(
            (acq[u]["median_stays_at_target_from"] or 99) <= 13 for u in PAPER_USERS if u in acq),
        "unrestricted_under_0.5s": un["median_seconds_4x45"] < 0.5,
        "unrestricted_within_1pct": min(un["min_value_ratio_vs_exhaustive_3x45"],
                                        un["min_value_ratio_vs_best_of_long_runs_4x45"]) >= 0.99,
        "restricted_alone_within_10pct_of_unrestricted_every_scene": re_["min_ratio_vs_unrestricted"] >= 0.9,
        "restricted_alone_under_2s_every_3_4_object_scene": re_["max_cpu_seconds_3_4_objects"] < 2.0,
        "restricted_astar_paths_shortest_3x45": (re_["max_path_ratio_vs_bfs_3x45"] or 99) <= 1.0,
        "commands_held_out_90pct": min(result["commands"]["held_out"]["fraction"],
                                       result["commands"]["held_out_not_in_development"]["fraction"]) >= 0.9,
        "garbled_20": result["commands"]["development"]["clear_replies"] >= 20,
    }
    result["seconds"] = round(time.perf_counter() - t0, 1)
    return result
