"""`tamp bench primitives`: generalisation, speed modulation and timings of the learned primitives.

- Leave-one-out on the shipped shoe-fitting demos: each held-out demonstration is reproduced
  from its own frames and start only (state sequence from the duration model, LQT). RMSE is
  over time (the reproduction resampled to the demo's length on normalised time if they differ),
  plus the final-point error and, for information, the spatial (arc-length) RMSE. Baseline: the
  same HSMM + LQT learned in the world frame only (no task parameters).
- Orientation: leave-one-out on the taught sets with the tool's quaternion and full-rotation
  frames (shoe fitting ``demos_pose/``, the cup handover's primitives): RMSE and the rotation
  angle to the held-out demonstration.
- The strap interaction ProMP: leave-one-out conditioned on the held-out person's arm, against
  the unconditioned mean.
- Speed modulation: generated durations against the declared factors, and the spatial path
  difference between speed levels.
- Model selection: leave-one-out RMSE of every fixed K in 3..12 against ``states: auto`` (whose
  K is chosen in each fold from the nine training demonstrations only, by their own leave-one-out
  reproduction error; each fit is shared, see ``_SharedFits``), per primitive on the position-only ``demos/`` sets and on the shipped pose
  sets (``demos_pose/``, approach and insertion with the tool's orientation), the cup handover's two
  primitives (``states: auto`` in its domain), and on synthetic
  two-frame 2-D position + velocity sets (seed 7; seeds 2027, 4242, 6151 and 9467 held out, each fixed
  before its results were seen); BIC's choice for comparison. Per set the folds' noise: auto's
  paired per-fold difference to the best fixed K with its standard error, and the RMSE of a K chosen
  for each fold from the other folds' fixed-K results (a selection that never sees its test fold).
- Timings (medians): fit of 10 demos x 200 steps x 3 frames with K = 6, generation of 200 steps,
  ProMP conditioning; baselines: batch least-squares LQT, scikit-learn's GaussianMixture on the
  stacked frame views.
"""

from __future__ import annotations

import os
import statistics
import time
from pathlib import Path
from typing import Callable

import numpy as np

from primitives import Frame, InteractionProMP, TPHSMM, load_demos
from primitives.evaluate import by_arc_length as _arc, leave_one_out, rms as _rms, world_frame_only
from primitives.lqt import integrator, lqt_batch, lqt_riccati
from primitives.selection import CANDIDATES, AutoStates, select_states
from primitives.teacher import SHOE_PRIMITIVES, random_frames_set, reach_2d

ROOT = Path(__file__).resolve().parents[2] / "domains"
SHOE = ROOT / "shoe_fitting"
STRAP = ROOT / "backpack" / "demos" / "strap"
DEFAULT_FACTORS = {"slow": 1.6, "medium": 1.0, "quick": 0.6}
CHECKED = ("approach_foot", "insert_shoe")
CUP = ROOT / "cup_handover"
ORIENTED = {"approach_foot": SHOE / "demos_pose" / "approach_foot", "insert_shoe": SHOE / "demos_pose" / "insert_shoe",
            "grasp_cup": CUP / "demos" / "grasp_cup", "offer_cup": CUP / "demos" / "offer_cup"}


def _times(fn: Callable[[], object], repeats: int) -> list[float]:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return times


def _median_s(fn: Callable[[], object], repeats: int) -> float:
    return statistics.median(_times(fn, repeats))


def _shoe_loo(names: tuple[str, ...], n_states: int) -> dict:
    out = {}
    for name in names:
        demos = load_demos(SHOE / "demos" / name)
        tp = leave_one_out(demos, lambda: TPHSMM(n_states))
        tp.pop("rmse_per_fold_m")
        base = leave_one_out(world_frame_only(demos), lambda: TPHSMM(n_states))
        tp["baseline_world_frame"] = {k: base[k] for k in ("rmse_m", "final_error_m")}
        tp["rmse_ratio_baseline_over_tp"] = round(base["rmse_m"] / max(tp["rmse_m"], 1e-9), 2)
        if name in CHECKED:
            tp["pass"] = bool(tp["final_error_m"] <= 0.01 and tp["rmse_m"] <= 0.02)
        out[name] = tp
    return out


