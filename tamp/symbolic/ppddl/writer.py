"""Write a tamp symbolic domain as a PPDDL domain and problem (for mdpsim, mdp-lib and other planners).

Plain and speech actions become PPDDL actions; a motion becomes one action per speed and
verbosity level (``name__speed__verbosity``) with that choice's probabilities and eq. (1)
reward for the given user (its expected reward over user types when the user is a mixture),
so the exported MDP is the one tamp plans. Rewards are written as
``(decrease (reward) cost)`` under ``(:metric maximize (reward))``.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Iterable

from ..rewards import step_reward
from ..model import (And, Action, CondEffect, Condition, Eq, Exists, Forall, Lit, Not, Or, Outcome, SymbolicDomain,
                     UserModel)

REQUIREMENTS = ":typing :equality :negative-preconditions :disjunctive-preconditions :universal-preconditions " \
               ":existential-preconditions :conditional-effects :probabilistic-effects :rewards"


def _num(x: float) -> str:
    return repr(float(x)) if not float(x).is_integer() else str(int(x))


def _term(t: str, variables: set[str]) -> str:
    return f"?{t}" if t in variables else t


def _atom(atom, variables: set[str]) -> str:
    return f"({' '.join([atom.predicate] + [_term(t, variables) for t in atom.terms])})"


def _typed(pairs: Iterable[tuple[str, str]], prefix: str = "") -> str:
    return " ".join(f"{prefix}{n} - {t}" for n, t in pairs)


def condition(cond: Condition, variables: set[str]) -> str:
    """A tamp condition as a PDDL goal description."""
    if isinstance(cond, Lit):
        text = _atom(cond.atom, variables)
        return text if cond.positive else f"(not {text})"
    if isinstance(cond, Eq):
        text = f"(= {_term(cond.left, variables)} {_term(cond.right, variables)})"
        return text if cond.positive else f"(not {text})"
    if isinstance(cond, And):
        return f"(and {' '.join(condition(p, variables) for p in cond.parts)})"
    if isinstance(cond, Or):
        return f"(or {' '.join(condition(p, variables) for p in cond.parts)})"
    if isinstance(cond, Not):
        return f"(not {condition(cond.part, variables)})"
    if isinstance(cond, (Forall, Exists)):
        inner = variables | {v for v, _ in cond.params}
        key = "forall" if isinstance(cond, Forall) else "exists"
        return f"({key} ({_typed(cond.params, '?')}) {condition(cond.part, inner)})"
    raise TypeError(f"not a condition: {cond!r}")


def _cond_effect(effect: CondEffect, variables: set[str]) -> str:
    inner = variables | {v for v, _ in effect.params}
    body = " ".join([_atom(a, inner) for a in effect.add] + [f"(not {_atom(a, inner)})" for a in effect.delete])
    text = f"(and {body})"
    if effect.cond != And(()):
        text = f"(when {condition(effect.cond, inner)} {text})"
    if effect.params:
        text = f"(forall ({_typed(effect.params, '?')}) {text})"
    return text


def _branch(out: Outcome, variables: set[str]) -> list[str]:
    parts = [_atom(a, variables) for a in out.add] + [f"(not {_atom(a, variables)})" for a in out.delete]
    parts += [_cond_effect(w, variables) for w in out.when]
    if out.reward:
        parts.append(f"(increase (reward) {_num(out.reward)})")
    return parts


def _effect(action: Action, probs: list[float], reward: float, variables: set[str]) -> str:
    """The action's cost at the top, then its outcomes (the implicit remainder left out)."""
    parts = [f"(decrease (reward) {_num(-reward)})"] if reward else []
    if len(action.outcomes) == 1 and probs[0] == 1:
        parts = _branch(action.outcomes[0], variables) + parts
    else:
        branches = []
        for out, p in zip(action.outcomes, probs):
            body = _branch(out, variables)
            if p <= 0 or (out.prob.mode == "rest" and not body):
                continue
            branches.append(f"{_num(p)} (and {' '.join(body)})")
        parts = [f"(probabilistic {' '.join(branches)})"] + parts
    return f"(and {' '.join(parts)})"


