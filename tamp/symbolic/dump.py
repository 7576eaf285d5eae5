"""Write a loaded symbolic domain (or user model) back as plain data in the YAML format.

``load_symbolic(load_text(yaml.safe_dump(dump_symbolic(d)), d.source), d.source)``
gives a domain equal to ``d``.
"""

from __future__ import annotations

import os
from typing import Any

from .conditions_parse import format_condition, format_effect, format_top
from .model import Action, Outcome, SymbolicDomain, UserModel
from .probability_parse import format_prob
from .sections import thaw


def _outcome(out: Outcome) -> dict[str, Any]:
    data: dict[str, Any] = {"name": out.name, "p": format_prob(out.prob)}
    if out.add:
        data["add"] = [str(a) for a in out.add]
    if out.delete:
        data["del"] = [str(a) for a in out.delete]
    if out.why:
        data["why"] = out.why
    if out.person:
        data["person"] = out.person
    if out.reward:
        data["reward"] = out.reward
    if out.when:
        data["when"] = [format_effect(w) for w in out.when]
    return data


def _action(act: Action) -> dict[str, Any]:
    data: dict[str, Any] = {}
    if act.params:
        data["params"] = dict(act.params)
    if act.primitive is not None:
        data["primitive"] = {"name": act.primitive.name, "frames": dict(act.primitive.frames)}
    if act.speech is not None:
        data["speech"] = act.speech
    if act.inform is not None:
        data["inform"] = act.inform
    if act.plain:
        data["plain"] = True
    data["pre"] = format_top(act.pre)
    data["outcomes"] = [_outcome(o) for o in act.outcomes]
    data["reward"] = act.reward
    return data


def dump_symbolic(domain: SymbolicDomain) -> dict[str, Any]:
    """Plain data (dicts, lists, str, float) that loads back into an equal domain."""
    objects: dict[str, list[str]] = {}
    for obj, typ in domain.objects:
        objects.setdefault(typ, []).append(obj)
    data: dict[str, Any] = {"domain": domain.name, "kind": "symbolic"}
    if domain.description:
        data["description"] = domain.description
    if domain.scene is not None:
        data["scene"] = os.path.relpath(domain.scene, domain.source.parent)
    parents = dict(domain.type_parents)
    data["types"] = [{t: parents[t]} if t in parents else t for t in domain.types]
    data["objects"] = objects
    data["predicates"] = {name: list(args) for name, args in domain.predicates}
    data["preferences"] = {
        "speed": {"levels": list(domain.speed.levels), "penalty": domain.speed.penalty,
                  "duration_factors": dict(domain.speed.duration_factors)},
        "verbosity": {"levels": list(domain.verbosity.levels), "penalty": domain.verbosity.penalty,
                      "informs": domain.verbosity.informs},
    }
    if domain.primitives:
        data["primitives"] = {name: thaw(spec) for name, spec in domain.primitives}
    data["actions"] = {act.name: _action(act) for act in domain.actions}
    if domain.sensing:
        data["sensing"] = dict(domain.sensing)
    data["init"] = sorted(str(a) for a in domain.init)
    data["goal"] = format_top(domain.goal)
    if domain.invariants:
        data["invariants"] = [format_condition(inv) for inv in domain.invariants]
    data["limits"] = {"max_steps": domain.max_steps, "max_replans": domain.max_replans,
                      "dead_end_penalty": domain.dead_end_penalty, "plan_seconds": domain.plan_seconds,
                      "plan_states": domain.plan_states}
    return data


def dump_user(user: UserModel) -> dict[str, Any]:
    """Plain data in the user-file format."""
    data: dict[str, Any] = {"name": user.name}
    if user.description:
        data["description"] = user.description
    data.update(speed=user.speed, verbosity=user.verbosity, adapt=user.adapt)
    if user.responses:
        data["responses"] = {act: {out: format_prob(p) for out, p in table} for act, table in user.responses}
    return data
