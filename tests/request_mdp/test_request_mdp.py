"""The request-MDP kind: YAML checks, stage-1 models, learning, worlds."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from tamp.worlds import open_world

from tamp.sdk import Progress, WorldConfig
from tamp.errors import InputError
from tamp.kinds import load_domain
from tamp.yamlsource import load_text

ROOT = Path(__file__).resolve().parents[2] / "domains" / "backpack"
STAGE3 = "  active_labels: 400 "


@pytest.fixture(scope="module")
def domain():
    return load_domain(ROOT)


@pytest.fixture(scope="module")
def stage2_domain(tmp_path_factory):
    """The shipped domain without stage 3 (no pybullet labels when it trains: keeps the tests fast)."""
    d = tmp_path_factory.mktemp("stage2") / "backpack"
    shutil.copytree(ROOT, d, ignore=shutil.ignore_patterns("cache"))
    f = d / "domain.yaml"
    text = f.read_text()
    assert STAGE3 in text
    f.write_text(text.replace(STAGE3, "  active_labels: 0 "))
    return load_domain(d)


@pytest.fixture(scope="module")
def stage1(domain):
    from tamp.request_mdp.models import fit_stage1

    return fit_stage1(domain.spec, 0)


def _broken(tmp_path: Path, old: str, new: str) -> Path:
    d = tmp_path / "backpack"
    shutil.copytree(ROOT, d, ignore=shutil.ignore_patterns("cache"))
    f = d / "domain.yaml"
    text = f.read_text()
    assert old in text
    f.write_text(text.replace(old, new))
    return f


def test_backpack_domain_loads_with_five_requests_and_execute(domain):
    assert domain.info.kind == "request-mdp"
    assert domain.spec.actions == ("move_forward", "move_backward", "move_left", "move_right", "raise_right_arm", "execute")
    assert domain.spec.features.p == 150 and domain.spec.cost.failed == 5


def test_broken_domain_reports_every_problem_with_line_and_suggestion(tmp_path):
    f = _broken(tmp_path, "discount: 0.9", "discont: 0.9\nfeatures_: 1")
    text = f.read_text().replace("raise_right_arm: {speech", "raise_rigth_arm: {speech").replace("p: 150", "p: many")
    f.write_text(text)
    with pytest.raises(InputError) as e:
        load_domain(f)
    msgs = [p.format() for p in e.value.problems]
    assert any("discont" in m and "did you mean 'discount'" in m for m in msgs)
    assert any("raise_rigth_arm" in m and "raise_right_arm" in m for m in msgs)
    assert any("p: must be an integer" in m for m in msgs)
    assert all(p.line is not None for p in e.value.problems)


def test_cost_where_success_is_worse_than_failure_is_rejected(tmp_path):
    f = _broken(tmp_path, "success: -1}", "success: 9}")
    with pytest.raises(InputError, match="successful execution must cost less"):
        load_domain(f)


def test_unknown_training_person_is_named_with_known_users(tmp_path):
    f = _broken(tmp_path, "people: [cooperative, noisy]", "people: [cooperativ, noisy]")
    with pytest.raises(InputError, match="did you mean 'cooperative'"):
        load_domain(f)


def test_user_file_with_unknown_request_and_bad_compliance_is_rejected(domain, tmp_path):
    u = tmp_path / "u.yaml"
    u.write_text("person: x\ncompliance: 1.5\nrequests:\n  move_forwrd: {step: 0.1}\n")
    with pytest.raises(InputError) as e:
        domain.load_user(u)
    text = str(e.value)
    assert "move_forward" in text and "outside [0.0, 1.0]" in text


def test_scenario_event_with_unknown_field_is_rejected(domain, tmp_path):
    node = load_text("- {after: start, set: {elevaton: 80}}\n- {after: jump, set: {x: 1}}\n", tmp_path / "s.yaml")
    with pytest.raises(InputError) as e:
        domain.load_events(node, tmp_path / "s.yaml")
    assert "did you mean 'elevation'" in str(e.value) and "'jump' is not an action" in str(e.value)


def test_classifier_probability_matches_sklearn_calibrated_svm(domain, stage1):
    from sklearn.calibration import CalibratedClassifierCV
    from sklearn.model_selection import StratifiedKFold
    from sklearn.svm import SVC

    from tamp.request_mdp.models import read_poses

    clf = stage1.classifier
    poses, labels = read_poses(domain.spec.data.poses)
    z = (poses - clf.mean) / clf.scale
    ref = CalibratedClassifierCV(SVC(kernel="rbf", C=clf.C, gamma=clf.gamma), method="sigmoid",
                                 cv=StratifiedKFold(domain.spec.models.svm_folds, shuffle=True, random_state=0),
                                 ensemble=False).fit(z, labels)
    test = poses + np.random.default_rng(0).normal(0, 0.05, poses.shape)
    np.testing.assert_allclose(clf.probability(test), ref.predict_proba((test - clf.mean) / clf.scale)[:, 1], atol=1e-9)


def test_kde_samples_spread_by_the_cross_validated_bandwidth(stage1):
    disp = stage1.displacements
    rng = np.random.default_rng(0)
    s = disp.sample(0, 20000, rng)
    base = disp.samples[0]
    np.testing.assert_allclose(s.mean(0), base.mean(0), atol=0.01)
    np.testing.assert_allclose(s.var(0), base.var(0) + disp.bandwidths[0] ** 2, rtol=0.1, atol=1e-4)
    assert disp.bandwidths[0] in (0.005, 0.01, 0.02, 0.03, 0.05, 0.08)


def test_move_forward_displacement_model_moves_the_person_away_from_the_robot(stage1):
    d = stage1.displacements
    fwd = d.samples[d.requests.index("move_forward")]
    assert fwd[:, 0].mean() > 0.05 and abs(fwd[:, 1].mean()) < 0.03


def test_training_is_deterministic_and_beats_executing_at_once(domain, stage1):
    from tamp.request_mdp.learn import train_policy
    from tamp.request_mdp.qlearn import CostModel, Simulator, evaluate_model

    spec = domain.spec
    a = train_policy(spec, 3, iterations=8000, stage1=stage1)
    b = train_policy(spec, 3, iterations=8000, stage1=stage1)
    np.testing.assert_array_equal(a.q.theta, b.q.theta)
    sim, costs = Simulator.of(stage1), CostModel.of(spec)
    ev = evaluate_model(a.q, sim, costs, 1000, spec.learning.max_steps, np.random.default_rng(1))
    p = stage1.classifier.probability(sim.start(1000, np.random.default_rng(1)))
    baseline = (p * -costs.success + (1 - p) * -costs.failed).mean()  # execute at once, on average
    assert ev.summary()["reward"] > baseline + 0.5
    assert ev.summary()["success"] > p.mean() + 0.2


def test_promp_conditioned_on_a_demo_pose_stays_near_that_demo(domain):
    from tamp.request_mdp.promp import StrapPrimitive

    with np.load(domain.spec.execute.demos) as a:
        poses, trajs, groups = a["poses"], a["trajectories"], a["posture"]
    promp = StrapPrimitive.fit(poses, trajs, groups=groups)
    mean = promp.condition(poses[0])
    other = promp.condition(poses[1])
    assert mean.shape == trajs[0].shape
    assert np.abs(mean - trajs[0]).mean() < np.abs(other - trajs[0]).mean()


def test_symbolic_episode_ends_with_execute_and_policy_stops_after(stage2_domain):
    domain = stage2_domain
    user = domain.default_user()
    world = open_world(domain, WorldConfig("symbolic", user, np.random.default_rng(0)))
    obs = world.observe()
    policy = domain.planner(user).solve(obs.state).policy
    actions = []
    while not obs.state.executed and len(actions) < 12:
        step = policy.decide(obs.state)
        assert step is not None and step.utterance
        world.execute(step)
        obs = world.observe()
        actions.append(step.action)
    assert actions[-1] == "execute" and len(actions) <= domain.spec.learning.max_steps
    assert policy.decide(obs.state) is None
    assert domain.describe_state(obs.state)["executed"] is True


def test_strap_check_rejects_a_person_out_of_reach(domain):
    from tamp.request_mdp.person import Body
    from tamp.request_mdp.strap import rig_for

    scene = rig_for(domain.spec)
    try:
        far = scene.check(np.array(Body(1.6, 0.0, 1.4, 0.2, 0.2).pose()))
        good = scene.check(np.array(Body(0.5, 0.45, 1.48, 0.26, 0.26).pose()))
    finally:
        scene.close()
    assert not far.feasible and "IK" in far.reason
    assert good.feasible and good.joints


def test_exact_execute_is_the_average_cost_and_executes_where_success_is_likely(domain, stage1):
    from tamp.request_mdp.learn import train_policy
    from tamp.request_mdp.qlearn import CostModel, Simulator, evaluate_model

    assert domain.spec.learning.exact_execute is True  # the shipped domain opts into the exact variant (with the approximation its scenarios failed)
    t = train_policy(domain.spec, 5, iterations=4000, stage1=stage1, exact=True)
    x = stage1.starts[:20]
    p = stage1.classifier.probability(x)
    np.testing.assert_allclose(t.q.values(x)[:, -1], p * -1.0 + (1 - p) * 5.0)
    ev = evaluate_model(t.q, Simulator.of(stage1), CostModel.of(domain.spec), 500, domain.spec.learning.max_steps,
                        np.random.default_rng(2))
    executed = ev.extra["p_success"] > 0
    assert ev.extra["p_success"][executed].mean() > 0.75 > stage1.classifier.probability(stage1.starts).mean()


def test_learn_caches_the_policy_and_reuses_it(tmp_path):
    d = tmp_path / "backpack"
    shutil.copytree(ROOT, d, ignore=shutil.ignore_patterns("cache"))
    text = (d / "domain.yaml").read_text().replace("iterations: 30000", "iterations: 3000")
    text = text.replace(STAGE3, "  active_labels: 0 ")  # stage 3 has its own (slow) test
    (d / "domain.yaml").write_text(text)
    from tamp.request_mdp.learn import learn

    dom = load_domain(d)
    seen = _Seen()
    first = learn(dom, progress=seen)
    second = learn(dom)
    assert not first["cached"] and second["cached"] and first["cache"] == second["cache"]
    assert Path(first["cache"]).parent == d / "cache"
    assert seen.events and seen.events[-1] == ("stage 2 Q-learning iterations", 3000, 3000)
    again = _Seen()
    lines = dom.learn(progress=again, force=True)
    assert again.events[-1] == ("stage 2 Q-learning iterations", 3000, 3000) and lines[0].startswith("trained policy")


class _Seen(Progress):
    """Records what learning reports."""

    def __init__(self):
        self.events = []

    def say(self, text):
        self.events.append(text)

    def bar(self, label, done, total):
        self.events.append((label, done, total))



def test_stale_policy_is_listed_and_a_tampered_cache_is_not_used(tmp_path):
    from tamp import artifacts
    from tamp.request_mdp.learn import artifact, learn, load_or_train, stale
    d = tmp_path / "backpack"
    shutil.copytree(ROOT, d, ignore=shutil.ignore_patterns("cache"))
    text = (d / "domain.yaml").read_text().replace("iterations: 30000", "iterations: 1000")
    (d / "domain.yaml").write_text(text.replace(STAGE3, "  active_labels: 0 "))
    dom = load_domain(d)
    assert len(stale(dom.spec)) == 1 and "(no cache)" in stale(dom.spec)[0]
    seen = _Seen()
    q, s1 = load_or_train(dom.spec, seen)
    assert any("training" in str(e) and "no current cache" in str(e) for e in seen.events)
    assert ("stage 2 Q-learning iterations", 1000, 1000) in seen.events
    assert stale(dom.spec) == [] and learn(dom)["cached"]
    q2, _ = load_or_train(dom.spec)
    np.testing.assert_array_equal(q.theta, q2.theta)
    art = artifact(dom.spec)
    raw = art.path.read_bytes()
    art.path.write_bytes(raw[: len(raw) // 3])
    assert "checksum" in stale(dom.spec)[0]
    assert artifacts.load(art, lambda p: pytest.fail("a tampered cache must not be read")) is None


@pytest.mark.slow
def test_quick_benchmark_reports_every_claim():
    from tamp.bench.backpack import run

    result = run(quick=True)
    assert set(result["claims"]) >= {"sim_cooperative_success>=0.97", "classifier_precision>=0.9_fresh",
                                     "fig4_p150_actions_within_paper+-spread", "second_visit_raises<=half_first"}
    assert result["fig4"]["runs"] == 2 and "150-exact" in result["fig4"]["curves"]
    assert len(result["sim"]["users"]["cooperative"]["table1_blocks"]) == 1


def test_cached_stage1_models_equal_the_fitted_ones(tmp_path, domain):
    from tamp.request_mdp.learn import load_q, load_stage1, save, train_policy

    t = train_policy(domain.spec, 0, iterations=500)
    path = tmp_path / "p.npz"
    save(path, t)
    s1 = load_stage1(path)
    q, _ = load_q(path)
    x = t.stage1.starts[:50]
    np.testing.assert_allclose(s1.classifier.probability(x), t.stage1.classifier.probability(x))
    np.testing.assert_array_equal(s1.displacements.samples[2], t.stage1.displacements.samples[2])
    np.testing.assert_allclose(q.features(x) @ q.theta.T, t.q.features(x) @ t.q.theta.T)


@pytest.mark.slow
def test_learn_with_active_pybullet_labels_caches_a_refitted_classifier(tmp_path):
    from tamp.request_mdp.learn import learn, load_or_train

    d = tmp_path / "backpack"
    shutil.copytree(ROOT, d, ignore=shutil.ignore_patterns("cache"))
    text = (d / "domain.yaml").read_text().replace(STAGE3, "  active_labels: 30 ").replace("iterations: 30000", "iterations: 3000")
    (d / "domain.yaml").write_text(text.replace("  active_batch: 100 ", "  active_batch: 15 "))
    dom = load_domain(d)
    seen = _Seen()
    report = learn(dom, progress=seen)
    kept = report["active_learning"]["kept_stage3_labels"]
    assert kept > 0  # stage 3 starts from the labels the domain keeps (data/stage3_labels.csv)
    assert report["active_learning"]["labels_total"] == dom.spec.data.labelled + kept + 30
    assert [r["labels"] for r in report["active_learning"]["rounds"]] == [15, 30]
    assert ("stage 3 pybullet labels", 15, 30) in seen.events and ("stage 3 pybullet labels", 30, 30) in seen.events
    _q, s1 = load_or_train(dom.spec)
    plain = load_domain(ROOT)
    from tamp.request_mdp.models import fit_stage1

    base = fit_stage1(plain.spec, int(np.random.default_rng(0).integers(2 ** 31)))
    assert s1.classifier.support.shape != base.classifier.support.shape
    assert s1.labelled is not None and len(s1.labelled[1]) == dom.spec.data.labelled + kept + 30  # the labels are cached too


def test_missing_recordings_say_how_to_record_them(tmp_path):
    d = tmp_path / "backpack"
    shutil.copytree(ROOT, d, ignore=shutil.ignore_patterns("cache"))
    (d / "data" / "responses.csv").unlink()
    dom = load_domain(d)
    with pytest.raises(InputError, match="tamp.request_mdp.datagen"):
        dom.learn(Progress())


def test_plan_table_follows_the_greedy_policy_to_execute(stage2_domain):
    domain = stage2_domain
    from tamp.request_mdp.domain import PoseState
    from tamp.request_mdp.person import Body

    state = PoseState(Body(0.22, -0.2, 0.1, 0.2, 0.2).pose())
    policy = domain.planner(domain.default_user()).solve(state).policy
    rows = policy.table()
    assert rows and rows[0].step.action == policy.decide(state).action
    assert all(r.step.action != "execute" for r in rows[:-1])
    assert 0.0 <= policy.stats.goal_probability <= 1.0 and policy.stats.expected_steps >= 1


def test_strap_primitive_reproduces_the_shipped_demonstrations_in_pybullet(domain):
    # one CoProMP per demonstrated posture (arm raised, arm hanging), each one motion family with one
    # gripper roll, so the primitive conditioned on a demonstrated pose runs a feasible strap motion there
    # (a single ProMP over both postures reproduced 16 of 23)
    from tamp.request_mdp.promp import StrapPrimitive
    from tamp.request_mdp.strap import rig_for

    with np.load(domain.spec.execute.demos) as a:
        poses, posture = a["poses"], a["posture"]
    promp = StrapPrimitive.load(domain.spec.execute.demos)
    scene = rig_for(domain.spec)
    try:
        ok = np.array([scene.primitive_check(promp, p, fallback=False).feasible for p in poses])  # the ProMP alone
    finally:
        scene.close()
    raised, hanging = posture == 0, posture == 1
    assert raised.sum() == 23 and hanging.sum() == 23
    assert poses[raised, 5].min() > 0.3 and poses[hanging, 5].max() < 0.3  # elbow height (shoulder at 0.45)
    assert ok[raised].sum() >= 21 and ok[hanging].sum() >= 17


def test_execute_runs_the_primitive_of_the_nearest_demonstrated_posture(domain):
    from tamp.request_mdp.person import Body
    from tamp.request_mdp.promp import StrapPrimitive

    with np.load(domain.spec.execute.demos) as a:
        poses, posture = a["poses"], a["posture"]
    promp = StrapPrimitive.load(domain.spec.execute.demos)
    assert [promp.family(p) for p in poses] == list(posture)
    up = np.array(Body(0.5, 0.4, np.radians(85), np.radians(15), np.radians(15)).pose())
    down = np.array(Body(0.5, 0.4, np.radians(10), np.radians(15), np.radians(15)).pose())
    assert promp.family(up) == 0 and promp.family(down) == 1
    assert not np.allclose(promp.condition(up), promp.condition(down), atol=0.1)


@pytest.mark.slow
def test_cooperative_user_succeeds_in_the_pybullet_world_most_of_the_time(domain):
    from tamp.executive import run_seeded

    user = domain.default_user()
    eps = [run_seeded(domain, user, "sim", s) for s in range(20)]
    assert sum(e.succeeded for e in eps) >= 16


@pytest.mark.slow
def test_broken_arm_user_is_helped_in_the_pybullet_world_sometimes(domain):
    # the hanging-arm strap motion is feasible only in a band near the robot and depends on the arm's
    # swing and elbow flexion, which no request changes: about 60% over 100 seeds, never 0 as with
    # raised-arm demonstrations only
    from tamp.executive import run_seeded

    user = domain.load_user(domain.spec.users / "broken_arm.yaml")
    eps = [run_seeded(domain, user, "sim", s) for s in range(20)]
    assert sum(e.succeeded for e in eps) >= 8


def test_bench_names_why_each_pybullet_episode_failed(domain):
    """The sim block's failure breakdown reads the EXECUTE step's result: each cause of SimWorld.run_strap."""
    from types import SimpleNamespace as NS

    from tamp.bench.backpack import FAILURE_CAUSES, failure_cause
    from tamp.sdk import Step, StepResult, StepStatus

    def episode(ok, *results):
        lines = [NS(step=Step(action="move_left"), result=StepResult(StepStatus.SUCCEEDED))]
        lines += [NS(step=Step(action="execute"), result=r) for r in results]
        return NS(succeeded=ok, lines=lines)

    spec = domain.spec
    assert failure_cause(spec, episode(True, StepResult(StepStatus.SUCCEEDED))) == ""
    assert failure_cause(spec, episode(False)) == "no execute within max_steps"
    cases = [(StepResult(StepStatus.FAILED, reason="no IK solution for waypoint 2 (5.0 cm, 3 deg off)"), 0),
             (StepResult(StepStatus.FAILED, reason="no path to the arm: timeout"), 1),
             (StepResult(StepStatus.STOPPED, reason="person too close"), 2),
             (StepResult(StepStatus.SUCCEEDED, reason="the tool ended 6 cm from the shoulder"), 3),
             (StepResult(StepStatus.PREEMPTED, reason="stop"), 4)]
    for result, k in cases:
        assert failure_cause(spec, episode(False, result)) == FAILURE_CAUSES[k]
