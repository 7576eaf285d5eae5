"""Grounding: typed instantiation, reachability pruning, static folding, or/not/eq compilation."""

from pathlib import Path

from tamp.symbolic.grounding import ground, static_predicates
from tamp.symbolic.model import Action, And, Atom, Eq, Lit, Not, Or, Outcome, Prob, SymbolicDomain


def A(pred, *terms):
    return Atom(pred, tuple(terms))


def L(pred, *terms, positive=True):
    return Lit(A(pred, *terms), positive)


def make_domain(actions, init, goal, objects=(("r1", "room"), ("r2", "room"), ("r3", "room"), ("box", "item"))):
    return SymbolicDomain(
        name="test", source=Path("<test>"), types=("room", "item"), objects=objects,
        predicates=(("at", ("room",)), ("door", ("room", "room")), ("has", ("item",)), ("lit", ("room",)),
                    ("in", ("item", "room"))),
        actions=tuple(actions), init=frozenset(init), goal=goal)


GO = Action("go", (("a", "room"), ("b", "room")), And((L("at", "a"), L("door", "a", "b"))),
            (Outcome("ok", Prob("const", 1.0), add=(A("at", "b"),), delete=(A("at", "a"),)),))
TAKE = Action("take", (("i", "item"), ("r", "room")), And((L("at", "r"), L("in", "i", "r"))),
              (Outcome("ok", Prob("const", 1.0), add=(A("has", "i"),), delete=(A("in", "i", "r"),)),))


def corridor():
    # r1 -> r2 only; r3 is unreachable, the box is in r3
    return make_domain([GO, TAKE], [A("at", "r1"), A("door", "r1", "r2"), A("in", "box", "r3")], L("has", "box"))


def test_static_predicates_are_those_no_action_changes():
    assert static_predicates(corridor()) == frozenset({"door", "lit"})


def test_reachability_prunes_unreachable_actions_and_atoms():
    g = ground(corridor())
    labels = {ga.label() for ga in g.actions}
    assert labels == {"go(r1, r2)"}  # no door from r2, and nobody can reach r3 to take the box
    assert set(g.atoms) == {A("at", "r1"), A("at", "r2"), A("in", "box", "r3")}
    assert not g.goal  # has(box) is unreachable, so the goal DNF is empty (never holds)


def test_ground_actions_respect_parameter_types():
    d = make_domain([GO, TAKE], [A("at", "r1"), A("door", "r1", "r2"), A("in", "box", "r2")], L("has", "box"))
    g = ground(d)
    for ga in g.actions:
        types = dict(d.objects)
        assert all(types[arg] == t for arg, (_, t) in zip(ga.args, ga.action.params))
    assert {ga.label() for ga in g.actions} == {"go(r1, r2)", "take(box, r2)"}


def test_state_masks_round_trip_and_static_atoms_are_kept_out_of_the_mask():
    d = corridor()
    g = ground(d)
    m = g.mask(d.init)
    assert g.atoms_of(m) == d.init
    assert A("door", "r1", "r2") in g.static and m.bit_count() == 2
    # a state with different static atoms or an unknown fluent is not this grounding's
    assert g.try_mask(d.init - {A("door", "r1", "r2")}) is None
    assert g.try_mask(d.init | {A("has", "box")}) is None


def test_eq_or_not_preconditions_compile_to_the_right_dnf():
    # flip(a, b): a != b and (lit(a) or not at(b))
    flip = Action("flip", (("a", "room"), ("b", "room")),
                  And((Not(Eq("a", "b")), Or((L("lit", "a"), L("at", "b", positive=False))))),
                  (Outcome("ok", Prob("const", 1.0), add=(A("at", "b"),)),))
    d = make_domain([flip], [A("at", "r1"), A("lit", "r2")], L("at", "r3"))
    g = ground(d)
    labels = {ga.label() for ga in g.actions}
    assert not any(ga.args[0] == ga.args[1] for ga in g.actions)  # eq folded away
    # lit is static: flip(r2, x) has a TRUE clause; for others only 'not at(b)' remains
    by = {ga.label(): ga for ga in g.actions}
    assert by["flip(r2, r1)"].pre == ((0, 0),)
    s = g.mask(d.init)
    assert by["flip(r2, r1)"].applicable(s)
    assert not by["flip(r3, r1)"].applicable(s)  # at(r1) holds, r3 is not lit
    assert by["flip(r3, r2)"].applicable(s)
    assert "flip(r1, r1)" not in labels


def test_negated_disjunction_is_a_conjunction_of_negations():
    act = Action("wait", (("a", "room"),), Not(Or((L("at", "a"), L("has", "box")))),
                 (Outcome("ok", Prob("const", 1.0), add=(A("at", "a"),)),))
    d = make_domain([act], [A("at", "r1")], L("at", "r3"))
    g = ground(d)
    by = {ga.label(): ga for ga in g.actions}
    s = g.mask(d.init)
    assert not by["wait(r1)"].applicable(s)
    assert by["wait(r2)"].applicable(s)
    # has(box) is unreachable, so its negation is dropped from the clause entirely
    assert by["wait(r2)"].pre == ((0, 1 << g.index[A("at", "r2")]),)


def test_applicable_scan_matches_checking_every_action_in_file_order():
    from tamp.symbolic.synthetic import fetch_grid

    d, _ = fetch_grid(3, 2)
    g = ground(d)
    s = g.mask(d.init)
    assert g.applicable(s) == [ga for ga in g.actions if ga.applicable(s)]
    assert [ga.index for ga in g.actions] == sorted(ga.index for ga in g.actions)


def test_goal_with_or_holds_when_either_branch_holds():
    d = make_domain([GO], [A("at", "r1"), A("door", "r1", "r2")], Or((L("at", "r2"), L("at", "r3"))))
    g = ground(d)
    assert not g.is_goal(g.mask(d.init))
    assert g.is_goal(g.mask({A("at", "r2"), A("door", "r1", "r2")}))
