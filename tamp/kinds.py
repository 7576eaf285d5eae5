"""Registry of domain kinds: every kind, built-in or not, comes through the entry-point group ``tamp.domain_kinds``.

The three built-in kinds are declared in ``pyproject.toml`` exactly as a third-party
package declares its own; :func:`register_kind` adds one in-process (tests, notebooks).
"""

from __future__ import annotations

import difflib
from importlib.metadata import entry_points
from pathlib import Path
from typing import Callable

from .errors import InputError
from .sdk import Domain, DomainKind
from .yamlsource import YMap, check_finite, load_file

ENTRY_POINT_GROUP = "tamp.domain_kinds"
_registered: dict[str, Callable[[], DomainKind]] = {}


def register_kind(name: str, factory: Callable[[], DomainKind]) -> None:
    """Register a kind under ``name`` (a class or any zero-argument factory)."""
    _registered[name] = factory


def available_kinds() -> list[str]:
    return sorted(set(_registered) | {ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)})


class KindLoadError(RuntimeError):
    """A kind is registered but its code cannot be imported or built (a broken plugin install)."""


def get_kind(name: str) -> DomainKind:
    if name in _registered:
        return _registered[name]()
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name == name:
            try:
                return ep.load()()
            except Exception as exc:  # a plugin's bug must read as a message, not a traceback of ours
                raise KindLoadError(f"kind '{name}' is registered as {ep.value} but cannot be loaded: "
                                    f"{type(exc).__name__}: {exc}") from exc
    raise KeyError(name)


def kind_worlds() -> dict[str, tuple[str, ...]]:
    """Every kind's world names (for ``--help``)."""
    out = {}
    for name in available_kinds():
        try:
            out[name] = tuple(w.name for w in get_kind(name).worlds)
        except Exception:  # a broken third-party kind must not break the help text
            out[name] = ()
    return out


def load_domain(path: str | Path) -> Domain:
    """Load any domain file: read its ``kind:`` and hand the mapping to that kind."""
    path = Path(path)
    if path.is_dir():
        path = path / "domain.yaml"
    node = load_file(path, "domain file", finite=False)  # a kind reports its own fields first
    if not isinstance(node, YMap):
        raise InputError.at(path, 1, 1, "a domain file must be a mapping (keys such as domain:, kind:, actions:)",
                            "start the file with 'domain: <name>' and 'kind: symbolic'")
    if "kind" not in node and "domain" not in node:
        looks = ("a scenario file" if "expect" in node else
                 "a user file" if path.parent.name == "users" else
                 "a scene file" if "robot" in node else None)
        if looks:
            raise InputError.at(path, 1, 1, f"this is {looks}, not a domain file",
                                "give the domain.yaml (scenarios run with 'tamp test'; users go with --user)")
    allow = node.pop("allow_outside_paths", False)  # read by tamp.yamlsource.inside_domain; no kind needs it
    if not isinstance(allow, bool):
        raise InputError.at(path, *(node.where() or (None, None)), "allow_outside_paths: must be true or false",
                            "write 'allow_outside_paths: true' to let this domain name files outside its folder")
    kind_name = node.get("kind", "symbolic")
    if not isinstance(kind_name, str):
        pos = node.where("kind")
        raise InputError.at(path, *(pos or (None, None)), "kind: must be a name", f"use one of {available_kinds()}")
    try:
        kind = get_kind(kind_name)
    except KeyError:
        pos = node.where("kind")
        close = difflib.get_close_matches(kind_name, available_kinds(), n=1)
        hint = f"did you mean '{close[0]}'? " if close else ""
        raise InputError.at(path, *(pos or (None, None)), f"unknown domain kind '{kind_name}'",
                            f"{hint}known kinds: {', '.join(available_kinds())}") from None
    except KindLoadError as exc:
        raise InputError.at(path, *(node.where("kind") or (None, None)), str(exc),
                            "reinstall the package that provides this kind (pip install -e . for the built-in ones)") from None
    try:
        domain = kind.load(node, path)
    except InputError:
        raise
    except Exception as exc:  # a kind's bug on this file: say which kind, keep the exit code of bad input
        check_finite(node, path)  # a NaN or infinity the kind did not check is the likelier cause
        where = type(kind).__module__.split(".")[0]
        raise InputError.at(path, None, None, f"kind '{kind_name}' failed to read this file: {type(exc).__name__}: {exc}",
                            f"this is a bug in the kind's package ({where}) unless the file is at fault; "
                            "kinds report bad input with tamp.errors.InputError.at(file, line, column, message, fix)") from exc
    check_finite(node, path)  # every number a kind accepted without a per-field check must still be finite
    return domain
