"""`tamp test` reports a scenario marked known_failure as KNOWN while it fails and as a failure once it passes."""

import shutil
from pathlib import Path

from tamp import commands

CANAL = Path(__file__).resolve().parents[1] / "domains" / "canal_shoe"


def _scenario(tmp_path: Path, goal: str, known: bool) -> Path:
    """A scenario of a copy of the small canal_shoe domain that expects ``goal``."""
    domain = tmp_path / "canal_shoe"
    (domain / "scenarios").mkdir(parents=True)
    shutil.copy(CANAL / "domain.yaml", domain / "domain.yaml")
    shutil.copytree(CANAL / "users", domain / "users")
    mark = 'known_failure: "a test of the mark"\n' if known else ""
    path = domain / "scenarios" / "s.yaml"
    path.write_text(f"name: s\ndomain: ../domain.yaml\n{mark}expect: {{goal: {goal}}}\n")
    return path


def test_a_failing_known_failure_is_reported_not_counted(tmp_path):
    status, lines = commands.scenario_report(_scenario(tmp_path / "a", "not_reached", known=True))
    assert status == "known" and lines[0].startswith("KNOWN") and "a test of the mark" in lines[0]
    suite = commands.run_suite([_scenario(tmp_path / "b", "not_reached", known=True)], 1, echo=False)
    assert (suite.passed, suite.failed, suite.known) == (0, 0, 1)


def test_a_passing_known_failure_is_a_failure(tmp_path):
    status, lines = commands.scenario_report(_scenario(tmp_path, "reached", known=True))
    assert status == "fail" and lines[0].startswith("FIXED") and "remove the known_failure" in lines[1]


def test_an_unmarked_failure_still_fails(tmp_path):
    status, lines = commands.scenario_report(_scenario(tmp_path, "not_reached", known=False))
    assert status == "fail" and lines[0].startswith("FAIL")