def _orientation(n_states: int) -> dict:
    """Leave-one-out with orientation: the taught shoe-fitting pose sets and the cup handover's
    primitives (full-rotation frames, the tool's quaternion), K fixed so the figure is the
    orientation's, not the selection's."""
    out = {}
    for name, folder in ORIENTED.items():
        demos = load_demos(folder)
        res = leave_one_out(demos, lambda: TPHSMM(n_states))
        out[name] = {k: res[k] for k in ("rmse_m", "final_error_m", "orientation_rmse_deg", "orientation_final_deg",
                                         "orientation_final_max_deg")}
    out["pass"] = all(r["orientation_final_deg"] < 5.0 for r in out.values())
    return out


def _strap_loo() -> dict:
    demos = load_demos(STRAP)
    obs = list(range(9))
    rmse, final, base = [], [], []
    for i in range(len(demos)):
        train = [d.x for j, d in enumerate(demos) if j != i]
        ip = InteractionProMP.fit(train, obs)
        d = demos[i]
        mean = ip.condition(None, d.x[0, :9], 0.0).mean_trajectory(d.n_steps)
        rmse.append(_rms(mean, d.x[:, 9:]))
        final.append(float(np.linalg.norm(mean[-1] - d.x[-1, 9:])))
        base.append(_rms(ip.mean_trajectory(d.n_steps), d.x[:, 9:]))
    return {"rmse_m": round(float(np.mean(rmse)), 5), "final_error_m": round(float(np.mean(final)), 5),
            "baseline_unconditioned_rmse_m": round(float(np.mean(base)), 5),
            "rmse_ratio_baseline_over_conditioned": round(float(np.mean(base) / np.mean(rmse)), 2), "folds": len(demos)}


def _factors() -> tuple[dict[str, float], str]:
    path = SHOE / "domain.yaml"
    try:
        from tamp.yamlsource import load_file

        speed = load_file(path)["preferences"]["speed"]
        return {str(k): float(v) for k, v in speed["duration_factors"].items()}, str(path.relative_to(ROOT.parent))
    except Exception:  # noqa: BLE001 - the bench still runs on the documented defaults
        return dict(DEFAULT_FACTORS), "default (domain.yaml has no preferences.speed.duration_factors)"


def _motion_time(x: np.ndarray, t: np.ndarray) -> float:
    """Time to cover 98% of the path length: the duration of the motion itself."""
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    return float(t[min(int(np.searchsorted(s, 0.98 * s[-1])), len(t) - 1)] - t[0])


def _speed(names: tuple[str, ...], n_states: int) -> dict:
    factors, source = _factors()
    ref_name = min(factors, key=lambda k: abs(factors[k] - 1.0))
    per = {}
    worst_dur, worst_path = 0.0, 0.0
    for name in names:
        demos = load_demos(SHOE / "demos" / name)
        model = TPHSMM(n_states).fit(demos)
        d = demos[0]
        trs = {k: model.generate(d.frames, d.x[0, :3], duration_scale=f) for k, f in factors.items()}
        base_t = _motion_time(trs[ref_name].x, trs[ref_name].t) / factors[ref_name]
        row = {}
        for k, f in factors.items():
            ratio = _motion_time(trs[k].x, trs[k].t) / base_t
            path = _rms(_arc(trs[k].x), _arc(trs[ref_name].x))
            worst_dur = max(worst_dur, abs(ratio / f - 1.0))
            worst_path = max(worst_path, path)
            row[k] = {"factor": f, "duration_ratio": round(ratio, 4), "path_rmse_m": round(path, 5)}
        per[name] = row
    return {"factors": factors, "factors_from": source, "per_primitive": per,
            "max_duration_error": round(worst_dur, 4), "max_path_rmse_m": round(worst_path, 5),
            "pass": bool(worst_dur <= 0.05 and worst_path < 0.01)}


def _synthetic_2d(n_states: int) -> dict:
    demos = reach_2d(10, np.random.default_rng(7))
    res = leave_one_out(demos, lambda: TPHSMM(n_states))
    res["fit_s"] = round(_median_s(lambda: TPHSMM(n_states).fit(demos), 3), 4)
    return res


def _bic_choice(demos) -> int:
    """K with the lowest BIC (every sample counted as independent), for comparison."""
    N, P, D = sum(d.n_steps for d in demos), demos.n_frames, demos.dim
    bic = {}
    for K in CANDIDATES:
        m = TPHSMM(K).fit(demos)
        bic[K] = -2.0 * m.params.loglik[-1] + (K * P * (D + D * (D + 1) / 2) + K - 1) * np.log(N)
    return min(bic, key=bic.get)


