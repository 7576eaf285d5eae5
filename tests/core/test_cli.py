"""The command line as a user meets it: exit codes, messages without tracebacks, traces."""

import json
import subprocess
import sys
from pathlib import Path

from tamp.cli import main

ROOT = Path(__file__).resolve().parents[2]
TINY = Path(__file__).parent / "fixtures" / "tiny"
BROKEN = sorted((ROOT / "tests" / "symbolic" / "broken").glob("*.yaml"))


def tamp(*args):
    return subprocess.run([sys.executable, "-m", "tamp.cli", *map(str, args)], capture_output=True, text=True, cwd=ROOT)


def test_broken_files_exit_2_with_line_and_no_traceback():
    assert len(BROKEN) >= 30
    result = tamp("validate", *BROKEN)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr + result.stdout
    for path in BROKEN:
        alone = main(["validate", str(path)])
        assert alone == 2, path.name


def test_each_broken_file_message_names_its_line(capsys):
    for path in BROKEN:
        main(["validate", str(path)])
        err = capsys.readouterr().err
        assert f"{path.name}:" in err and "error:" in err, path.name


def test_validate_ok_exit_0():
    result = tamp("validate", TINY)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count("ok ") == 4


def test_run_writes_trace_lines_and_summary(tmp_path):
    trace = tmp_path / "trace.jsonl"
    assert main(["run", str(TINY / "domain.yaml"), "--world", "symbolic", "--seed", "3", "--trace", str(trace)]) == 0
    lines = [json.loads(l) for l in trace.read_text().splitlines()]
    assert lines[-1]["summary"] and lines[-1]["status"] == "goal reached"
    for key in ("state", "action", "args", "speed", "verbosity", "utterance", "observed", "expected", "replanned", "plan_ms"):
        assert key in lines[0], key


def test_run_failed_task_exits_1():
    assert main(["run", str(TINY / "domain.yaml"), "--user", str(TINY / "users" / "stubborn.yaml"), "--world", "symbolic"]) == 1


def test_bad_arguments_exit_2(capsys):
    assert main(["bench", "no-such-benchmark"]) == 2
    assert main(["run", str(TINY / "domain.yaml"), "--world", "moon"]) == 2
    assert main(["run", str(TINY / "missing.yaml")]) == 2
    assert "not found" in capsys.readouterr().err


def test_plan_json_lists_policy():
    result = tamp("plan", TINY / "domain.yaml", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["stats"]["goal_probability"] > 0.99 and data["policy"]
