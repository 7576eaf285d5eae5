"""Declared limitations (per-request costs), what a person's profile keeps, and active selection."""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tamp.errors import InputError
from tamp.kinds import load_domain

ROOT = Path(__file__).resolve().parents[2] / "domains" / "backpack"


@pytest.fixture(scope="module")
def domain():
    return load_domain(ROOT)


@pytest.fixture(scope="module")
def stage1(domain):
    from tamp.request_mdp.models import fit_stage1

    return fit_stage1(domain.spec, 0)


def test_the_broken_arm_person_declares_a_costly_raise_and_others_keep_the_domain_costs(domain):
    from tamp.request_mdp.qlearn import CostModel

    spec = domain.spec
    broken = domain.load_user(spec.users / "broken_arm.yaml")
    assert dict(broken.costs) == {"raise_right_arm": 3.0}
    assert CostModel.of(spec, dict(broken.costs)).requests == (1.0, 1.0, 1.0, 1.0, 3.0)
    assert CostModel.of(spec).requests == (1.0,) * 5 and domain.default_user().costs == ()


def test_a_request_cost_in_the_domain_applies_to_every_person(tmp_path):
    from tamp.request_mdp.qlearn import CostModel

    d = tmp_path / "backpack"
    shutil.copytree(ROOT, d, ignore=shutil.ignore_patterns("cache"))
    f = d / "domain.yaml"
    old = 'move_left: {speech: "Please take a step to your left.", label: MOVE LEFT}'
    text = f.read_text()
    assert old in text
    f.write_text(text.replace(old, old[:-1] + ", cost: 2}"))
    spec = load_domain(d).spec
    assert spec.request_costs["move_left"] == 2.0 and CostModel.of(spec).requests[2] == 2.0
    assert CostModel.of(spec, {"move_left": 1.0}).requests[2] == 1.0  # the person's own costs win


def test_a_cost_for_an_unknown_request_names_the_line_and_the_requests(domain, tmp_path):
    f = tmp_path / "u.yaml"
    f.write_text("person: x\ncompliance: 0.9\ncosts: {raise_left_arm: 3}\n")
    with pytest.raises(InputError) as e:
        domain.load_user(f)
    text = str(e.value)
    assert "u.yaml:3" in text and "raise_left_arm" in text and "raise_right_arm" in text


def test_a_declared_costly_raise_is_asked_for_less_in_the_model(domain, stage1):
    from tamp.request_mdp.learn import train_policy
    from tamp.request_mdp.qlearn import CostModel, Simulator, evaluate_model

    spec = domain.spec
    runs = {}
    for costs in ({}, {"raise_right_arm": 3.0}):
        t = train_policy(spec, 4, iterations=6000, stage1=stage1, exact=True, costs=costs)
        ev = evaluate_model(t.q, Simulator.of(stage1), CostModel.of(spec, costs), 800, spec.learning.max_steps,
                            np.random.default_rng(3))
        runs[bool(costs)] = ev.requests[:, 4].mean()
    assert runs[True] < 0.7 * runs[False]


def test_the_profile_keeps_weights_responses_and_costs_and_refuses_other_costs(domain):
    from tamp.request_mdp.adaptation import OnlineLearner
    from tamp.request_mdp.domain import RequestPolicy
    from tamp.request_mdp.learn import train_policy
    from tamp.sdk import PlanStats

    spec = domain.spec
    user = domain.load_user(spec.users / "broken_arm.yaml")
    t = train_policy(spec, 0, iterations=500)
    learner = OnlineLearner(spec, t.q, t.stage1, np.random.default_rng(0), dict(user.costs))
    x = t.stage1.starts[0]
    learner.step(x, 4, 3.0, x + 0.01)
    policy = RequestPolicy(spec, t.q, t.stage1.classifier, PlanStats(0, 0, 0, 0, 0, ""), learner)
    kept = domain.remember(user, policy)
    assert kept["costs"] == {"raise_right_arm": 3.0} and len(kept["responses"]["raise_right_arm"]) == 1
    back = domain.recall(user, kept)
    assert back.own_responses[0][0] == "raise_right_arm" and np.allclose(back.own_responses[0][1][0], 0.01)
    again = OnlineLearner(spec, t.q, t.stage1, np.random.default_rng(0), dict(user.costs), dict(
        (k, np.array(v)) for k, v in back.own_responses))
    assert again.responses() == kept["responses"]
    with pytest.raises(ValueError, match="costs"):
        domain.recall(replace(user, costs=()), kept)


