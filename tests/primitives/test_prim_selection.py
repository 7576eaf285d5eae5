"""states: auto: K by cross-validated reproduction error; warnings; tamp learn reports it, tamp validate
refuses more states than samples."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from primitives import DemoSet, PrimitiveError, TPHSMM, save_demos
from primitives.evaluate import leave_one_out
from primitives.selection import AutoStates, select_states, support_warnings
from primitives.teacher import reach_2d
from tamp.cli import main
from tamp.learning import learn_domain

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def reach():
    return reach_2d(6, np.random.default_rng(3), n_steps=80)


def test_selection_scores_candidates_on_held_out_folds_and_picks_the_lowest(reach):
    sel = select_states(reach, candidates=(2, 3, 4, 5, 6), folds=3, patience=5)
    scores = dict(sel.scores)
    assert list(scores) == [2, 3, 4, 5, 6] and sel.folds == 3
    assert sel.n_states == min(scores, key=scores.get)
    assert scores[2] > scores[sel.n_states]  # two states cannot shape a via point and a final approach
    assert f"K={sel.n_states} by 3-fold" in sel.describe()


def test_by_default_the_choice_is_the_best_k_of_the_leave_one_out_table(reach):
    # the criterion is the protocol the primitive is judged by: each candidate's score is its leave-one-out RMSE
    sel = select_states(reach, candidates=(2, 4))
    assert sel.folds == len(reach) and sel.leave_one_out and "by leave-one-out cross-validated" in sel.describe()
    table = {K: leave_one_out(reach, lambda K=K: TPHSMM(K))["rmse_m"] for K in (2, 4)}
    assert {K: round(v, 5) for K, v in sel.scores} == table and sel.n_states == min(table, key=table.get)


def test_the_scan_stops_after_patience_candidates_without_improvement(reach):
    sel = select_states(reach, candidates=range(2, 13), folds=3, patience=1)
    ks = [k for k, _ in sel.scores]
    assert ks[-1] < 12 and dict(sel.scores)[ks[-1]] >= dict(sel.scores)[sel.n_states]


def test_auto_model_is_fitted_with_the_selected_k_on_the_given_demos_only(reach):
    train = DemoSet(reach.demos[:5], reach.fields, reach.frame_names)
    auto = AutoStates(candidates=(3, 4), folds=5)
    model = auto.fit(train)
    assert model.n_states == auto.selection.n_states and auto.selection.folds == 5  # one fold per training demo


def test_one_demonstration_cannot_be_cross_validated(reach):
    with pytest.raises(PrimitiveError, match="demos: 1 demonstration"):
        select_states(DemoSet(reach.demos[:1], reach.fields, reach.frame_names))


def test_a_k_the_data_cannot_support_is_warned_about(reach):
    assert support_warnings(reach, 4) == ()
    w = support_warnings(reach, 45)
    assert len(w) == 2 and "fewer than D (D + 3) / 2 = 14 samples per state" in w[0] and "2 samples" in w[1]


def test_tamp_learn_reports_the_chosen_k(tmp_path):
    save_demos(reach_2d(3, np.random.default_rng(5), n_steps=50), tmp_path / "demos" / "reach")
    res = learn_domain(tmp_path, {"reach": {"demos": "demos/reach"}})
    assert res[0].states.startswith("auto -> K=") and "cross-validated" in res[0].states
    again = learn_domain(tmp_path, {"reach": {"demos": "demos/reach"}})
    assert not again[0].refit and again[0].states == res[0].states  # the cache keeps the report


def test_tamp_validate_refuses_more_states_than_samples(tmp_path, capsys):
    dom = tmp_path / "shoe_fitting"
    shutil.copytree(REPO / "domains" / "shoe_fitting", dom, ignore=shutil.ignore_patterns("cache"))
    text = (dom / "domain.yaml").read_text()
    lines = text.splitlines()
    row = next(i for i, line in enumerate(lines) if line.strip().startswith("grasp_shoe: {demos:"))
    lines[row] = "  grasp_shoe: {demos: demos/grasp_shoe, model: tp-hsmm, states: 5000}"
    (dom / "domain.yaml").write_text("\n".join(lines) + "\n")
    assert main(["validate", str(dom / "domain.yaml")]) == 2
    err = capsys.readouterr().err
    assert f"domain.yaml:{row + 1}:" in err and "more than the 3810 samples" in err and "states: auto" in err