class _SharedFits:
    """A TP-HSMM fit is deterministic in (K, the training demonstrations): the fixed-K runs and the
    selection's inner folds fit the same models again and again (the model without demos i and j is
    fitted for outer fold i and for outer fold j), so each is fitted once per set. ``make(K)`` is a
    stand-in for ``TPHSMM(K)`` whose ``fit`` returns the shared fitted model."""

    def __init__(self):
        self.models: dict[tuple, TPHSMM] = {}
        self.fit_cpu: dict[tuple, float] = {}
        self.cpu_s = 0.0  # CPU spent fitting
        self.charged_s = 0.0  # CPU the fits asked for would have cost unshared

    def make(self, K: int):
        shared = self

        class _Unfitted:
            n_states = K

            def fit(self, demos, progress=None) -> TPHSMM:
                key = (K, tuple(id(d) for d in demos))
                if key not in shared.models:
                    t0 = time.process_time()
                    shared.models[key] = TPHSMM(K).fit(demos)
                    shared.fit_cpu[key] = time.process_time() - t0
                    shared.cpu_s += shared.fit_cpu[key]
                shared.charged_s += shared.fit_cpu[key]
                return shared.models[key]
        return _Unfitted()


def _selection_row(demos) -> dict:
    fits = _SharedFits()
    runs = {K: leave_one_out(demos, lambda K=K: fits.make(K)) for K in CANDIDATES}
    fixed = {K: r["rmse_m"] for K, r in runs.items()}
    folds = {K: np.array(r["rmse_per_fold_m"]) for K, r in runs.items()}
    best = min(fixed, key=fixed.get)
    # CPU of one selection as `tamp learn` runs it, unshared: the fits it asked for at their cost, plus its scoring
    fitted, charged, t0 = fits.cpu_s, fits.charged_s, time.process_time()
    auto = leave_one_out(demos, lambda: AutoStates(make=fits.make, candidates=CANDIDATES))
    cpu = ((fits.charged_s - charged) + (time.process_time() - t0) - (fits.cpu_s - fitted)) / len(demos)
    # what `tamp learn` ships: K chosen from all the demonstrations (the fixed-K runs' own fits)
    learned = select_states(demos, CANDIDATES, make=fits.make).n_states
    return {"fixed_k_rmse_m": {str(k): v for k, v in fixed.items()}, "best_fixed_k": best, "best_fixed_rmse_m": fixed[best],
            "auto_rmse_m": auto["rmse_m"], "auto_final_error_m": auto["final_error_m"], "auto_k_per_fold": auto["states_per_fold"],
            "auto_over_best": round(auto["rmse_m"] / max(fixed[best], 1e-12), 3), "auto_cpu_s_per_selection": round(cpu, 2),
            "noise": _fold_noise(np.array(auto["rmse_per_fold_m"]), folds, best),
            "learned_k_from_all_demos": learned, "learned_k_is_best_fixed": bool(fixed[learned] <= fixed[best]),
            "bic_k": _bic_choice(demos), "pass": bool(auto["rmse_m"] <= fixed[best])}


def _fold_noise(auto: np.ndarray, folds: dict[int, np.ndarray], best: int) -> dict:
    """Is auto's gap to the best fixed K more than the folds' noise? The best fixed K is chosen in hindsight,
    on the very folds it is scored on. ``auto_minus_best``: the paired per-fold difference (mean and its
    standard error over the folds). ``k_chosen_without_test_fold``: the K with the lowest mean RMSE over
    the other folds, scored on the held-out one (a selection that never sees its test fold, from the same
    runs): its gap to the best fixed K is what choosing K costs even with every fixed-K run at hand."""
    n = len(auto)
    diff = auto - folds[best]
    ks = list(folds)
    table = np.stack([folds[k] for k in ks])  # (K, folds)
    loo = [table[int(np.argmin((table.sum(axis=1) - table[:, i]) / (n - 1))), i] for i in range(n)]
    runner_up = min((k for k in ks if k != best), key=lambda k: folds[k].mean())
    r = lambda v: round(float(v), 5)  # noqa: E731
    return {"auto_minus_best_m": r(diff.mean()), "auto_minus_best_se_m": r(diff.std(ddof=1) / np.sqrt(n)),
            "best_minus_runner_up_m": r(folds[best].mean() - folds[runner_up].mean()),
            "best_minus_runner_up_se_m": r((folds[best] - folds[runner_up]).std(ddof=1) / np.sqrt(n)),
            "k_chosen_without_test_fold_rmse_m": r(np.mean(loo)),
            "k_chosen_without_test_fold_over_best": round(float(np.mean(loo) / max(folds[best].mean(), 1e-12)), 3)}


