"""Sweeps: records identical whatever the backend, resume, faults, and bad sweep files."""

from __future__ import annotations

import dataclasses
import json
import re

import pytest

from tamp.cli import main
from tamp.commands import untimed
from tamp.sweep import ProcessBackend, SerialBackend, comparable, run_sweep
from tamp.sweep.faults import FAULT_ENV
from tamp.sweep.overrides import apply, lookup, overridden_file
from tamp.sweep_file import load_sweep
from tamp.sweep_job import run_job

from sweep_helpers import SHOE, always_dies, small_sweep


def _without_attempts(record: dict) -> dict:
    return {k: v for k, v in comparable(record).items() if k not in ("attempts", "retried_because")}


@pytest.fixture(scope="module")
def serial_records(tmp_path_factory):
    jobs = load_sweep(small_sweep(tmp_path_factory.mktemp("serial"))).jobs()
    return jobs, run_sweep(jobs, SerialBackend(), run_job).records


def test_a_sweep_is_users_x_worlds_x_grid_x_seeds_in_order(serial_records):
    jobs, records = serial_records
    assert len(jobs) == 2 * 1 * 2 * 3
    assert [r["job"] for r in records] == list(range(12))
    assert [(r["user"], r["params"]["preferences.speed.penalty"], r["seed"]) for r in records[:4]] == [
        ("default", 0, 0), ("default", 0, 1), ("default", 0, 2), ("default", 5, 0)]
    assert all(r["ok"] and r["goal"] for r in records)
    assert {s for r in records if r["user"] == "impatient" for s in r.get("speeds", ["quick"])} >= {"quick"}


def test_processes_on_two_workers_give_the_serial_records(serial_records):
    jobs, records = serial_records
    with ProcessBackend(2) as backend:
        run = run_sweep(jobs, backend, run_job)
    assert [comparable(r) for r in run.records] == [comparable(r) for r in records]
    assert len({r["worker"] for r in run.records}) == 2  # both workers took jobs


def test_overrides_change_a_parsed_copy_next_to_the_domain():
    from tamp.kinds import load_domain

    with overridden_file(SHOE, (("preferences.speed.penalty", 7),)) as hidden:
        assert hidden.parent == SHOE.parent and hidden.name.startswith(".")
        assert load_domain(hidden).model.speed.penalty == 7
    assert not hidden.exists()
    assert lookup(apply({"a": {"b": [1, {"c": 2}]}}, (("a.b.1.c", 3),)), "a.b.1.c") == 3


class _Interrupt:
    """A job function that runs the real job but is interrupted (Ctrl-C) before the n-th one."""

    def __init__(self, after: int):
        self.after, self.ran = after, []

    def __call__(self, job):
        if len(self.ran) == self.after:
            raise KeyboardInterrupt
        self.ran.append(job.key)
        return run_job(job)


def test_an_interrupted_sweep_resumes_without_redoing_finished_jobs(tmp_path, serial_records):
    jobs, records = serial_records
    out = tmp_path / "sweep.jsonl"
    with pytest.raises(KeyboardInterrupt):
        run_sweep(jobs, SerialBackend(), _Interrupt(5), out)
    assert len(out.read_text().splitlines()) == 5  # every finished job is on disk
    with out.open("a") as handle:
        handle.write('{"job": 5, "key": "cut by the interr')  # a line cut mid-write
    second = _Interrupt(len(jobs))
    run = run_sweep(jobs, SerialBackend(), second, out, resume=True)
    assert run.resumed == 5 and run.skipped_lines == 1
    assert second.ran == [j.key for j in jobs[5:]]
    assert [comparable(r) for r in run.records] == [comparable(r) for r in records]
    assert [json.loads(line)["job"] for line in out.read_text().splitlines()] == list(range(12))  # job order
    third = _Interrupt(0)
    assert run_sweep(jobs, SerialBackend(), third, out, resume=True).resumed == 12 and third.ran == []


def test_a_killed_worker_has_its_job_retried_once_and_the_others_carry_on(tmp_path, monkeypatch, serial_records):
    jobs, records = serial_records
    marker = tmp_path / "killed"
    monkeypatch.setenv(FAULT_ENV, f"1@{marker}")  # the first job with seed 1 SIGKILLs its worker
    with ProcessBackend(2) as backend:
        run = run_sweep(jobs, backend, run_job)
    assert marker.exists()
    assert [r["job"] for r in run.retried] == [1]
    assert run.retried[0]["ok"] and run.retried[0]["attempts"] == 2 and "died" in run.retried[0]["retried_because"]
    assert not run.failed
    assert [_without_attempts(r) for r in run.records] == [_without_attempts(r) for r in records]


def test_a_job_whose_worker_always_dies_is_recorded_failed_with_the_reason(serial_records):
    jobs, _ = serial_records
    with ProcessBackend(2) as backend:
        run = run_sweep(jobs[:2], backend, always_dies)
    assert [(r["ok"], r["attempts"]) for r in run.records] == [(False, 2), (False, 2)]
    assert "worker process died" in run.records[0]["error"] and "on each of 2 attempts" in run.records[0]["error"]


