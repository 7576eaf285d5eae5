"""Relaxed reachability: which ground atoms can ever become true (deletes ignored).

Used to warn when a goal atom can never hold. Negative literals and equalities
are treated optimistically, so a warning means the goal is surely unreachable.
"""

from __future__ import annotations

import itertools
from typing import Iterator

from .conditions import extend
from .model import And, Atom, Condition, Eq, Lit, Not, Or, SymbolicDomain

MAX_BINDINGS = 200_000  # per action; above this the check is skipped rather than slow


def _bindings(domain: SymbolicDomain, params: tuple[tuple[str, str], ...]) -> Iterator[dict[str, str]] | None:
    pools = [domain.objects_of(t) for _, t in params]
    total = 1
    for pool in pools:
        total *= len(pool)
    if total > MAX_BINDINGS:
        return None
    names = [p for p, _ in params]
    return (dict(zip(names, combo)) for combo in itertools.product(*pools))


def _maybe(cond: Condition, binding: dict[str, str], reached: set[Atom]) -> bool:
    """Could ``cond`` hold in some state built from ``reached`` atoms (optimistic)?"""
    if isinstance(cond, Lit):
        return (not cond.positive) or cond.atom.ground(binding) in reached
    if isinstance(cond, Eq):
        equal = binding.get(cond.left, cond.left) == binding.get(cond.right, cond.right)
        return equal == cond.positive
    if isinstance(cond, And):
        return all(_maybe(p, binding, reached) for p in cond.parts)
    if isinstance(cond, Or):
        return any(_maybe(p, binding, reached) for p in cond.parts)
    if isinstance(cond, Not):
        return True
    return True


def reachable_atoms(domain: SymbolicDomain) -> set[Atom] | None:
    """The relaxed fixpoint from ``init``; None when an action has too many bindings to check."""
    reached = set(domain.init)
    grounded = []
    for act in domain.actions:
        bindings = _bindings(domain, act.params)
        if bindings is None:
            return None
        grounded.append((act, list(bindings)))
    changed = True
    while changed:
        changed = False
        for act, bindings in grounded:
            for b in bindings:
                if not _maybe(act.pre, b, reached):
                    continue
                for out in act.outcomes:
                    for atom, ab in _adds(domain, out, b):  # conditional adds too: optimistic
                        g = atom.ground(ab)
                        if g not in reached:
                            reached.add(g)
                            changed = True
    return reached


def _adds(domain: SymbolicDomain, out, binding: dict[str, str]) -> Iterator[tuple[Atom, dict[str, str]]]:
    for atom in out.add:
        yield atom, binding
    for effect in out.when:
        for b in extend(binding, effect.params, domain.objects_of):
            for atom in effect.add:
                yield atom, b


def unreachable_goal_atoms(domain: SymbolicDomain) -> list[Atom] | None:
    """Positive goal atoms that no sequence of actions can make true (None: check skipped)."""
    reached = reachable_atoms(domain)
    if reached is None:
        return None
    missing: list[Atom] = []

    def visit(cond: Condition, required: bool) -> None:
        # only atoms that every way of satisfying the goal needs (under And, outside Or/Not)
        if isinstance(cond, Lit) and cond.positive and required and cond.atom not in reached:
            missing.append(cond.atom)
        elif isinstance(cond, And):
            for p in cond.parts:
                visit(p, required)
        elif isinstance(cond, Or) and required and not _maybe(cond, {}, reached):
            for p in cond.parts:
                visit(p, True)

    visit(domain.goal, True)
    return missing


def never_applicable(domain: SymbolicDomain) -> list[str]:
    """Names of actions that no reachable state lets run, even ignoring deletes (empty: check skipped)."""
    reached = reachable_atoms(domain)
    if reached is None:
        return []
    dead = []
    for act in domain.actions:
        bindings = _bindings(domain, act.params)
        if bindings is None or not any(_maybe(act.pre, b, reached) for b in bindings):
            dead.append(act.name)
    return dead
