"""``tamp import FORMAT FILES... -o OUT`` and ``tamp export FORMAT DOMAIN -o OUT``.

A format's converter lives with the kind it reads and writes and is found by module name (as
kinds are found by entry point), so the core does not import any kind.
"""

from __future__ import annotations

import importlib

from .cli import EXIT_OK
from .errors import InputError

#: format name -> module with import_files(*files, out) and export_domain(domain, user, path, out)
CONVERTERS = {"ppddl": "tamp.symbolic.ppddl.command"}


def _converter(name: str):
    return importlib.import_module(CONVERTERS[name])


def cmd_import(args) -> int:
    for path in (args.domain, args.problem):
        if not path.is_file():
            raise InputError.at(path, None, None, f"no such {args.format.upper()} file", "give the domain and the problem files")
    for path in _converter(args.format).import_files(args.domain, args.problem, args.out):
        print(f"wrote {path}")
    return EXIT_OK


def cmd_export(args) -> int:
    from .commands import _domain_and_user

    domain, user = _domain_and_user(args)
    for path in _converter(args.format).export_domain(domain, user, args.path, args.out):
        print(f"wrote {path}")
    return EXIT_OK
