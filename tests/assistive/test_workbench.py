"""The workbench domain: task graph and SMDP-dual, belief, an episode, learning, profiles, bad input."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tamp.cli import main
from tamp.executive import run_seeded
from tamp.kinds import load_domain
from tamp.assistive.state import BenchState

ROOT = Path(__file__).resolve().parents[2]
DOMAIN = ROOT / "domains" / "workbench" / "domain.yaml"


@pytest.fixture(scope="module")
def domain():
    return load_domain(DOMAIN)


def _user(domain, name):
    return domain.load_user(DOMAIN.parent / "users" / f"{name}.yaml")


def test_smdp_dual(domain):
    g = domain.model.task
    assert sorted(s.label for s in g.skills) == sorted(["place_base()", "drill(left)", "drill(right)", "fasten(left)",
                                                        "fasten(right)", "wire()", "close_cover()"])
    edges = {(e.src, e.dst): e.features for e in g.edges}
    assert edges[("place_base()", "drill(left)")] == ("placed(base)",)
    assert edges[("drill(right)", "fasten(right)")] == ("drilled(right)",)
    assert ("drill(left)", "fasten(right)") not in edges
    assert {("fasten(left)", "wire()"), ("fasten(right)", "wire()")} <= set(edges)
    assert len(g.orderings) == 6  # two drill-then-fasten chains interleaved: C(4, 2)
    assert all(o[0] == "place_base()" and o[-2:] == ("wire()", "close_cover()") for o in g.orderings)


def test_belief_cues_and_learned_orderings(domain):
    learner = domain.learner(replace(_user(domain, "ana")))
    after_place = BenchState(frozenset({"placed(base)"}), leader="ana", done=("place_base()",))
    uniform = dict((s.label, p) for s, p in learner.belief(after_place))
    assert uniform == pytest.approx({"drill(left)": 0.5, "drill(right)": 0.5})
    cue = replace(after_place, cues=frozenset({"reaching(right)", "holding_drill"}))
    assert dict((s.label, p) for s, p in learner.belief(cue))["drill(right)"] == pytest.approx(0.9)
    both = replace(after_place, cues=frozenset({"reaching(left)", "reaching(right)", "holding_drill"}))
    for _ in range(4):
        learner.layers.record_ordering("ana", domain.model.task.orderings[0])
    b = dict((s.label, p) for s, p in learner.belief(both))
    first = domain.model.task.orderings[0][1]
    assert b[first] > 0.6  # ambiguous cues: the learned P(T_pi) decides


def test_a_failed_motion_counts_against_the_behaviour_like_a_rejection(domain):
    """The rule for failures (world_sim._failed): a behaviour whose motion failed is tried in this subtask (the
    assistive SMDP moves on to the others) and, once the subtask ends, counts as a rejection there: acceptance
    estimate, the time it lost, and dropped after ``drop_after`` in a row."""
    from tamp.assistive.state import Attempt, Subtask

    learner = domain.learner(replace(_user(domain, "cai"), name="cai_failures"))
    task = domain.model.task
    order = task.orderings[0]
    state = BenchState(task.work_atoms(task.state_after(order, 6)), leader="cai_failures", done=order[:6])
    assert order[6] == "close_cover()"
    for _ in range(3):  # the light has helped (fast), waiting was slow
        learner.absorb(Subtask("close_cover()", "cai_failures", (Attempt("light", "light_cai", 4.0, "helped", 0.0, "close_cover()"),), 4.0))
        learner.absorb(Subtask("close_cover()", "cai_failures", (Attempt("wait", "wait", 10.0, "waited"),), 10.0))
    first = learner.choose(state)[0].behaviour
    assert first == "light"
    after = replace(state, rejected=(first,))
    assert learner.choose(after)[0].behaviour != first  # within the subtask it is not tried again
    p0 = learner.layers.accept_probability("cai_failures", "close_cover()", first)
    for k in range(3):
        sub = Subtask("close_cover()", "cai_failures", (Attempt(first, "light_cai", 2.5, "failed", 0.0, "close_cover()"),
                                                        Attempt("wait", "wait", 7.0, "waited")), 9.5)
        learner.absorb(sub)
        assert learner.layers.is_dropped("cai_failures", "close_cover()", first) == (k == 2)
    assert learner.layers.accept_probability("cai_failures", "close_cover()", first) < p0
    assert learner.layers.lost_value("cai_failures", "close_cover()", first, 99.0) == pytest.approx(-2.5)  # the time it took
    assert learner.choose(state)[0].behaviour != first


def test_the_duration_layer_learns_d_s_with_the_lead_in(domain):
    """The seed's update uses d(s), the time spent in the task state. When the arm was still busy with the step
    before (a tidy, its way home) the worker was already on this subtask: those seconds belong to the first
    transition, else a choice whose chores spill into the task state looks cheaper than it is (pybullet)."""
    from tamp.assistive.state import Attempt, Subtask

    learner = domain.learner(replace(_user(domain, "ana"), name="ana_lead_in"))
    wait = Subtask("wire()", "ana_lead_in", (Attempt("wait", "wait", 8.7, "waited", 0.0, "wire()"),), 12.3)
    assert wait.transition_seconds() == pytest.approx((12.3,))
    learner.absorb(wait)
    assert learner.layers.duration_value("ana_lead_in", "wire()", "wait", 14.0) == (pytest.approx(-12.3), "own")
    rejected = Subtask("wire()", "ana_lead_in", (Attempt("light", "light_ana", 2.0, "rejected", 0.9, "wire()"),
                                                  Attempt("wait", "wait", 7.0, "waited", 0.0, "wire()")), 10.0)
    assert rejected.transition_seconds() == pytest.approx((3.0, 7.0))  # the lead-in on the first transition only
    learner.absorb(rejected)
    assert learner.layers.lost_value("ana_lead_in", "wire()", "light", 99.0) == pytest.approx(-3.0)
    assert learner.layers.duration_value("ana_lead_in", "wire()", "wait@after", 14.0) == (pytest.approx(-7.0), "own")


def test_episode_reaches_goal_and_learning_helps(domain):
    user = replace(_user(domain, "ben"))
    times = []
    for e in range(14):
        ep = run_seeded(domain, user, "symbolic", 40 + e)
        assert ep.succeeded, ep.reason
        times.append(ep.final_state["clock"])
    assert np.mean(times[-4:]) < 0.85 * np.mean(times[:3])
    learner = domain.learner(user)
    best = max(("hold_part_ben", "hold_part_ana"), key=lambda i: learner.layers.updates("ben", "drill(left)", i))
    assert learner.layers.updates("ben", "drill(left)", best) >= 3  # ben's stabilisation is what it learned to give


def test_profile_round_trip(domain):
    user = replace(_user(domain, "ana"))
    run_seeded(domain, user, "symbolic", 1)
    profile = json.loads(json.dumps(domain.remember(user, None)))
    again = domain.recall(_user(domain, "ana"), profile)
    assert domain.learner(again).layers.to_json() == domain.learner(user).layers.to_json()
    with pytest.raises(ValueError):
        domain.recall(user, {"format": 1, "layers": {"tries": {"a|b|c": "x"}}})


def _broken(tmp_path, old, new):
    text = DOMAIN.read_text().replace(old, new, 1)
    assert text != DOMAIN.read_text()
    folder = tmp_path / "wb"
    folder.mkdir()
    (folder / "scene.yaml").write_text((DOMAIN.parent / "scene.yaml").read_text())
    path = folder / "domain.yaml"
    path.write_text(text)
    return path, text.splitlines()


@pytest.mark.parametrize("old,new,needle,key", [
    ("      pre: [not placed(base)]", "      pre: [not placed(base), closed]", "cycle", "place_base:"),
    ("primitive: hand_tool_ana}", "primitive: hand_tool_anna}", "hand_tool_anna", "hand_tool_ana: {taught_by"),
    ("  alpha: 0.8 ", "  alpha: 1.5 ", "alpha", "alpha:"),
    ("target: {frame: offer}", "target: {frame: offerr}", "offerr", "target: {frame: offerr}"),
])
def test_bad_input_exit_2_with_file_line(tmp_path, capsys, old, new, needle, key):
    path, lines = _broken(tmp_path, old, new)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    line = next(i for i, text in enumerate(lines, 1) if key in text)
    assert f"{path}:{line}" in err and needle in err and "fix:" in err


def test_corrupt_profile_exit_2_and_others_kept(tmp_path, capsys):
    store = tmp_path / "profiles"
    assert main(["run", str(DOMAIN), "--world", "symbolic", "--person", "bob", "--profile-dir", str(store)]) == 0
    bob = (store / "bob.json").read_text()
    (store / "ana.json").write_text('{"format": 1, "person": "ana", "entries": {')
    assert main(["run", str(DOMAIN), "--world", "symbolic", "--person", "ana", "--profile-dir", str(store)]) == 2
    assert "ana.json" in capsys.readouterr().err
    assert (store / "bob.json").read_text() == bob
    assert main(["run", str(DOMAIN), "--world", "symbolic", "--person", "bob", "--profile-dir", str(store)]) == 0
    assert json.loads((store / "bob.json").read_text())["entries"]["assistive-smdp/workbench"]["runs"] == 2
