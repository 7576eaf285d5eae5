"""Read the richer effects of an outcome: conditional / universal effects (``when:``), nested
outcomes (PPDDL's nested ``probabilistic``) and per-outcome rewards.

``when:`` items are ``{forall: {x: type}, if: condition, add: [...], del: [...]}`` (both forall:
and if: optional). Nested ``outcomes:`` are flattened into the action's outcome list at load: the
probabilities multiply, the effects and rewards add up.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Callable

from ..errors import Collector
from ..yamlsource import Pos, YList, YMap, position_of
from .conditions_parse import Scope, read_variables, parse_atom_list, parse_condition
from .model import TRUE, CondEffect, Outcome, Prob
from .probability_parse import check_distribution
from .sections import check_keys, describe, want_number

WHEN_KEYS = ("forall", "if", "add", "del")


def read_when(spec: YMap, scope: Scope, c: Collector, label: str) -> tuple[CondEffect, ...]:
    """The ``when:`` list of an outcome (empty when absent); problems reported."""
    raw = spec.get("when")
    if raw is None:
        return ()
    if not isinstance(raw, YList):
        c.error(position_of(raw) or spec.where("when"), f"when: of {label} must be a list, found {describe(raw)}",
                "write when: as a block list:\n        - {if: [clear(b)], add: [ready(b)]}")
        return ()
    effects = []
    for i, item in enumerate(raw):
        what = f"when: item {i + 1} of {label}"
        if not isinstance(item, YMap):
            c.error(raw.where(i), f"{what} must be a mapping, found {describe(item)}",
                    "write {if: [cond(x)], add: [...], del: [...]} (optionally forall: {x: type})")
            continue
        check_keys(item, WHEN_KEYS, c, what)
        params: tuple[tuple[str, str], ...] = ()
        inner = scope
        if "forall" in item:
            variables = read_variables(item["forall"], item.where("forall"), scope, c, f"forall: of {what}")
            if variables is None:
                continue
            params = variables
            inner = replace(scope, params={**scope.params, **dict(variables)})
        cond = TRUE
        if item.get("if") is not None:
            cond = parse_condition(item["if"], inner, c, what=f"if: of {what}", pos=item.where("if"))
        add = parse_atom_list(item.get("add"), inner, c, f"add: of {what}", item.where("add"))
        delete = parse_atom_list(item.get("del"), inner, c, f"del: of {what}", item.where("del"))
        if "if" not in item and "forall" not in item:
            c.error(item.pos, f"{what} has neither if: nor forall:, so it is an ordinary effect",
                    "move its add:/del: to the outcome itself, or add the condition under if:")
            continue
        if cond is not None:
            effects.append(CondEffect(params, cond, tuple(add), tuple(delete)))
    return tuple(effects)


def read_reward(spec: YMap, c: Collector, label: str) -> float:
    """An outcome's ``reward:`` (0 when absent): added to the action's reward when the outcome happens."""
    if "reward" not in spec:
        return 0.0
    value = want_number(spec["reward"], spec.where("reward"), c, f"reward: of {label}", "5")
    return value if value is not None else 0.0


OutcomeReader = Callable[[int, Any, Pos | None], "list[Outcome] | None"]


def flatten_nested(outer: Outcome, spec: YMap, read_inner: OutcomeReader, c: Collector, label: str,
                   speed_levels, verbosity_levels) -> list[Outcome] | None:
    """``outer`` combined with each of its nested ``outcomes:`` (read by ``read_inner``).

    The inner probabilities are numbers (or one ``rest``) summing to 1; the outer one may be any
    probability but ``rest``. None when there are problems (reported).
    """
    raw = spec["outcomes"]
    pos = spec.where("outcomes")
    if not isinstance(raw, YList) or not raw:
        c.error(position_of(raw) or pos, f"the nested outcomes: of {label} must be a non-empty list, found {describe(raw)}",
                "write them as a block list:\n          - {p: 0.5, add: [a(x)]}\n          - {p: rest}")
        return None
    if outer.prob.mode == "rest":
        c.error(spec.where("p"), f"{label} has nested outcomes, so its p: cannot be rest",
                "give it a number (1 - the other outcomes' probabilities)")
        return None
    groups = [read_inner(i, item, raw.where(i - 1)) for i, item in enumerate(raw, start=1)]
    if any(g is None for g in groups):
        return None
    inner = [(o, raw.where(i)) for i, g in enumerate(groups) for o in g]
    for o, ipos in inner:
        if o.prob.mode not in ("const", "rest"):
            c.error(ipos, f"nested outcome '{o.name}' of {label} depends on the {o.prob.mode}",
                    "give nested outcomes numbers (or rest); the outer outcome may depend on the speed")
            return None
    if not check_distribution([(o.name, o.prob, ipos) for o, ipos in inner], speed_levels,
                              verbosity_levels, c, pos, f"the nested outcomes of {label}"):
        return None
    inner = [o for o, _ in inner]
    fixed = sum(o.prob.value for o in inner if o.prob.mode == "const")
    flat = []
    for o in inner:
        share = max(0.0, 1.0 - fixed) if o.prob.mode == "rest" else o.prob.value
        flat.append(Outcome(
            f"{outer.name}_{o.name}", _scaled(outer.prob, share),
            tuple(dict.fromkeys(outer.add + o.add)), tuple(dict.fromkeys(outer.delete + o.delete)),
            o.why or outer.why, o.person or outer.person, outer.reward + o.reward, outer.when + o.when))
    return flat


def _scaled(prob: Prob, factor: float) -> Prob:
    if prob.mode == "const":
        return Prob("const", prob.value * factor)
    return Prob(prob.mode, 0.0, tuple((k, v * factor) for k, v in prob.table))
