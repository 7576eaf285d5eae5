"""Every budget ends a run with its own status and a one-line reason, never a traceback.

The large synthetic domain (an 8 x 8 grid with 4 objects from ``fetch_grid``) used to end
``tamp plan`` / ``tamp run`` with a ``PlanningBudgetExceeded`` traceback.
"""

from dataclasses import replace
from pathlib import Path

import pytest
import yaml

from tamp.cli import main
from tamp.executive import run_seeded
from tamp.kinds import load_domain
from tamp.sdk import RunStatus
from tamp.symbolic.dump import dump_symbolic, dump_user
from tamp.symbolic.synthetic import fetch_grid

TINY = Path(__file__).parent / "fixtures" / "tiny"


def _write_grid(tmp_path: Path, size: int = 6, objects: int = 3, **limits) -> Path:
    domain, user = fetch_grid(size, objects)
    domain = replace(domain, **limits)
    data = dump_symbolic(domain)
    (tmp_path / "domain.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    (tmp_path / "users").mkdir()
    (tmp_path / "users" / "default.yaml").write_text(yaml.safe_dump(dump_user(user), sort_keys=False))
    return tmp_path / "domain.yaml"


@pytest.mark.parametrize("command", ["plan", "run"])
def test_state_budget_ends_plan_and_run_with_exit_1_and_a_reason(tmp_path, capsys, command):
    path = _write_grid(tmp_path, plan_states=200)
    assert main([command, str(path)]) == 1
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    line = next(l for l in out.splitlines() if "budget" in l or "result:" in l)
    assert "200 states" in line, out
    if command == "run":
        assert "planning state budget exhausted" in out


@pytest.mark.parametrize("command", ["plan", "run"])
def test_time_budget_ends_plan_and_run_with_exit_1_and_a_reason(tmp_path, capsys, command):
    path = _write_grid(tmp_path, plan_seconds=0.02)
    assert main([command, str(path)]) == 1
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "0.02 s" in out, out
    if command == "run":
        assert "planning time budget exhausted" in out


def test_step_and_replan_budgets_have_their_own_statuses():
    domain = load_domain(TINY / "domain.yaml")
    stubborn = domain.load_user(TINY / "users" / "stubborn.yaml")
    steps = run_seeded(domain, stubborn, "symbolic", seed=1, max_steps=2)
    assert steps.status is RunStatus.STEP_BUDGET and "after 2 steps" in steps.reason
    from tamp.symbolic.events import load_events
    from tamp.yamlsource import load_text

    events = load_events(domain.model, load_text("- {after: offer, set: [not holding(cup)]}", "e.yaml"), Path("e.yaml"))
    default = domain.load_user(TINY / "users" / "default.yaml")
    replans = run_seeded(domain, default, "symbolic", seed=0, events=events, max_replans=0)
    assert replans.status is RunStatus.REPLAN_BUDGET and "the budget is 0" in replans.reason


def test_plan_limits_are_validated_with_their_line(tmp_path, capsys):
    path = _write_grid(tmp_path)
    text = path.read_text().replace("plan_seconds: 10.0", "plan_seconds: -1")
    path.write_text(text)
    assert main(["validate", str(path)]) == 2
    line = next(n for n, l in enumerate(text.splitlines(), 1) if "plan_seconds" in l)
    assert f"domain.yaml:{line}:" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("command", ["plan", "run"])
def test_the_8x8_grid_with_4_objects_that_crashed_now_ends_with_its_budget(tmp_path, capsys, command):
    # it needs about 10 CPU-s: the default 10 s budget ran out only on a slow or loaded machine, so the
    # budget is given, at a fifth of that
    path = _write_grid(tmp_path, 8, 4)
    assert main([command, str(path), "--cpu-time", "2"]) == 1
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "budget" in out and "2 CPU-s" in out, out