# the shipped primitives' own demonstration sets (shoe_fitting/domain.yaml: approach and insertion with the
# tool's orientation); the position-only demos/ sets of the same primitives are scored too, as before
SHIPPED_POSE = ("approach_foot", "insert_shoe")


def _model_selection(names: tuple[str, ...], held_out: bool) -> dict:
    sets = {name: load_demos(SHOE / "demos" / name) for name in names}
    sets.update({f"{name}_pose_shipped": load_demos(SHOE / "demos_pose" / name) for name in SHIPPED_POSE if name in names})
    if held_out:  # the cup handover's primitives, learned with states: auto
        sets.update({f"{name}_cup_handover": load_demos(CUP / "demos" / name) for name in ("grasp_cup", "offer_cup")})
    sets["synthetic_2d_seed7"] = reach_2d(10, np.random.default_rng(7))
    if held_out:
        sets["synthetic_2d_seed2027_held_out"] = reach_2d(10, np.random.default_rng(2027))
        # seed 2027 has been looked at since; 4242 was fixed before any of its results were seen (session 5),
        # 6151 in session 6 before any of its results were seen (4242's fixed-K rows had been seen in a log)
        sets["synthetic_2d_seed4242_held_out"] = reach_2d(10, np.random.default_rng(4242))
        sets["synthetic_2d_seed6151_held_out"] = reach_2d(10, np.random.default_rng(6151))
        # 9467 fixed in session 7 before any of its results were seen, with 6151 kept unseen while the rule changed
        sets["synthetic_2d_seed9467_held_out"] = reach_2d(10, np.random.default_rng(9467))
    rows = {name: _selection_row(demos) for name, demos in sets.items()}
    return {"criterion": "leave-one-out RMSE; auto picks K per fold from the training demos only",
            "per_set": rows, "pass": all(r["pass"] for r in rows.values()),
            "learned_k_is_best_fixed_on_every_set": all(r["learned_k_is_best_fixed"] for r in rows.values()),
            "worst_auto_over_best": max(r["auto_over_best"] for r in rows.values()),
            "fixed_k_chosen_elsewhere": _chosen_elsewhere(rows)}


def _chosen_elsewhere(rows: dict) -> dict:
    """A fair fixed-K baseline: the best fixed K in hindsight is the minimum of ten RMSEs measured on the
    very folds it is scored on (optimistically biased). A K fixed in advance is chosen on other data:
    for each set, the K with the lowest mean RMSE relative to each other set's best (the held-out
    synthetic set: the K of the development one), scored on this set, against auto's RMSE there."""
    out = {}
    for name, row in rows.items():
        if name.endswith("held_out"):
            others = [n for n in rows if n.startswith("synthetic") and n != name]
        else:
            others = [n for n in rows if n != name and not n.endswith("held_out")]
        if not others:
            continue
        rel = {k: np.mean([rows[o]["fixed_k_rmse_m"][k] / rows[o]["best_fixed_rmse_m"] for o in others])
               for k in row["fixed_k_rmse_m"]}
        k = min(rel, key=rel.get)
        fixed = row["fixed_k_rmse_m"][k]
        out[name] = {"k": int(k), "rmse_m": fixed, "auto_over_it": round(row["auto_rmse_m"] / max(fixed, 1e-12), 3)}
    return out


