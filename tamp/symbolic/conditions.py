"""Evaluating conditions on explicit states (sets of ground atoms)."""

from __future__ import annotations

import itertools
from typing import Callable, Iterator, Mapping, Sequence

from .model import And, Atom, Condition, Eq, Exists, Forall, Lit, Not, Or

#: type name -> its objects (subtypes included), e.g. ``SymbolicDomain.objects_of``
ObjectsOf = Callable[[str], Sequence[str]]


def holds(condition: Condition, state: frozenset[Atom], binding: Mapping[str, str] | None = None,
          objects_of: ObjectsOf | None = None) -> bool:
    """Whether ``condition`` is true in ``state``, with parameters replaced through ``binding``.

    ``objects_of`` gives the objects a ``forall`` / ``exists`` ranges over (needed only when the
    condition has one).
    """
    binding = binding or {}
    if isinstance(condition, Lit):
        atom = Atom(condition.atom.predicate, tuple(binding.get(t, t) for t in condition.atom.terms))
        return (atom in state) == condition.positive
    if isinstance(condition, Eq):
        same = binding.get(condition.left, condition.left) == binding.get(condition.right, condition.right)
        return same == condition.positive
    if isinstance(condition, And):
        return all(holds(part, state, binding, objects_of) for part in condition.parts)
    if isinstance(condition, Or):
        return any(holds(part, state, binding, objects_of) for part in condition.parts)
    if isinstance(condition, Not):
        return not holds(condition.part, state, binding, objects_of)
    if isinstance(condition, (Forall, Exists)):
        if objects_of is None:
            raise ValueError("a forall/exists condition needs objects_of (the domain's objects by type)")
        results = (holds(condition.part, state, b, objects_of) for b in extend(binding, condition.params, objects_of))
        return all(results) if isinstance(condition, Forall) else any(results)
    raise TypeError(f"not a condition: {condition!r}")


def extend(binding: Mapping[str, str], params: Sequence[tuple[str, str]], objects_of: ObjectsOf) -> Iterator[dict[str, str]]:
    """Every extension of ``binding`` that gives each (variable, type) of ``params`` an object."""
    names = [name for name, _ in params]
    for combo in itertools.product(*(objects_of(t) for _, t in params)):
        yield {**binding, **dict(zip(names, combo))}
