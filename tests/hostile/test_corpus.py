"""The hostile corpus (tests/hostile/corpus, written by generate.py): every file, dropped into a copy of
its domain, gives the expected exit code and message, names the file, never a traceback, in bounded time."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest

from .conftest import tamp

HERE = Path(__file__).resolve().parent
CASES = json.loads((HERE / "corpus.json").read_text(encoding="utf-8"))


def test_the_corpus_has_at_least_150_files_of_every_kind():
    assert len(CASES) >= 150
    assert {c["file"].split("/")[0] for c in CASES} >= {"yaml", "file", "numbers", "paths", "datasets", "csv", "npz"}
    assert all((HERE / "corpus" / c["file"]).is_file() for c in CASES)


def run_case(case: dict, tmp_path: Path, domain_copy) -> tuple[int, str, float, Path]:
    folder = domain_copy(case["domain"])
    target = folder / case["at"]
    shutil.copyfile(HERE / "corpus" / case["file"], target)
    if case["command"] == "validate-file":
        return (*tamp("validate", target), target)
    return (*tamp(case["command"], folder), target)


# every 8th case in the default suite (all kinds of attack show up), the whole corpus with -m slow
PARAMS = [pytest.param(c, id=c["file"], marks=() if i % 8 == 0 else pytest.mark.slow) for i, c in enumerate(CASES)]


@pytest.mark.parametrize("case", PARAMS)
def test_hostile_file_gives_its_expected_exit_code_and_message(case, tmp_path, domain_copy):
    code, output, seconds, target = run_case(case, tmp_path, domain_copy)
    assert "Traceback" not in output, output
    assert code == case["exit"], output
    assert re.search(case["expect"], output), f"expected /{case['expect']}/ in:\n{output}"
    if code == 2:
        assert target.name in output, output  # the message names the file at fault
    assert seconds < 5, f"took {seconds:.1f} s of CPU"
