from pathlib import Path

import pytest

from tamp.goal_selection.actions import apply
from tamp.goal_selection.commands import History, parse, resolve
from tamp.kinds import load_domain
from tamp.yamlsource import load_file

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "tidying" / "domain.yaml"

CLASSES = ("pink", "yellow", "blue")
TESTSET = load_file(DOMAIN.parent / "data" / "commands.yaml")


@pytest.mark.parametrize("item", TESTSET["phrasings"], ids=lambda i: str(i["say"])[:40])
def test_phrasing_parses_to_the_expected_slots(item):
    got = [c.as_dict() for c in parse(item["say"], CLASSES).clauses]
    assert got == [dict(s) for s in item["slots"]]


@pytest.mark.parametrize("text", TESTSET["garbled"])
def test_garbled_or_out_of_domain_command_gets_a_clear_reply(text):
    p = parse(text, CLASSES)
    assert not p.ok and "I can get a block" in p.reply


def test_every_vocabulary_word_is_a_token_the_tokenizer_can_produce():
    from tamp.goal_selection.commands import _tokens, _vocabulary
    for word in _vocabulary(CLASSES):
        assert _tokens(word) == [word], word  # an entry no utterance can produce can never fire


def test_held_out_phrasings_parse_at_least_90_percent_right():
    held = load_file(DOMAIN.parent / "data" / "commands_heldout.yaml")["phrasings"]
    dev = {str(i["say"]).lower() for i in TESTSET["phrasings"]}
    unseen = [i for i in held if str(i["say"]).lower() not in dev]  # the paper's own lines are in both
    right = sum([c.as_dict() for c in parse(i["say"], CLASSES).clauses] == [dict(s) for s in i["slots"]]
                for i in unseen)
    assert len(unseen) >= 50 and right / len(unseen) >= 0.9


def test_test_set_is_large_enough():
    assert len(TESTSET["phrasings"]) >= 50 and len(TESTSET["garbled"]) >= 20


def test_random_junk_never_crashes(rng):
    alphabet = list("abcdefghijklmnopqrstuvwxyz ,.!?'0123456789") + ["pink ", "put ", "corner ", "it "]
    d = load_domain(DOMAIN)
    for _ in range(300):
        text = "".join(rng.choice(alphabet, size=int(rng.integers(0, 30))))
        res = resolve(parse(text, CLASSES), d.scene, d.init, History())
        assert isinstance(res.reply, str)


def run(d, state, text, history=History(), suggest=None):
    res = resolve(parse(text, d.scene.classes), d.scene, state, history, suggest)
    for s in res.steps:
        state, why = apply(d.scene, state, s)
        assert state is not None, why
    return state, res


def test_paper_dialogue_fills_object_and_corner_from_nearest_and_history():
    d = load_domain(DOMAIN)
    g = d.scene.grid
    state, res = run(d, d.init, "Get me a block")
    assert res.filled["object"] == "nearest matching object" and len(state.held) == 1
    state, res = run(d, state, "put it in the upper left corner", res.history)
    assert g.chebyshev(state.cells[state.cells.index(g.parse("top_left"))], g.parse("top_left")) == 0
    state, res = run(d, state, "Get me the yellow block", res.history)
    assert d.scene.objects[state.held[0]].cls == "yellow"
    state, res = run(d, state, "Put it in the corner, put it in the corner", res.history)
    assert res.filled["target"] == "interaction history"
    y = d.scene.index("yellow_block")
    assert g.chebyshev(state.cells[y], g.parse("top_left")) <= 1
    assert parse("This is tidy", d.scene.classes).clauses[0].label is True


def test_missing_object_comes_from_the_planners_next_step():
    d = load_domain(DOMAIN)
    b = d.scene.index("blue_basket")
    state, res = run(d, d.init, "get it", suggest=lambda s: (b, d.scene.grid.parse("top_right")))
    assert res.filled["object"] == "planner's next step" and state.held == (b,)
    state, res = run(d, state, "put it down", res.history, suggest=lambda s: (b, d.scene.grid.parse("top_right")))
    assert state.cells[b] == d.scene.grid.parse("top_right")


def test_asking_for_an_absent_colour_gets_a_reply_not_a_step():
    d = load_domain(DOMAIN)
    res = resolve(parse("get the pink basket", d.scene.classes), d.scene, d.init, History())
    assert res.steps == () and "cannot see a pink basket" in res.reply


def test_full_hand_gets_a_reply():
    d = load_domain(DOMAIN)
    state, _ = run(d, d.init, "get the pink block")
    res = resolve(parse("get the blue block", d.scene.classes), d.scene, state, History())
    assert res.steps == () and "hand is full" in res.reply


def test_domain_command_fills_a_missing_object_from_the_learned_profile():
    d = load_domain(DOMAIN)
    user = d.load_user(DOMAIN.parent / "users" / "pink_bottom_left.yaml")
    res = d.command("put it in the corner", d.init, user=user)
    assert res.filled["object"] == "planner's next step"
    state = d.init
    for s in res.steps:
        state, why = apply(d.scene, state, s)
        assert state is not None, why
    moved = next(i for i, (a, b) in enumerate(zip(d.init.cells, state.cells)) if a != b)
    assert not user.violations(d.scene, state.cells) or moved not in [v[1] for v in user.violations(d.scene, state.cells)]
    assert d.command("xyzzy", d.init).steps == ()
