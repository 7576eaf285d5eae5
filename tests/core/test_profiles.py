"""The person-profile store: what a run learned about a person is kept, and the next run starts from it."""

import json
from pathlib import Path

import numpy as np
import pytest

from tamp.cli import main
from tamp.errors import InputError
from tamp.kinds import load_domain
from tamp.profiles import ProfileStore, recall, remember
from tamp.sdk import DomainInfo

ROOT = Path(__file__).resolve().parents[2]
SHOE = ROOT / "domains" / "shoe_fitting"
INFO = DomainInfo("shoe_fitting", "symbolic", SHOE / "domain.yaml")


def test_save_load_and_runs_count(tmp_path):
    store = ProfileStore(tmp_path)
    assert store.load("alice", INFO) is None
    store.save("alice", INFO, {"speed": "slow"})
    store.save("alice", INFO, {"speed": "medium"})
    other = DomainInfo("tidying", "goal-selection", Path("x"))
    store.save("alice", other, {"points": []})
    assert store.load("alice", INFO) == {"speed": "medium"} and store.load("alice", other) == {"points": []}
    profile = store.read("alice")
    assert profile["entries"]["symbolic/shoe_fitting"]["runs"] == 2 and store.people() == ["alice"]
    assert not list(tmp_path.glob(".*"))  # no temporary files left behind
    assert store.reset("alice") and not store.reset("alice") and store.people() == []


@pytest.mark.parametrize("text, message", [
    ("{not json", "not valid JSON"),
    ('{"format": 1, "person": "bob", "entries": {}}', "belongs to person 'bob'"),
    ('{"format": 9, "person": "alice", "entries": {}}', "format is 9"),
    ('{"format": 1, "person": "alice", "entries": {"symbolic/x": {"data": 3}}}', "entry 'symbolic/x'"),
    ("[1, 2]", "top level must be an object"),
])
def test_a_corrupt_profile_is_bad_input_and_never_touches_the_others(tmp_path, text, message):
    store = ProfileStore(tmp_path)
    store.save("bob", INFO, {"speed": "slow"})
    (tmp_path / "alice.json").write_text(text)
    with pytest.raises(InputError, match=message) as exc:
        store.load("alice", INFO)
    assert "alice.json" in str(exc.value) and "tamp profile reset alice" in str(exc.value)
    assert store.load("bob", INFO) == {"speed": "slow"}


def test_person_ids_are_plain_names(tmp_path):
    with pytest.raises(InputError, match="not a plain name"):
        ProfileStore(tmp_path).path("../etc/passwd")


def test_symbolic_domain_keeps_the_adapted_preferences_and_rejects_unknown_levels(tmp_path):
    domain = load_domain(SHOE)
    user = domain.load_user(SHOE / "users" / "impatient.yaml")
    store = ProfileStore(tmp_path)
    remember(store, "carol", domain, domain.recall(user, {"speed": "medium"}), None)
    assert recall(store, "carol", domain, user).speed == "medium"
    store.save("carol", domain.info, {"speed": "warp"})
    with pytest.raises(InputError, match="speed 'warp' is not one of"):
        recall(store, "carol", domain, user)


