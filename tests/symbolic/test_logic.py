"""The logic layer: quantifiers, implication, conditional/universal effects, nested outcomes,
fractions, outcome rewards, plain actions, type hierarchies, invariants and YAML 1.1 traps."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from tamp.cli import main
from tamp.errors import InputError
from tamp.symbolic.conditions import holds
from tamp.symbolic.dump import dump_symbolic
from tamp.symbolic.effects import check_invariants, outcome_distribution, violated_invariants
from tamp.symbolic.grounding import ground
from tamp.symbolic.loader import load_symbolic
from tamp.symbolic.mdp import GroundMDP
from tamp.symbolic.model import Atom, UserModel
from tamp.symbolic.planner import SymbolicPlanner
from tamp.symbolic.vi import enumerate_space
from tamp.yamlsource import load_file, load_text

DEPOT = Path(__file__).parent / "logic" / "depot.yaml"
USER = UserModel("u", "medium", "informative")


def _load(text: str, name: str = "d.yaml"):
    return load_symbolic(load_text(text, name), Path(name))[0]


def _errors(text: str) -> list[str]:
    with pytest.raises(InputError) as info:
        _load(text)
    return [p.format() for p in info.value.problems if p.severity == "error"]


@pytest.fixture(scope="module")
def depot():
    return load_symbolic(load_file(DEPOT, "domain file"), DEPOT)[0]


def test_subtype_objects_belong_to_the_parent_type(depot):
    assert depot.objects_of("vehicle") == ("t1", "v1")
    assert depot.objects_of("truck") == ("t1",)
    assert dict(depot.type_parents) == {"truck": "vehicle", "van": "vehicle"}


def test_a_parent_type_object_is_rejected_where_a_subtype_is_required():
    text = DEPOT.read_text().replace("  delivered: [vehicle]", "  delivered: [truck]")
    assert any("parameter 'w' is a vehicle, but this argument must be a truck" in e for e in _errors(text))


def test_forall_goal_needs_every_vehicle(depot):
    one = frozenset({Atom("delivered", ("t1",))})
    both = one | {Atom("delivered", ("v1",))}
    assert not holds(depot.goal, one, objects_of=depot.objects_of)
    assert holds(depot.goal, both, objects_of=depot.objects_of)
    g = ground(depot)
    assert not g.is_goal(g.mask(depot.init | {Atom("delivered", ("t1",))}))


def test_imply_in_a_precondition_blocks_loaded_trucks_to_a_closed_shop(depot):
    g = ground(depot)
    loaded = depot.init | {Atom("loaded", ("t1",))}
    labels = {ga.label() for ga in g.applicable(g.mask(loaded))}
    assert "drive(v1, depot, shop)" in labels and "drive(t1, depot, shop)" not in labels
    opened = loaded | {Atom("open", ("shop",))}
    assert "drive(t1, depot, shop)" in {ga.label() for ga in g.applicable(g.mask(opened))}


def test_conditional_effects_agree_between_grounding_and_explicit_states(depot):
    g = ground(depot)
    state = depot.init | {Atom("loaded", ("t1",)), Atom("open", ("shop",)), Atom("alarm", ())}
    for ga in g.applicable(g.mask(state)):
        explicit = outcome_distribution(depot, ga.action, ga.args, None, None, USER, use_responses=False)
        assert [o.outcome.name for o in explicit] == [o.name for o in ga.outcomes]
        for lifted, compiled in zip(explicit, ga.outcomes):
            assert g.atoms_of(compiled.apply(g.mask(state))) == lifted.apply(state), (ga.label(), lifted.outcome.name)


def test_conditional_effect_fires_only_when_its_condition_holds(depot):
    drive = depot.action("drive")
    state = depot.init | {Atom("loaded", ("t1",)), Atom("open", ("shop",))}
    done = outcome_distribution(depot, drive, ("t1", "depot", "shop"), None, None, USER, use_responses=False)[0]
    after = done.apply(state)
    assert Atom("delivered", ("t1",)) in after and Atom("loaded", ("t1",)) not in after
    empty = outcome_distribution(depot, drive, ("v1", "depot", "shop"), None, None, USER, use_responses=False)[0]
    assert Atom("delivered", ("v1",)) not in empty.apply(state)


def test_universal_effect_brings_every_undelivered_vehicle_back(depot):
    reset = depot.action("reset_alarm")
    state = frozenset({Atom("at", ("t1", "shop")), Atom("at", ("v1", "shop")), Atom("delivered", ("v1",)), Atom("alarm", ())})
    after = outcome_distribution(depot, reset, (), None, None, USER, use_responses=False)[0].apply(state)
    assert Atom("at", ("t1", "depot")) in after and Atom("at", ("t1", "shop")) not in after
    assert Atom("at", ("v1", "shop")) in after and Atom("alarm", ()) not in after


def test_nested_outcomes_multiply_and_fractions_read_exactly(depot):
    drive = depot.action("drive")
    probs = {o.name: o.prob.value for o in drive.outcomes}
    assert probs == pytest.approx({"outcome1": 0.9, "breakdown_towed": 0.05, "breakdown_stuck": 0.05})
    towed = next(o for o in drive.outcomes if o.name == "breakdown_towed")
    assert towed.reward == -4 and Atom("at", ("v", "depot")) in towed.add
    assert depot.action("load").outcomes[0].prob.value == 0.75
    assert depot.action("load").plain and not depot.action("load").is_motion


def test_outcome_reward_enters_the_expected_reward(depot):
    mdp = GroundMDP(ground(depot), USER)
    drive = next(ga for ga in mdp.grounding.actions if ga.label() == "drive(v1, depot, shop)")
    assert mdp.choices(drive)[0].reward == pytest.approx(-2 + 0.05 * -4)


def test_planner_equals_value_iteration_and_every_reachable_state_keeps_the_invariants(depot):
    search = SymbolicPlanner(depot, USER, method="search").compute(depot.init)
    exact = SymbolicPlanner(depot, USER, method="vi").compute(depot.init)
    assert search.value(depot.init) == pytest.approx(exact.value(depot.init), abs=1e-6)
    assert exact.goal_probability(depot.init) > 0.99
    g = ground(depot)
    space = enumerate_space(GroundMDP(g, USER), g.mask(depot.init), 100_000)
    assert len(space.states) > 20
    for s in space.states:
        assert not violated_invariants(depot, g.atoms_of(s))


def test_a_run_that_breaks_an_invariant_is_a_clear_error(depot):
    bad = frozenset({Atom("delivered", ("t1",)), Atom("loaded", ("t1",)), Atom("at", ("t1", "shop")), Atom("at", ("v1", "depot"))})
    with pytest.raises(InputError, match="breaks the invariant.*delivered"):
        check_invariants(depot, bad, "drive(t1, depot, shop)")


def test_tamp_run_stops_with_exit_2_when_a_step_breaks_an_invariant(tmp_path: Path, capsys):
    domain = tmp_path / "domain.yaml"
    domain.write_text(MINI.replace("  on:", '  "on":').replace("REWARD", "-1").replace(
        'add: ["on(x, y)"], del: [clear(y)]', 'add: ["on(x, y)"]') + "invariants:\n  - {if: [\"on(a, b)\"], then: [not clear(b)]}\n")
    assert main(["run", str(domain), "--world", "symbolic"]) == 2
    err = capsys.readouterr().err
    assert "after stack(a, b)" in err and "breaks the invariant(s) not on(a, b) or not clear(b)" in err
    assert "Traceback" not in err


def test_an_initial_state_that_breaks_an_invariant_is_rejected_at_load():
    text = DEPOT.read_text().replace('init: ["at(t1, depot)", "at(v1, depot)"]', 'init: ["at(t1, depot)"]')
    assert any("the initial state breaks the invariant" in e and "exists" in e for e in _errors(text))


def test_dump_loads_back_into_an_equal_domain(depot):
    again = load_symbolic(load_text(yaml.safe_dump(dump_symbolic(depot), sort_keys=False), str(DEPOT)), DEPOT)[0]
    assert again == depot


MINI = """domain: mini
types: [block]
objects: {block: [a, b]}
predicates:
  on: [block, block]
  clear: [block]
