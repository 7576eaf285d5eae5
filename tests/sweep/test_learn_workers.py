"""`tamp learn --workers N`: a learning loop's pybullet labelling runs as sweep jobs and learns what serial learning does."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from tamp.cli import main

BACKPACK = Path(__file__).resolve().parents[2] / "domains" / "backpack"


def untimed(report: dict) -> dict:
    return {k: v for k, v in report.items() if not k.endswith("cpu_seconds")}


def _small_copy(where: Path) -> Path:
    """The backpack domain with a short stage 2 and one small active-labelling round (stage 3)."""
    shutil.copytree(BACKPACK, where, ignore=shutil.ignore_patterns("cache"))
    domain = where / "domain.yaml"
    text = domain.read_text(encoding="utf-8")
    for old, new in (("iterations: 30000", "iterations: 1500"), ("active_labels: 400", "active_labels: 16"),
                     ("active_batch: 100", "active_batch: 16")):
        assert old in text
        text = text.replace(old, new)
    domain.write_text(text, encoding="utf-8")
    return where


@pytest.mark.slow
def test_learn_on_two_workers_caches_the_same_policy_as_serial_learning(tmp_path, capsys):
    serial, parallel = _small_copy(tmp_path / "serial"), _small_copy(tmp_path / "parallel")
    assert main(["learn", str(serial / "domain.yaml")]) == 0
    assert main(["learn", str(parallel / "domain.yaml"), "--workers", "2"]) == 0
    capsys.readouterr()
    (a,), (b,) = (sorted((root / "cache").glob("*.npz")) for root in (serial, parallel))
    with np.load(a) as x, np.load(b) as y:
        assert sorted(x.files) == sorted(y.files)
        for name in set(x.files) - {"report"}:
            assert np.array_equal(x[name], y[name]), name
        assert untimed(json.loads(str(x["report"]))) == untimed(json.loads(str(y["report"])))
        assert json.loads(str(x["report"]))["active_learning"]["active_labels"] == 16  # stage 3 labelled in pybullet


def test_learn_refuses_workers_on_the_serial_backend(capsys):
    assert main(["learn", str(BACKPACK / "domain.yaml"), "--backend", "serial", "--workers", "2"]) == 2
    assert "--workers and --address are for the processes and ray backends" in capsys.readouterr().err
