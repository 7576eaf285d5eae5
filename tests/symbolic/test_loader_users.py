"""User model files: the shipped users load, broken ones are rejected with located messages."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from tamp.errors import InputError
from tamp.symbolic.dump import dump_user
from tamp.symbolic.loader import load_symbolic, load_user
from tamp.symbolic.model import Prob
from tamp.symbolic.users import read_user
from tamp.yamlsource import load_file, load_text

ROOT = Path(__file__).parents[2]
SHOE = ROOT / "domains" / "shoe_fitting" / "domain.yaml"
USERS = SHOE.parent / "users"
USER_SCHEMA = json.loads((ROOT / "tamp" / "symbolic" / "user_schema.json").read_text())


@pytest.fixture(scope="module")
def shoe():
    domain, _ = load_symbolic(load_file(SHOE), SHOE)
    return domain


def test_shipped_users_load_with_their_preferences(shoe):
    found = {p.stem: load_user(p, shoe) for p in sorted(USERS.glob("*.yaml"))}
    assert {"default", "cautious", "impatient"} <= set(found)
    assert (found["default"].speed, found["default"].verbosity) == ("medium", "informative")
    assert (found["cautious"].speed, found["cautious"].verbosity) == ("slow", "informative")
    assert (found["impatient"].speed, found["impatient"].verbosity) == ("quick", "quiet")
    assert found["cautious"].response("approach_foot", "pulled_back") == \
        Prob("speed", 0.0, (("slow", 0.03), ("medium", 0.25), ("quick", 0.45)))
    assert found["default"].responses == () and all(u.adapt for u in found.values())
    assert found["impatient"].source == USERS / "impatient.yaml"


def test_shipped_users_match_the_user_schema():
    jsonschema.Draft202012Validator.check_schema(USER_SCHEMA)
    for path in USERS.glob("*.yaml"):
        jsonschema.Draft202012Validator(USER_SCHEMA).validate(yaml.safe_load(path.read_text()))


def test_user_round_trips_through_dump_user(shoe):
    user = load_user(USERS / "cautious.yaml", shoe)
    again = read_user(load_text(yaml.safe_dump(dump_user(user)), user.source), user.source, shoe)
    assert again == user


def _read(text: str, shoe):
    path = Path("/virtual/users/u.yaml")
    return read_user(load_text(text, path), path, shoe)


@pytest.mark.parametrize("text, expected, line", [
    ("speed: quik\nverbosity: quiet\n", "speed: is 'quik', which is not a speed level of the domain (did you mean 'quick'?)", 1),
    ("speed: quick\nverbosity: silent\n", "verbosity: is 'silent'", 2),
    ("speed: quick\n", "the user file has no verbosity:", 1),
    ("speed: quick\nverbosity: quiet\nadapt: sometimes\n", "adapt: must be true or false", 3),
    ("speed: quick\nverbosity: quiet\nspeeds: slow\n", "unknown key 'speeds'", 3),
    ("speed: quick\nverbosity: quiet\nresponses:\n  aproach_foot: {pulled_back: 0.1}\n", "did you mean 'approach_foot'", 4),
    ("speed: quick\nverbosity: quiet\nresponses:\n  approach_foot: {pulled: 0.1}\n", "has no outcome 'pulled' (did you mean 'pulled_back'?)", 4),
    ("speed: quick\nverbosity: quiet\nresponses:\n  approach_foot: {arrived: 0.5}\n", "takes the rest", 4),
    ("speed: quick\nverbosity: quiet\nresponses:\n  approach_foot: {pulled_back: rest}\n", "'rest' is not allowed", 4),
    ("speed: quick\nverbosity: quiet\nresponses:\n  approach_foot: {pulled_back: 1.5}\n", "outside [0, 1]", 4),
    ("speed: quick\nverbosity: quiet\nresponses:\n  approach_foot: {pulled_back: {slow: 0.1, medium: 0.1}}\n",
     "misses the speed level(s) quick", 4),
    ("speed: quick\nverbosity: quiet\nresponses:\n  insert_shoe: {foot_moved: 0.5, tired: 0.5, scared: 0.2}\n",
     "the outcome 'fitted' (p: rest) would get 1 - 1.2", 4),
    ("speed: quick\nverbosity: quiet\nresponses:\n  retreat: {withdrawn: 0.9}\n", "sum to 0.9, not 1", 4),
    ("- speed: quick\n", "a user file must be a mapping", 1),
])
def test_broken_user_is_rejected_with_a_located_message(shoe, text: str, expected: str, line: int):
    with pytest.raises(InputError) as info:
        _read(text, shoe)
    matching = [p for p in info.value.problems if expected in p.format()]
    assert matching, str(info.value)
    assert matching[0].line == line


def test_user_name_defaults_to_the_file_name(shoe, tmp_path: Path):
    path = tmp_path / "grandma.yaml"
    path.write_text("speed: slow\nverbosity: informative\n")
    user = load_user(path, shoe)
    assert user.name == "grandma" and user.adapt is True and user.description == ""


def test_missing_and_empty_user_files_are_input_errors(shoe, tmp_path: Path):
    with pytest.raises(InputError, match="user file not found"):
        load_user(tmp_path / "nobody.yaml", shoe)
    (tmp_path / "empty.yaml").write_text("")
    with pytest.raises(InputError, match="user file is empty"):
        load_user(tmp_path / "empty.yaml", shoe)
