"""Helpers of the hostile-input tests: a private copy of a shipped domain and an in-process ``tamp``."""

from __future__ import annotations

import contextlib
import io
import shutil
import time
from pathlib import Path

import pytest

from tamp.cli import main

DOMAINS = Path(__file__).resolve().parents[2] / "domains"
NEEDS = {"cup_handover": ("shoe_fitting",)}  # domains whose files name another domain's folder


def copy_domain(name: str, into: Path) -> Path:
    """``domains/<name>`` (with its caches, so nothing is relearned) copied under ``into``."""
    for other in (name, *NEEDS.get(name, ())):
        if not (into / other).exists():
            shutil.copytree(DOMAINS / other, into / other, symlinks=True)
    return into / name


def tamp(*argv: str) -> tuple[int, str, float]:
    """(exit code, stdout + stderr, CPU seconds) of ``tamp ARGV`` run in this process (CPU time: the
    machine is shared, so wall-clock bounds would fail at random)."""
    out, err = io.StringIO(), io.StringIO()
    started = time.process_time()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse
            code = exc.code if isinstance(exc.code, int) else 2
    return code, out.getvalue() + err.getvalue(), time.process_time() - started


@pytest.fixture
def domain_copy(tmp_path):
    return lambda name: copy_domain(name, tmp_path)
