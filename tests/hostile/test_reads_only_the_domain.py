"""Validating, planning and running a domain opens no file outside its folder (an audit hook watches every
``open``: builtins, io and os.open), except the code and data of the installation itself."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from .conftest import copy_domain, tamp

ROOT = Path(__file__).resolve().parents[2]
_watch: dict = {"allowed": None, "seen": []}


def _hook(event: str, args: tuple) -> None:
    if event != "open" or _watch["allowed"] is None or not isinstance(args[0], (str, bytes, os.PathLike)):
        return
    path = os.path.realpath(os.fsdecode(args[0]))
    if not path.startswith(_watch["allowed"]) and "__editable__" not in path:  # the editable install's path hook
        _watch["seen"].append(path)


sys.addaudithook(_hook)  # hooks cannot be removed: this one only records while a test sets "allowed"


def _installation() -> tuple[str, ...]:
    import pybullet_data

    # /proc: libraries read their own process's maps (threadpoolctl under scikit-learn); not a file of anyone's
    roots = {sys.prefix, sys.base_prefix, pybullet_data.getDataPath(), os.devnull, f"/proc/{os.getpid()}/"}
    roots |= {str(ROOT / top) for top in ("tamp", "robots", "primitives", "safeio")}
    roots |= {p for p in sys.path if p and Path(p).is_dir() and "site-packages" in p}
    return tuple(os.path.realpath(r) for r in roots)


COMMANDS = [("validate",), ("plan",), ("run", "--world", "symbolic", "--max-steps", "8")]
DOMAIN_NAMES = ("shoe_fitting", "backpack", "tidying", "handover", "workbench", "cup_handover")


@pytest.mark.parametrize("name", DOMAIN_NAMES)
def test_validate_plan_and_run_open_nothing_outside_the_domain(name, tmp_path):
    folder = copy_domain(name, tmp_path)
    allowed = _installation() + (os.path.realpath(tmp_path),)  # cup_handover's demos are in ../shoe_fitting
    for command in COMMANDS:
        _watch["allowed"], _watch["seen"] = allowed, []
        try:
            code, output, _ = tamp(command[0], folder, *command[1:])
        finally:
            _watch["allowed"] = None
        assert code in (0, 1), output[-2000:]
        assert not _watch["seen"], f"{command[0]} {name} opened {sorted(set(_watch['seen']))[:5]}"


def test_the_hook_sees_a_read_outside(tmp_path):
    _watch["allowed"], _watch["seen"] = (os.path.realpath(tmp_path),), []
    try:
        with open(ROOT / "README.md", "rb"):
            pass
    finally:
        _watch["allowed"] = None
    assert os.path.realpath(ROOT / "README.md") in _watch["seen"]