def _probabilities(domain: SymbolicDomain, action: Action, speed: str | None, verbosity: str | None,
                   user: UserModel) -> list[float]:
    fixed = [None if o.prob.mode == "rest" else o.prob.resolve(speed, verbosity, user, domain.speed.levels)
             for o in action.outcomes]
    left = float(1 - sum(Fraction(repr(p)) for p in fixed if p is not None))
    return [max(0.0, left) if p is None else p for p in fixed]


def _variants(domain: SymbolicDomain, action: Action) -> list[tuple[str, str | None, str | None]]:
    if not action.is_motion:
        return [(action.name, None, None)]
    return [(f"{action.name}__{s}__{v}", s, v) for s in domain.speed.levels for v in domain.verbosity.levels]


def write_domain(domain: SymbolicDomain, user: UserModel) -> str:
    parents = dict(domain.type_parents)
    used_in_actions = _constants(domain)
    lines = [f"(define (domain {domain.name})", f"  (:requirements {REQUIREMENTS})"]
    lines.append("  (:types " + " ".join(f"{t} - {parents.get(t, 'object')}" for t in domain.types if t != "object") + ")")
    if used_in_actions:
        lines.append(f"  (:constants {_typed((o, t) for o, t in domain.objects if o in used_in_actions)})")
    preds = " ".join(f"({' '.join([name] + [f'?x{i} - {t}' for i, t in enumerate(args)])})" for name, args in domain.predicates)
    lines.append(f"  (:predicates {preds})")
    for action in domain.actions:
        variables = {p for p, _ in action.params}
        for name, speed, verbosity in _variants(domain, action):
            reward = step_reward(domain, user, action, speed, verbosity)
            probs = _probabilities(domain, action, speed, verbosity, user)
            lines.append(f"  (:action {name}")
            lines.append(f"    :parameters ({_typed(action.params, '?')})")
            lines.append(f"    :precondition {condition(action.pre, variables)}")
            lines.append(f"    :effect {_effect(action, probs, reward, variables)})")
    lines.append(")")
    return "\n".join(lines) + "\n"


def write_problem(domain: SymbolicDomain) -> str:
    constants = _constants(domain)
    objects = [(o, t) for o, t in domain.objects if o not in constants]
    init = " ".join(_atom(a, set()) for a in sorted(domain.init))
    return "\n".join([
        f"(define (problem {domain.name}-problem)",
        f"  (:domain {domain.name})",
        f"  (:objects {_typed(objects)})",
        f"  (:init {init})",
        f"  (:goal {condition(domain.goal, set())})",
        *([f"  (:goal-reward {_num(domain.goal_reward)})"] if domain.goal_reward else []),
        *([f"  (:horizon {domain.horizon})"] if domain.horizon is not None else []),
        "  (:metric maximize (reward)))",
    ]) + "\n"


def _constants(domain: SymbolicDomain) -> set[str]:
    """Objects that action schemas name directly (PPDDL's :constants)."""
    objects = {o for o, _ in domain.objects}
    named: set[str] = set()
    for action in domain.actions:
        named |= _terms(action.pre)
        for out in action.outcomes:
            for atom in (*out.add, *out.delete, *(a for w in out.when for a in (*w.add, *w.delete))):
                named |= set(atom.terms)
            for w in out.when:
                named |= _terms(w.cond)
    return named & objects


def _terms(cond: Condition) -> set[str]:
    if isinstance(cond, Lit):
        return set(cond.atom.terms)
    if isinstance(cond, Eq):
        return {cond.left, cond.right}
    if isinstance(cond, (And, Or)):
        return set().union(*(_terms(p) for p in cond.parts)) if cond.parts else set()
    return _terms(cond.part)
