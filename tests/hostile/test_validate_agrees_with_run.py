"""Whatever ``tamp run`` rejects as bad input, ``tamp validate`` rejects first: on mutated shipped files
(seeded), every file that validates also runs without an input error. (Every corpus file is rejected
by validate itself, see test_corpus.)"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest

from tamp.bench.fuzz import OPS, TOKENS, Mutation, Sandbox, mutate, run_case

# files whose change costs no retraining, so a run right after validate is quick
FILES = (("shoe_fitting", "domain.yaml"), ("shoe_fitting", "users/default.yaml"),
         ("shoe_fitting", "scenarios/exp1_shoe_pulled_off.yaml"), ("handover", "domain.yaml"),
         ("handover", "users/subject1.yaml"), ("tidying", "users/top_right.yaml"), ("tidying", "data/top_right.json"))


def _cases(n: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        domain, file = FILES[int(rng.integers(len(FILES)))]
        yield domain, file, Mutation(OPS[int(rng.integers(len(OPS)))], float(rng.random()), float(rng.random()) * 0.05,
                                     TOKENS[int(rng.integers(len(TOKENS)))])


@pytest.mark.parametrize("n,seed", [pytest.param(60, 0, id="60-cases"),
                                    pytest.param(1000, 1, id="1000-cases", marks=pytest.mark.slow)])
def test_a_file_that_validates_also_runs(n, seed):
    disagreements, validated = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        box = Sandbox(Path(tmp))
        for domain, file, m in _cases(n, seed):
            original = (box.root / domain / file).read_bytes()
            with box.mutated(domain, file, mutate(original, m)):
                outcome, code, _ = run_case(box.argv(domain, file, "validate"))
                if outcome != "ok" or code != 0:
                    continue
                validated += 1
                user = ["--user", str(box.root / domain / file)] if "/users/" in f"/{file}" else []
                argv = ["run", str(box.root / domain), "--world", "symbolic", "--max-steps", "6", *user]
                outcome, code, text = run_case(argv)
                if outcome != "ok" or code not in (0, 1):
                    disagreements.append(f"{domain}/{file} {m}: validate 0, run {outcome} {code}: {text[-300:]}")
    assert validated >= n // 10  # the mutations leave enough files valid for the comparison to mean something
    assert not disagreements, disagreements[:3]
