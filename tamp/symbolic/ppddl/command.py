"""The PPDDL converter behind ``tamp import ppddl`` and ``tamp export ppddl``."""

from __future__ import annotations

from pathlib import Path

import yaml

from ...artifacts import write_text_atomic
from ...errors import InputError
from ...sdk import Domain
from ..kind import Symbolic
from ..loader import load_symbolic
from ..model import UserModel
from ...yamlsource import load_text
from .reader import read_ppddl
from .writer import write_domain, write_problem


def import_files(domain_file: Path, problem_file: Path, out: Path) -> list[Path]:
    """Translate, check (the YAML loads as a tamp domain) and only then write ``out``."""
    text = yaml.safe_dump(read_ppddl(domain_file, problem_file), sort_keys=False, width=120)
    load_symbolic(load_text(text, str(out)), out)  # nothing is written when the result would not load
    write_text_atomic(out, text)
    return [out]


def export_domain(domain: Domain, user: UserModel, path: Path, out: Path) -> list[Path]:
    """Write ``domain.pddl`` and ``problem.pddl`` into the folder ``out``."""
    if not isinstance(domain, Symbolic):
        raise InputError.at(path, None, None, f"'{domain.name}' is not a kind: symbolic domain",
                            "export ppddl writes symbolic domains only")
    out.mkdir(parents=True, exist_ok=True)
    files = [out / "domain.pddl", out / "problem.pddl"]
    write_text_atomic(files[0], write_domain(domain.model, user))
    write_text_atomic(files[1], write_problem(domain.model))
    return files