@pytest.mark.parametrize("user", ["default", "impatient", "cautious"])
def test_the_recorded_reward_averages_to_the_planned_value(user):
    """Without surprises (the symbolic world samples the model) an episode's reward is a draw of the return
    whose expectation the planner computed: the mean of 100 seeds lies within 3 standard errors of V(init)."""
    import numpy as np

    from tamp.kinds import load_domain
    from tamp.sweep.spec import Job

    path = SHOE.parent / "users" / f"{user}.yaml"
    domain = load_domain(SHOE)
    person = domain.load_user(path)
    value = domain.planner(person).solve(domain.initial_state(person)).stats.value
    records = [run_job(Job(i, str(SHOE), str(path), user, "symbolic", i)) for i in range(100)]
    rewards = np.array([r["reward"] for r in records])
    assert all(r["goal"] and r["replans"] == 0 for r in records)
    assert abs(rewards.mean() - value) < 3 * rewards.std(ddof=1) / 10 and rewards.std() > 0


def test_tamp_sweep_writes_records_a_summary_and_resumes(tmp_path, capsys):
    sweep = small_sweep(tmp_path, seeds=2, extra="plot: {y: goal, x: preferences.speed.penalty}\n")
    out, png = tmp_path / "r.jsonl", tmp_path / "f.png"
    assert main(["sweep", str(sweep), "--out", str(out), "--plot", str(png)]) == 0
    text = capsys.readouterr().out
    assert "goal rate [95% CI]" in text and "reward [95% CI]" in text and "8 jobs, 8 ran to the end, 0 failed, 0 retried" in text
    assert png.stat().st_size > 0 and len(out.read_text().splitlines()) == 8
    assert main(["sweep", str(sweep), "--out", str(out)]) == 2  # would overwrite results
    assert "add --resume" in capsys.readouterr().err
    assert main(["sweep", str(sweep), "--out", str(out), "--resume"]) == 0
    assert "resumed: 8 finished jobs" in capsys.readouterr().out


BAD = {
    "unknown path": ("grid:\n  preferences.sped.penalty: [1, 3]\n", 6, "unknown parameter path 'preferences.sped.penalty'",
                     "did you mean 'speed'"),
    "wrong type": ("grid:\n  preferences.speed.penalty: [1, fast]\n", 6, "is a number in the domain", "give a number"),
    "empty grid": ("grid: {}\n", 5, "the grid is empty", "fix: give each parameter its values"),
    "no values": ("grid:\n  preferences.speed.penalty: []\n", 6, "has no values", "non-empty list"),
    "seeds not a range": ("grid:\n  preferences.speed.penalty: [1]\n", 4, "not a range of seeds", "{from: 0, to: 99}"),
    "seeds backwards": ("grid:\n  preferences.speed.penalty: [1]\n", 4, "is empty or negative", "0 <= from <= to"),
    "penalty the kind refuses": ("grid:\n  preferences.speed.penalty: [-2]\n", 6, "the domain does not load", "change or remove"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_sweep_files_exit_2_with_file_line_and_fix(tmp_path, capsys, case):
    grid, line, message, fix = BAD[case]
    seeds = {"seeds not a range": "0-99", "seeds backwards": "{from: 9, to: 2}"}.get(case, "{from: 0, to: 1}")
    path = tmp_path / "bad.yaml"
    path.write_text(f"domain: {SHOE}\nusers: [default]\nworlds: [symbolic]\nseeds: {seeds}\n{grid}", encoding="utf-8")
    assert main(["sweep", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:{line}:" in err and message in err and fix in err and "Traceback" not in err


def test_tamp_test_on_two_workers_prints_the_serial_lines_in_order(capsys):
    scenarios = sorted(SHOE.parent.glob("scenarios/pref_*.yaml"))[:4]
    args = ["test", *map(str, scenarios)]
    assert main(args) == 0
    serial = capsys.readouterr().out
    assert main([*args, "--workers", "2"]) == 0
    parallel = capsys.readouterr().out
    results = lambda text: untimed([line for line in text.splitlines() if "scenarios in" not in line])  # noqa: E731
    assert results(parallel) == results(serial) and "4 passed, 0 failed" in serial
    assert re.search(r"^4 scenarios in [\d.]+ s on 2 workers$", parallel, re.M)


def test_tamp_test_against_serial_checks_the_lines_and_prints_the_measured_speed_up(capsys):
    scenarios = sorted(SHOE.parent.glob("scenarios/pref_*.yaml"))[:3]
    assert main(["test", *map(str, scenarios), "--workers", "2", "--against-serial"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^serially: 3 scenarios in [\d.]+ s \(lines not shown", out, re.M)
    speed = re.search(r"against serial: the same lines in the same order; ([\d.]+) s serially, ([\d.]+) s on 2 workers: "
                      r"([\d.]+)x faster", out)
    assert speed and abs(float(speed[1]) / float(speed[2]) - float(speed[3])) < 0.02
    assert out.count("PASS ") == 3  # only the parallel run's lines are printed


def test_tamp_test_against_serial_fails_when_the_lines_differ(monkeypatch, capsys):
    import tamp.commands as commands

    real = commands.run_suite

    def run_suite(paths, workers, echo):  # a parallel run that loses a line must not pass
        run = real(paths, workers, echo)
        return dataclasses.replace(run, lines=run.lines[:-1]) if workers > 1 else run

    monkeypatch.setattr(commands, "run_suite", run_suite)
    scenarios = sorted(SHOE.parent.glob("scenarios/pref_*.yaml"))[:2]
    assert main(["test", *map(str, scenarios), "--workers", "2", "--against-serial"]) == 1
    assert "DIFFERENT lines from the serial run" in capsys.readouterr().out


def test_every_shipped_sweep_file_validates(capsys):
    shipped = sorted(SHOE.parents[1].glob("*/sweeps/*.yaml"))
    assert shipped and main(["validate", *map(str, shipped)]) == 0
    assert capsys.readouterr().out.count("(sweep: ") == len(shipped)