def test_cli_run_keeps_the_profile_and_profile_show_and_reset(tmp_path, capsys):
    args = ["run", str(SHOE / "domain.yaml"), "--world", "symbolic", "--user", "impatient", "--person", "dan",
            "--profile-dir", str(tmp_path)]
    assert main(args) == 0
    assert "kept in" in capsys.readouterr().out
    assert main(["profile", "show", "dan", "--profile-dir", str(tmp_path)]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["entries"]["symbolic/shoe_fitting"]["data"] == {"speed": "quick", "verbosity": "quiet"}
    assert main(["profile", "reset", "dan", "--profile-dir", str(tmp_path)]) == 0
    assert main(["profile", "show", "dan", "--profile-dir", str(tmp_path)]) == 0
    assert "no profile of dan" in capsys.readouterr().out
    (tmp_path / "dan.json").write_text("{oops")
    assert main(args) == 2
    assert "dan.json:1:2" in capsys.readouterr().err


def test_tidying_second_visit_reuses_the_learned_profile(tmp_path, monkeypatch):
    domain = load_domain(ROOT / "domains" / "tidying")
    user = domain.load_user(ROOT / "domains" / "tidying" / "users" / "top_right.yaml")
    store = ProfileStore(tmp_path)
    remember(store, "erin", domain, user, None)
    again = recall(store, "erin", domain, user)
    first = domain.profile_for(user)
    assert np.allclose(again.learned.bandwidth, first.bandwidth) and np.allclose(again.learned.points, first.points)
    import tamp.goal_selection.kind as kind

    monkeypatch.setattr(kind, "fit_profile", lambda *a, **k: pytest.fail("refitted instead of recalling"))
    monkeypatch.setattr(kind, "acquire", lambda *a, **k: pytest.fail("taught again instead of recalling"))
    assert domain.profile_for(again) is again.learned


def test_a_correction_given_during_tamp_run_reaches_the_persons_profile(tmp_path, capsys):
    tidying = ROOT / "domains" / "tidying"
    events = tmp_path / "corrections.yaml"
    events.write_text("events:\n  - {after: place, move: {pink_block: [0, 0]}, say: this is not tidy}\n")
    args = ["run", str(tidying / "domain.yaml"), "--world", "symbolic", "--user", "top_right", "--person", "fay",
            "--profile-dir", str(tmp_path / "people")]
    assert main(args + ["--events", str(events)]) == 0
    out = capsys.readouterr().out
    assert "placement is labelled bad" in out and "profile refitted" in out and "kept in" in out
    domain = load_domain(tidying)
    user = domain.load_user(tidying / "users" / "top_right.yaml")
    corrected = recall(ProfileStore(tmp_path / "people"), "fay", domain, user).learned
    taught = domain.profile_for(user)
    assert len(corrected.points) > len(taught.points)  # the run's labels are in the kept profile
    assert main(args) == 0
    assert "continuing from fay's profile" in capsys.readouterr().out


def test_a_broken_events_file_is_bad_input_before_anything_runs(tmp_path, capsys):
    events = tmp_path / "corrections.yaml"
    events.write_text("events:\n  - {after: place, move: {green_thing: [0, 0]}}\n")
    trace = tmp_path / "run.jsonl"
    assert main(["run", str(ROOT / "domains" / "tidying" / "domain.yaml"), "--world", "symbolic",
                 "--events", str(events), "--trace", str(trace)]) == 2
    err = capsys.readouterr().err
    assert "corrections.yaml:2:" in err and "unknown object 'green_thing'" in err and "Traceback" not in err
    assert not trace.exists()
    events.write_text("event: []\n")
    assert main(["run", str(SHOE / "domain.yaml"), "--world", "symbolic", "--events", str(events)]) == 2
    assert "corrections.yaml:1:1" in capsys.readouterr().err


@pytest.mark.slow
def test_backpack_second_visit_starts_from_the_refined_q_weights(tmp_path):
    from tamp.executive import run_seeded

    domain = load_domain(ROOT / "domains" / "backpack")
    user = domain.load_user(ROOT / "domains" / "backpack" / "users" / "broken_arm.yaml")
    store = ProfileStore(tmp_path)
    first = run_seeded(domain, user, "symbolic", 0)
    assert first.steps > 1  # requests were made, so online refinement had transitions to learn from
    remember(store, "fay", domain, first.user, first.policy)
    refined = np.array(store.load("fay", domain.info)["theta"])
    second_user = recall(store, "fay", domain, user)
    policy = domain.planner(second_user).solve(domain.initial_state(second_user)).policy
    assert np.allclose(policy.q.theta, refined)
    fresh = domain.planner(user).solve(domain.initial_state(user)).policy
    assert not np.allclose(fresh.q.theta, refined)  # the first visit's online refinement changed the weights