actions:
  stack:
    plain: true
    params: {x: block, y: block}
    pre: [clear(x), clear(y), x != y]
    outcomes:
      - {p: 1, add: ["on(x, y)"], del: [clear(y)]}
    reward: REWARD
init: [clear(a), clear(b)]
goal:
  - on(a, b)
"""


def test_yaml_boolean_trap_is_explained_once_not_at_every_use():
    errors = _errors(MINI.replace("REWARD", "-1"))
    assert len(errors) == 1, errors
    assert "the boolean true" in errors[0] and "YAML 1.1" in errors[0] and '"on"' in errors[0]
    fixed = _load(MINI.replace("REWARD", "-1").replace("  on: [block", '  "on": [block'))
    assert fixed.predicate_arity["on"] == 2


def test_yaml_exponent_trap_names_the_fix():
    errors = _errors(MINI.replace("  on:", '  "on":').replace("REWARD", "-1e+06"))
    assert len(errors) == 1 and "YAML 1.1" in errors[0] and "-1000000" in errors[0] and "-1.0e+06" in errors[0]


def test_pddl_subtype_syntax_is_answered_with_the_tamp_form():
    text = MINI.replace("types: [block]", "types: [block, car - vehicle]").replace("  on:", '  "on":').replace("REWARD", "-1")
    errors = _errors(text)
    assert len(errors) == 1 and "- car: vehicle" in errors[0] and "subtype" in errors[0]


def test_a_quantifier_variable_must_not_shadow_an_object():
    text = DEPOT.read_text().replace("  - forall: {w: vehicle}\n    holds: [delivered(w)]",
                                     "  - forall: {t1: vehicle}\n    holds: [delivered(t1)]")
    assert any("the variable 't1'" in e and "already an object" in e for e in _errors(text))


def test_a_boolean_object_name_is_reported_once():
    text = MINI.replace("  on:", '  "on":').replace("REWARD", "-1").replace("objects: {block: [a, b]}", "objects: {block: [a, b, yes]}") \
        .replace("init: [clear(a), clear(b)]", "init: [clear(a), clear(b), clear(yes)]")
    errors = _errors(text)
    assert len(errors) == 1 and "the boolean true" in errors[0], errors


def test_the_json_schema_accepts_the_logic_constructs():
    import json

    import jsonschema

    schema = json.loads((Path(__file__).parents[2] / "tamp" / "symbolic" / "schema.json").read_text())
    jsonschema.Draft202012Validator(schema).validate(yaml.safe_load(DEPOT.read_text()))