def _timings(repeats: int) -> dict:
    rng = np.random.default_rng(3)
    demos = random_frames_set(10, 3, rng)
    fit_s = _median_s(lambda: TPHSMM(6).fit(demos), repeats)
    model = TPHSMM(6).fit(demos)
    d = demos[0]
    gen_times = _times(lambda: model.generate(d.frames, d.x[0, :3], n_steps=200), repeats * 5)
    gen_s = statistics.median(gen_times)

    # baseline for synthesis: the same tracking problem as one least-squares solve
    mean, cov = model.state_gaussians(d.frames)
    from primitives.hsmm import state_sequence

    seq = state_sequence(model.durations, 200)
    sys = integrator(3, model.dt, True)
    prec = np.linalg.inv(cov)[seq]
    x0 = np.r_[d.x[0, :3], np.zeros(3)]
    riccati_s = _median_s(lambda: lqt_riccati(sys, mean[seq], prec, model.control_weight, x0), repeats * 5)
    batch_s = _median_s(lambda: lqt_batch(sys, mean[seq], prec, model.control_weight, x0), max(3, repeats))

    strap = load_demos(STRAP)
    ip = InteractionProMP.fit([s.x for s in strap], list(range(9)))
    arm = strap[0].x[0, :9]
    cond_s = _median_s(lambda: ip.condition(None, arm, 0.0), repeats * 20)

    out = {"machine_load_1min": round(os.getloadavg()[0], 2) if hasattr(os, "getloadavg") else None,
           "fit_s": round(fit_s, 4), "fit_setup": "10 demos x 200 steps x 3 frames, D = 6 (3-D pos + vel), K = 6",
           "em_iterations": int(model.params.history.shape[0]),
           "generate_s": round(gen_s, 5), "generate_min_s": round(min(gen_times), 5), "lqt_riccati_s": round(riccati_s, 5), "lqt_batch_baseline_s": round(batch_s, 5),
           "lqt_speedup_vs_batch": round(batch_s / riccati_s, 1),
           "promp_condition_s": round(cond_s, 6), "promp_size": f"{ip.promp.dim} dims x {ip.promp.n_basis} basis"}
    try:  # a reference EM (no task parameters): sklearn's full-covariance GMM on the stacked frame views
        from sklearn.mixture import GaussianMixture

        X = np.concatenate([np.concatenate(list(dd.local()), axis=1) for dd in demos])
        gm = lambda: GaussianMixture(6, covariance_type="full", reg_covar=1e-5, tol=1e-4, random_state=0).fit(X)  # noqa: E731
        sk_s = _median_s(gm, repeats)
        out["sklearn_gmm_baseline_fit_s"] = round(sk_s, 4)
        out["fit_ratio_tp_over_sklearn"] = round(fit_s / sk_s, 2)
    except ImportError:
        out["sklearn_gmm_baseline_fit_s"] = None
    out["pass"] = bool(fit_s < 0.5 and gen_s < 0.010 and cond_s < 0.001)
    return out


def _online(n_states: int) -> dict:
    """Re-estimation from elapsed time: the foot moves 3 cm at 40% of the insertion."""
    demos = load_demos(SHOE / "demos" / "insert_shoe")
    model = TPHSMM(n_states).fit(demos)
    d = demos[0]
    full = model.generate(d.frames, d.x[0, :3])
    k = int(0.4 * full.t.shape[0])
    moved = [d.frames[0], Frame(d.frames[1].A, d.frames[1].b + np.r_[0.0, 0.03, 0.0, 0.0, 0.0, 0.0])]
    rest = model.generate_online(moved, np.r_[full.x[k], full.dx[k]], elapsed=full.t[k])
    goal = model.generate(moved, d.x[0, :3]).x[-1]
    replan_s = _median_s(lambda: model.generate_online(moved, np.r_[full.x[k], full.dx[k]], elapsed=full.t[k]), 5)
    # held up: still at the start when 40% of the time has passed -> the whole motion is still to come
    held = model.generate_online(d.frames, np.r_[d.x[0, :3], np.zeros(3)], elapsed=full.t[k])
    return {"elapsed_s": round(float(full.t[k]), 3), "remaining_steps": int(rest.t.shape[0]),
            "total_s": round(float(rest.t[-1]), 3), "final_error_to_moved_goal_m": round(float(np.linalg.norm(rest.x[-1] - goal)), 5),
            "replan_s": round(replan_s, 5),
            "held_up": {"remaining_steps": int(held.t.shape[0]), "nominal_steps": int(full.t.shape[0]),
                        "path_rmse_vs_nominal_m": round(_rms(_arc(held.x), _arc(full.x)), 5),
                        "final_error_m": round(float(np.linalg.norm(held.x[-1] - full.x[-1])), 5)}}


def run(quick: bool = False) -> dict:
    names = CHECKED if quick else SHOE_PRIMITIVES
    n_states = 6
    t0 = time.perf_counter()
    result = {
        "benchmark": "primitives",
        "quick": quick,
        "leave_one_out": _shoe_loo(names, n_states),
        "orientation": _orientation(n_states),
        "strap_interaction_promp": _strap_loo(),
        "synthetic_2d_pos_vel_two_frames": _synthetic_2d(n_states),
        "speed_modulation": _speed(names, n_states),
        "online": _online(n_states),
        "model_selection": _model_selection(names, not quick),
        "timing": _timings(3 if quick else 7),
    }
    checked = [result["leave_one_out"][n]["pass"] for n in CHECKED]
    result["pass"] = bool(all(checked) and result["speed_modulation"]["pass"] and result["timing"]["pass"]
                          and result["model_selection"]["pass"])
    result["seconds"] = round(time.perf_counter() - t0, 2)
    return result
