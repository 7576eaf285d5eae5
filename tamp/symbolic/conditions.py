"""Evaluating conditions on explicit states (sets of ground atoms)."""

from __future__ import annotations

from typing import Mapping

from .model import And, Atom, Condition, Eq, Lit, Not, Or


def holds(condition: Condition, state: frozenset[Atom], binding: Mapping[str, str] | None = None) -> bool:
    """Whether ``condition`` is true in ``state``, with parameters replaced through ``binding``."""
    binding = binding or {}
    if isinstance(condition, Lit):
        atom = Atom(condition.atom.predicate, tuple(binding.get(t, t) for t in condition.atom.terms))
        return (atom in state) == condition.positive
    if isinstance(condition, Eq):
        same = binding.get(condition.left, condition.left) == binding.get(condition.right, condition.right)
        return same == condition.positive
    if isinstance(condition, And):
        return all(holds(part, state, binding) for part in condition.parts)
    if isinstance(condition, Or):
        return any(holds(part, state, binding) for part in condition.parts)
    if isinstance(condition, Not):
        return not holds(condition.part, state, binding)
    raise TypeError(f"not a condition: {condition!r}")
