"""``tamp import ppddl DOMAIN PROBLEM -o domain.yaml`` and ``tamp export ppddl DOMAIN -o DIR``."""

from __future__ import annotations

from pathlib import Path

import yaml

from .artifacts import write_text_atomic
from .cli import EXIT_OK
from .errors import InputError
from .symbolic.kind import Symbolic
from .symbolic.loader import load_symbolic
from .symbolic.ppddl.reader import read_ppddl
from .symbolic.ppddl.writer import write_domain, write_problem
from .yamlsource import load_text


def import_ppddl(domain_file: Path, problem_file: Path, out: Path) -> str:
    """Translate, check (the YAML loads as a tamp domain) and only then write ``out``; the YAML text."""
    text = yaml.safe_dump(read_ppddl(domain_file, problem_file), sort_keys=False, width=120)
    load_symbolic(load_text(text, str(out)), out)  # nothing is written when the result would not load
    write_text_atomic(out, text)
    return text


def cmd_import(args) -> int:
    for path in (args.domain, args.problem):
        if not path.is_file():
            raise InputError.at(path, None, None, "no such PPDDL file", "give the domain and the problem .pddl files")
    import_ppddl(args.domain, args.problem, args.out)
    print(f"wrote {args.out}")
    return EXIT_OK


def cmd_export(args) -> int:
    from .commands import _domain_and_user

    domain, user = _domain_and_user(args)
    if not isinstance(domain, Symbolic):
        raise InputError.at(args.path, None, None, f"'{domain.name}' is not a kind: symbolic domain",
                            "export ppddl writes symbolic domains only")
    args.out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(args.out / "domain.pddl", write_domain(domain.model, user))
    write_text_atomic(args.out / "problem.pddl", write_problem(domain.model))
    print(f"wrote {args.out / 'domain.pddl'} and {args.out / 'problem.pddl'}")
    return EXIT_OK
