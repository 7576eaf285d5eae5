"""PPDDL in and out on IPPC problems shipped as test data (tests/symbolic/ppddl/ippc/<domain>/):
every one imports, validates, round-trips to an equal domain and plans to the value of exact VI;
constructs outside the subset exit 2 naming file:line."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from tamp.cli import main
from tamp.sdk import Budget
from tamp.symbolic.ppddl.command import import_files as import_ppddl
from tamp.symbolic.loader import load_symbolic
from tamp.symbolic.model import Atom, Forall, UserModel
from tamp.symbolic.planner import SymbolicPlanner
from tamp.symbolic.ppddl.writer import write_domain, write_problem
from tamp.yamlsource import load_file

IPPC = Path(__file__).parent / "ippc"
SCHEMA = json.loads((Path(__file__).parents[3] / "tamp" / "symbolic" / "schema.json").read_text())
PROBLEMS = sorted(p for p in IPPC.glob("*/p*.pddl")) + [Path(__file__).parent / "constructs" / "p01.pddl"]
SLOW_TO_SOLVE = {"exploding-blocksworld-p01", "triangle-tireworld-p03", "zenotravel-p01"}  # VI takes seconds
SLOW_TO_LOAD = {"zenotravel-p01"}  # load-time reachability warnings over ~9,000 bindings per action take seconds
USER = UserModel("default", "medium", "informative")


def _id(problem: Path) -> str:
    return f"{problem.parent.name}-{problem.stem}"


def _import(domain: Path, problem: Path, out: Path):
    import_ppddl(domain, problem, out)
    return load_symbolic(load_file(out, "domain file"), out)[0]


def _comparable(domain):
    return dataclasses.replace(domain, source=Path("x"), name="x", objects=tuple(sorted(domain.objects)))


@pytest.fixture(scope="module")
def round_trip(tmp_path_factory):
    """problem -> (imported domain, the domain after export and import again), computed once per problem."""
    cache: dict[Path, tuple] = {}

    def get(problem: Path):
        if problem not in cache:
            folder = tmp_path_factory.mktemp(_id(problem))
            first = _import(problem.parent / "domain.pddl", problem, folder / "first.yaml")
            (folder / "domain.pddl").write_text(write_domain(first, USER))
            (folder / "problem.pddl").write_text(write_problem(first))
            cache[problem] = first, _import(folder / "domain.pddl", folder / "problem.pddl", folder / "second.yaml")
        return cache[problem]

    return get


def test_the_shipped_ippc_problems_cover_four_domains():
    assert {p.parent.name for p in PROBLEMS} >= {"triangle-tireworld", "exploding-blocksworld", "rectangle-tireworld", "zenotravel"}


def test_every_construct_of_the_subset_is_read(tmp_path: Path):
    base = Path(__file__).parent / "constructs"
    domain = _import(base / "domain.pddl", base / "p01.pddl", tmp_path / "d.yaml")
    assert dict(domain.type_parents) == {"truck": "vehicle", "van": "vehicle"} and domain.objects_of("vehicle") == ("t1", "v1")
    drive = domain.action("drive")
    assert [o.prob.value for o in drive.outcomes] == pytest.approx([0.9, 0.05, 0.05])  # nested probabilistic, exact
    assert [o.reward for o in drive.outcomes] == [0.0, -4.0, 0.0] and drive.reward == -1.0  # no top-level reward: cost 1
    assert domain.action("open-place").reward == -2.0 and domain.action("load").outcomes[0].prob.value == 0.75
    assert isinstance(domain.goal.parts[0], Forall) and domain.action("reset").outcomes[0].when[0].params == (("w", "vehicle"),)


@pytest.mark.parametrize("problem", [pytest.param(p, marks=pytest.mark.slow) if _id(p) in SLOW_TO_LOAD else p
                                     for p in PROBLEMS], ids=[_id(p) for p in PROBLEMS])
def test_ippc_problem_imports_validates_and_round_trips_to_an_equal_domain(problem: Path, round_trip):
    first, second = round_trip(problem)
    assert _comparable(second) == _comparable(first)
    jsonschema.Draft202012Validator(SCHEMA).validate(yaml.safe_load(first.source.read_text()))


@pytest.mark.parametrize("problem", [pytest.param(p, marks=pytest.mark.slow) if _id(p) in SLOW_TO_SOLVE else p
                                     for p in PROBLEMS], ids=[_id(p) for p in PROBLEMS])
def test_ippc_problem_plans_to_the_value_of_value_iteration_before_and_after_the_round_trip(problem: Path, round_trip):
    first, second = round_trip(problem)
    # a CPU budget: the default 10 s of wall clock is not enough for VI on a loaded machine
    budget = Budget(seconds=600, cpu_seconds=60)
    exact = SymbolicPlanner(first, USER, method="vi").compute(first.init, budget)
    for domain in (first, second):
        # ILAO* converges to VI's fixed point; LRTDP stops at a Bellman residual of 1e-9, which leaves up to
        # ~1e-7 where a loop mixes slowly (4e-8 on the constructs problem)
        for method, tol in (("search", 1e-9), ("lrtdp", 1e-6)):
            policy = SymbolicPlanner(domain, USER, method=method).compute(domain.init, budget)
            shared = [s for s in exact.states() if policy.covers(s)]
            assert domain.init in shared
            for s in shared:
                assert policy.value(s) == pytest.approx(exact.value(s), abs=tol), (method, sorted(map(str, s)))
            assert policy.goal_probability(domain.init) == pytest.approx(exact.goal_probability(first.init), abs=tol)


def test_validate_accepts_an_imported_problem(tmp_path: Path):
    base = IPPC / "rectangle-tireworld"
    import_ppddl(base / "domain.pddl", base / "p01.pddl", tmp_path / "d.yaml")
    assert main(["validate", str(tmp_path / "d.yaml")]) == 0


@pytest.mark.parametrize("name", ["p01", "p02"])
def test_triangle_tireworld_goal_probability_is_the_known_optimum(name: str, tmp_path: Path):
    base = IPPC / "triangle-tireworld"
    domain = _import(base / "domain.pddl", base / f"{name}.pddl", tmp_path / "d.yaml")
    exact = SymbolicPlanner(domain, USER, method="vi").compute(domain.init)
    assert exact.goal_probability(domain.init) == pytest.approx(1.0, abs=1e-9)  # the route past the spares is safe


def test_rectangle_tireworld_keeps_reward_effects_and_bare_zero_arity_atoms(tmp_path: Path):
    base = IPPC / "rectangle-tireworld"
    domain = _import(base / "domain.pddl", base / "p01.pddl", tmp_path / "d.yaml")
    move = domain.action("move-r")
    assert move.reward == -10.0  # (decrease (reward) 10)
    assert any(w.add == (Atom("dead", ()),) for o in move.outcomes for w in o.when)  # (when (unsafe ?x ?y) dead)


def test_exploding_blocksworld_keeps_fractions_and_conditional_effects(tmp_path: Path):
    base = IPPC / "exploding-blocksworld"
    domain = _import(base / "domain.pddl", base / "p01.pddl", tmp_path / "d.yaml")
    put_down = domain.action("put-down")
    assert [o.prob.value for o in put_down.outcomes] == [0.4, 0.6]
    assert put_down.outcomes[0].when and not put_down.outcomes[1].when
    assert put_down.plain and domain.predicate_arity["on"] == 2


UNSUPPORTED = {
    "derived": ("(:derived (p) (q))", ":derived"),
    "fluent": ("(:action a :parameters () :effect (increase (fuel) 1))", "numeric fluents"),
    "requirement": ("(:requirements :durative-actions)", ":durative-actions"),
}


@pytest.mark.parametrize("case", sorted(UNSUPPORTED))
def test_unsupported_constructs_exit_2_naming_file_and_line(case: str, tmp_path: Path, capsys):
    text, expected = UNSUPPORTED[case]
    domain = tmp_path / "domain.pddl"
    domain.write_text(f"(define (domain d)\n  (:predicates (p) (q))\n  {text})\n")
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem p) (:domain d) (:init (p)) (:goal (q)))\n")
    out = tmp_path / "out.yaml"
    assert main(["import", "ppddl", str(domain), str(problem), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{domain}:3:" in err and expected in err and "Traceback" not in err
    assert not out.exists()


def test_unbalanced_parentheses_name_the_innermost_open_one(tmp_path: Path, capsys):
    domain = tmp_path / "domain.pddl"
    domain.write_text("(define (domain d)\n  (:predicates (p)\n")
    assert main(["import", "ppddl", str(domain), str(domain), "-o", str(tmp_path / "o.yaml")]) == 2
    assert f"{domain}:2:3: error: this '(' is never closed" in capsys.readouterr().err  # the innermost open one


def test_export_of_a_shipped_domain_reimports(tmp_path: Path):
    shoe = Path(__file__).parents[3] / "domains" / "shoe_fitting" / "domain.yaml"
    assert main(["export", "ppddl", str(shoe), "-o", str(tmp_path)]) == 0
    text = (tmp_path / "domain.pddl").read_text()
    assert "__slow__" in text and "(:metric maximize (reward))" in (tmp_path / "problem.pddl").read_text()
    back = _import(tmp_path / "domain.pddl", tmp_path / "problem.pddl", tmp_path / "back.yaml")
    assert len(back.actions) > 0


@pytest.mark.parametrize("k", [1, 2, 3])
def test_the_planner_bench_triangle_generator_matches_the_published_problem(k: int, round_trip):
    """tamp.bench.planner_ippc writes triangle-tireworld pk in YAML; the imported IPPC file agrees with it."""
    from tamp.bench.planner_ippc import triangle_tireworld
    from tamp.yamlsource import load_text

    generated = load_symbolic(load_text(triangle_tireworld(k), "generated.yaml"), Path("generated.yaml"))[0]
    imported, _ = round_trip(IPPC / "triangle-tireworld" / f"p{k:02d}.pddl")
    assert generated.init == imported.init and dict(generated.objects) == dict(imported.objects)
    ours = SymbolicPlanner(imported, USER, method="vi").compute(imported.init)
    theirs = SymbolicPlanner(generated, USER, method="vi").compute(generated.init)
    assert ours.value(imported.init) == pytest.approx(theirs.value(generated.init), abs=1e-9)
    assert ours.goal_probability(imported.init) == pytest.approx(theirs.goal_probability(generated.init), abs=1e-9)
