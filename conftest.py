"""Collects every domains/*/scenarios/*.yaml as a pytest test (the scenario regression suite)."""

from __future__ import annotations

import pytest

from tamp.errors import InputError
from tamp.scenarios import load_scenario, run_scenario


def pytest_collect_file(parent, file_path):
    if file_path.suffix == ".yaml" and file_path.parent.name == "scenarios" and file_path.parent.parent.parent.name == "domains":
        return ScenarioFile.from_parent(parent, path=file_path)
    return None


class ScenarioFile(pytest.File):
    def collect(self):
        item = ScenarioItem.from_parent(self, name=self.path.stem)
        if _top_value(self.path, "world", "symbolic") == "sim":
            item.add_marker(pytest.mark.sim)
            item.add_marker(pytest.mark.slow)
        elif _top_value(self.path, "slow", "false").lower() in ("true", "yes"):
            item.add_marker(pytest.mark.slow)  # `slow: true` in the scenario: e.g. it needs minutes of training
        known = _top_value(self.path, "known_failure", "")
        if known:  # a regression the project knows of and reports; strict: passing again turns it red, so the mark goes
            item.add_marker(pytest.mark.xfail(reason=known.strip("\"'"), strict=True))
        yield item


def _top_value(path, key: str, default: str) -> str:
    """The value of a top-level ``key:`` line of a scenario file (read without parsing the YAML)."""
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if line.startswith(f"{key}:"):
            return line.split(":", 1)[1].split("#")[0].strip()
    return default


class ScenarioItem(pytest.Item):
    def runtest(self):
        result = run_scenario(load_scenario(self.path))
        if not result.passed:
            raise ScenarioFailed(result)

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, ScenarioFailed):
            result = excinfo.value.result
            steps = "\n".join(f"  {l.index}. {l.step.label()} -> {l.outcome or 'unexpected'}" for l in result.episode.lines)
            return f"scenario '{result.scenario.name}' failed:\n- " + "\n- ".join(result.failures) + "\nsteps:\n" + steps
        if isinstance(excinfo.value, InputError):
            return str(excinfo.value)
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, 0, f"scenario: {self.name}"


class ScenarioFailed(Exception):
    def __init__(self, result):
        super().__init__("scenario failed")
        self.result = result
