"""Broken domain files: every one is rejected with a located, specific message (fixtures in broken/)."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from tamp.errors import InputError
from tamp.symbolic.loader import load_symbolic
from tamp.yamlsource import load_file, load_text

BROKEN = Path(__file__).parent / "broken"
FIXTURES = sorted(BROKEN.glob("*.yaml"))
SCHEMA = Path(__file__).parents[2] / "tamp" / "symbolic" / "schema.json"


def _expected(path: Path) -> str:
    first = path.read_bytes().split(b"\n", 1)[0].decode("utf-8")
    assert first.startswith("# expect:"), f"{path.name} must start with '# expect: <text>'"
    return first.split("expect:", 1)[1].strip()


def _load(path: Path):
    return load_symbolic(load_file(path, "domain file"), path)


def test_there_are_at_least_35_broken_fixtures():
    assert len(FIXTURES) >= 35


@pytest.mark.parametrize("path", FIXTURES, ids=[p.stem for p in FIXTURES])
def test_broken_file_is_rejected_with_located_message(path: Path):
    expected = _expected(path)
    with pytest.raises(InputError) as info:
        _load(path)
    message = str(info.value)
    assert expected in message
    matching = [p for p in info.value.problems if expected in p.format()]
    assert matching, message
    assert all(p.line is not None for p in matching), message
    assert all(p.file == str(path) for p in info.value.problems)
    assert all(p.severity == "error" for p in info.value.problems)


def test_every_error_in_a_file_is_reported_at_once():
    text = """domain: mini
types: [shoe]
objects: {shoe: [shoe]}
predicates: {grasped: [shoe]}
actions:
  grasp:
    params: {s: shoe}
    primitive: {name: grasp, frames: {target: s}}
    pre: [not grasped(s)]
    outcomes:
      - {name: ok, p: 1.5, add: [grasped(s)]}
    reward: 4
  drop:
    params: {s: shoe}
    speech: "I drop {x}"
    pre: [grasped(s)]
    outcomes: [{p: 1, del: [grasp(s)]}]
goal: [grasped(shoes)]
"""
    with pytest.raises(InputError) as info:
        load_symbolic(load_text(text, "all.yaml"), Path("all.yaml"))
    messages = [p.message for p in info.value.problems]
    assert len(messages) == 5, messages
    lines = {p.line for p in info.value.problems}
    assert {11, 12, 15, 17, 18} == lines


def test_flow_list_split_is_reported_once_with_the_block_list_fix():
    path = BROKEN / "flow_list_split_atom.yaml"
    with pytest.raises(InputError) as info:
        _load(path)
    assert len(info.value.problems) == 1
    problem = info.value.problems[0]
    assert "fitted(shoe" in problem.message and "right_foot)" in problem.message
    assert "- fitted(shoe, right_foot)" in problem.fix
    assert "unknown predicate" not in problem.message


def test_one_broken_declaration_gives_one_message_not_a_cascade():
    for name in ("types_number", "objects_list", "predicate_args_number", "param_unknown_type", "objects_unknown_type"):
        with pytest.raises(InputError) as info:
            _load(BROKEN / f"{name}.yaml")
        assert len(info.value.problems) == 1, (name, str(info.value))


@pytest.mark.parametrize("name", ["types_number", "objects_list", "prob_above_one", "positive_reward", "unknown_top_key",
                                  "outcomes_number", "missing_goal", "unknown_outcome_key", "neither_primitive_nor_speech",
                                  "missing_prob"])
def test_structurally_broken_files_fail_the_json_schema(name: str):
    schema = json.loads(SCHEMA.read_text())
    data = yaml.safe_load((BROKEN / f"{name}.yaml").read_text())
    errors = list(jsonschema.Draft202012Validator(schema).iter_errors(data))
    assert errors, name


def test_randomly_mutated_shoe_domains_raise_only_input_errors():
    """Mutations (deleted lines, values of the wrong kind, stray brackets) never crash the loader."""
    import random

    shoe = Path(__file__).parents[2] / "domains" / "shoe_fitting" / "domain.yaml"
    lines = shoe.read_text().splitlines()
    rng = random.Random(7)
    values = ["3", "[]", "{}", "null", "[1, 2]", "{a: 1}", "'x'", "true", "-1", "rest", "1.5", "[a, b]", "{or: 3}",
              "x(", "''", "{not: [1]}", "[[a]]", ".nan"]
    rejected = 0
    for _ in range(120):
        mutated = list(lines)
        for _ in range(rng.randint(1, 3)):
            j = rng.randrange(len(mutated))
            line = mutated[j]
            if rng.random() < 0.2:
                del mutated[j]
            elif ":" in line:
                mutated[j] = line[: line.index(":") + 1] + " " + rng.choice(values)
            else:
                k = rng.randrange(len(line) + 1)
                mutated[j] = line[:k] + rng.choice("(),{}!= x") + line[k:]
        try:
            load_symbolic(load_text("\n".join(mutated), shoe), shoe)
        except InputError as exc:
            rejected += 1
            assert all(p.line is not None for p in exc.problems), str(exc)
    assert rejected > 70  # most mutations break the file; the rest are harmless edits
