"""Files the corpus cannot hold: FIFOs, devices behind symlinks, huge sizes; output paths; exit codes."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

from safeio import LIMITS, InputProblem, read_bytes
from tamp.cli import main

from .conftest import tamp


@pytest.fixture
def alarm():
    """Fail (instead of hanging the suite) when a read blocks for more than 5 s."""
    def ring(signum, frame):
        raise TimeoutError("the read blocked")

    previous = signal.signal(signal.SIGALRM, ring)
    signal.alarm(5)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


def test_a_fifo_given_as_domain_is_refused_without_blocking(tmp_path, alarm):
    fifo = tmp_path / "domain.yaml"
    os.mkfifo(fifo)
    code, output, _ = tamp("validate", fifo)
    assert code == 2 and "FIFO" in output and "domain.yaml" in output and "Traceback" not in output


def test_a_fifo_as_demo_manifest_is_refused(domain_copy, alarm):
    folder = domain_copy("shoe_fitting")
    manifest = folder / "demos" / "grasp_shoe" / "manifest.yaml"
    manifest.unlink()
    os.mkfifo(manifest)
    code, output, _ = tamp("validate", folder / "domain.yaml")
    assert code == 2 and "FIFO" in output and "manifest.yaml" in output


def test_a_symlink_to_dev_zero_is_refused(domain_copy, alarm):
    folder = domain_copy("shoe_fitting")
    user = folder / "users" / "default.yaml"
    user.unlink()
    user.symlink_to("/dev/zero")
    code, output, _ = tamp("validate", user)
    assert code == 2 and "character device" in output and "/dev/zero" in output


def test_a_symlinked_data_file_pointing_outside_the_domain_is_refused(domain_copy, tmp_path):
    folder = domain_copy("tidying")
    outside = tmp_path / "elsewhere.json"
    outside.write_bytes((folder / "data" / "top_right.json").read_bytes())
    dataset = folder / "data" / "top_right.json"
    dataset.unlink()
    dataset.symlink_to(outside)
    code, output, _ = tamp("validate", folder / "users" / "top_right.yaml")
    assert code == 2 and "outside the domain folder" in output


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    big = tmp_path / "domain.yaml"
    with big.open("wb") as f:
        f.truncate(LIMITS.max_text_bytes + 1)  # sparse: no memory, no disk
    with pytest.raises(InputProblem, match="the limit is"):
        read_bytes(big, "domain file", LIMITS.max_text_bytes)
    code, output, _ = tamp("validate", big)
    assert code == 2 and "the limit is" in output


def test_output_paths_are_checked_before_any_work(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    domain = Path(__file__).resolve().parents[2] / "domains" / "shoe_fitting"
    for argv in (["--trace", str(blocker / "run.jsonl")], ["--trace", str(tmp_path / "a\0b")],
                 ["--trace", str(tmp_path / ("x" * 300))], ["--snapshots", str(blocker / "snaps")]):
        code, output, seconds = tamp("run", domain, "--world", "symbolic", *argv)
        assert code == 2 and "Traceback" not in output, output
        assert ", world symbolic, seed" not in output  # refused before the run's first line
        assert seconds < 5


def test_an_internal_error_exits_3_with_a_one_line_bug_report_request(monkeypatch, capsys):
    from tamp import commands

    def broken(args):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(commands, "cmd_validate", broken)
    assert main(["validate", "x.yaml"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "internal error" in err[0] and "bug" in err[0] and "report" in err[0]