def test_active_selection_takes_the_most_uncertain_poses_spread_apart(stage1):
    from tamp.request_mdp.active import select

    clf = stage1.classifier
    rng = np.random.default_rng(0)
    pool = stage1.starts[rng.integers(0, len(stage1.starts), 400)] + rng.normal(0, 0.05, (400, 9))
    p = clf.probability(pool)
    chosen = select(clf, pool, 10)
    assert len(set(chosen.tolist())) == 10
    u = p * (1 - p)
    assert u[chosen].min() >= np.sort(u)[-40]  # all from the shortlist of the 4 x 10 most uncertain
    assert u[chosen[0]] == u.max()


def test_calibration_metrics_bin_predictions_against_the_labels(stage1):
    from tamp.request_mdp.simrefine import metrics

    xs = stage1.starts[:60]
    p = stage1.classifier.probability(xs)
    m = metrics(stage1.classifier, xs, p >= 0.5)  # labels equal to the decisions
    assert m["accuracy"] == 1.0 and m["precision"] in (1.0, None)
    assert sum(b["poses"] for b in m["reliability"]) == 60
    assert m["brier"] == pytest.approx(float(np.mean((p - (p >= 0.5)) ** 2)), abs=1e-4)


def test_the_decision_backs_each_request_up_once_through_the_response_model(domain, stage1):
    # a request's value is its cost plus the discounted mean, over every response the model holds,
    # of the best value where it leads; EXECUTE keeps its classifier cost
    from tamp.request_mdp.learn import execute_cost, train_policy
    from tamp.request_mdp.qlearn import CostModel, Lookahead, QFunction

    spec = domain.spec
    q = train_policy(spec, 0, iterations=2000, stage1=stage1).q
    q = QFunction(q.features, q.theta, execute_cost(spec, stage1, exact=True))
    costs = CostModel.of(spec, {"raise_right_arm": 3.0})
    look = Lookahead(stage1.displacements, costs)
    x = stage1.starts[:3]
    v = look.values(q, x)
    for i in range(3):
        for a, d in enumerate(stage1.displacements.samples):
            want = costs.requests[a] + costs.discount * q.values(x[i] + d).min(axis=1).mean()
            assert v[i, a] == pytest.approx(want)
        assert v[i, -1] == pytest.approx(q.values(x[i])[0, -1])
    assert (look.greedy(q, x) == v.argmin(axis=1)).all()


def test_kept_stage3_labels_are_added_once_and_start_stage3_and_key_the_cache(tmp_path, monkeypatch):
    from types import SimpleNamespace

    import tamp.request_mdp.learn as learn
    from tamp.request_mdp.active import labelled_so_far
    from tamp.request_mdp.datagen import keep_stage3
    from tamp.request_mdp.models import read_poses

    d = tmp_path / "backpack"
    shutil.copytree(ROOT, d, ignore=shutil.ignore_patterns("cache"))
    spec = load_domain(d).spec
    stage1_poses, stage1_labels = read_poses(spec.data.poses)
    kept_poses, kept_labels = read_poses(spec.data.stage3)
    key = learn.cache_key(spec, 0, 150)
    new = np.array([[0.5, 0.1 * k, 0.45, 0.5, 0.0, 0.15, 0.5, 0.0, -0.1] for k in range(3)])
    cache = (np.concatenate([stage1_poses, kept_poses[:5], new]), np.concatenate([stage1_labels, kept_labels[:5], [1, 0, 1]]))
    monkeypatch.setattr(learn, "load_stage1", lambda path: SimpleNamespace(labelled=cache))
    keep_stage3(spec, [tmp_path / "a.npz", tmp_path / "b.npz"], "test")  # the same labels twice: kept once
    poses, labels = read_poses(spec.data.stage3)
    assert len(labels) == len(kept_labels) + 3 and np.allclose(poses[-3:], new) and list(labels[-3:]) == [1, 0, 1]
    _poses, known, kept = labelled_so_far(spec)
    assert kept == len(kept_labels) + 3 and len(known) == len(stage1_labels) + kept
    assert learn.cache_key(spec, 0, 150) != key  # new kept labels retrain the policy
