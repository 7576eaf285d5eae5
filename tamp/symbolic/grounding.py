"""Grounding a symbolic domain: typed instantiation with a relaxed reachability fixpoint.

Only ground actions and atoms reachable from the seed state under the delete-free
relaxation exist afterwards. Predicates that no action adds or deletes are static:
their atoms are folded into the conditions at grounding time and never appear in a
state's bitmask. A state is a Python ``int``: bit ``i`` set means ``atoms[i]`` holds.
Conditions (with or / not / eq) are compiled once into a DNF of ``(pos_mask, neg_mask)``
clauses, so an applicability test is a few integer operations.
"""

from __future__ import annotations

import functools
import itertools
import logging
from dataclasses import dataclass
from typing import Iterable, Mapping

import numpy as np

from .conditions import ObjectsOf, extend
from .model import Action, And, Atom, Condition, Eq, Exists, Forall, Lit, Not, Or, Prob, SymbolicDomain

log = logging.getLogger(__name__)

# A lifted DNF clause before indexing: (positive atoms, negative atoms).
_Clause = tuple[frozenset[Atom], frozenset[Atom]]
_TRUE: list[_Clause] = [(frozenset(), frozenset())]


@dataclass(frozen=True)
class GroundOutcome:
    name: str
    prob: Prob
    add: int
    delete: int
    why: str = ""
    reward: float = 0.0
    # conditional effects (DNF of the condition, add mask, delete mask), read in the state before the step
    when: tuple[tuple[tuple[tuple[int, int], ...], int, int], ...] = ()

    def apply(self, state: int) -> int:
        """The successor of ``state``: all deletes, then all adds (unconditional and triggered)."""
        add, delete = self.add, self.delete
        for dnf, cadd, cdel in self.when:
            if any((state & pos) == pos and not state & neg for pos, neg in dnf):
                add |= cadd
                delete |= cdel
        return (state & ~delete) | add

    @property
    def may_add(self) -> int:
        """Every atom this outcome can add (conditional adds included): for relaxations."""
        mask = self.add
        for _, cadd, _ in self.when:
            mask |= cadd
        return mask

    @property
    def changes_nothing(self) -> bool:
        return not (self.add or self.delete or self.when)


@dataclass(frozen=True)
class GroundAction:
    """One reachable instantiation of a lifted action; ``index`` is its place in the fixed order."""

    index: int
    action: Action
    args: tuple[str, ...]
    pre: tuple[tuple[int, int], ...]  # DNF: applicable when some (pos, neg) clause holds
    outcomes: tuple[GroundOutcome, ...]

    @property
    def name(self) -> str:
        return self.action.name

    @property
    def is_motion(self) -> bool:
        return self.action.is_motion

    def applicable(self, state: int) -> bool:
        return any((state & pos) == pos and not state & neg for pos, neg in self.pre)

    def binding(self) -> dict[str, str]:
        return {p: a for (p, _), a in zip(self.action.params, self.args)}

    def label(self) -> str:
        return f"{self.action.name}({', '.join(self.args)})"


def _and(a: list[_Clause], b: list[_Clause]) -> list[_Clause]:
    out: list[_Clause] = []
    for pa, na in a:
        for pb, nb in b:
            pos, neg = pa | pb, na | nb
            if not pos & neg and (pos, neg) not in out:
                out.append((pos, neg))
    return out


def compile_dnf(cond: Condition, binding: Mapping[str, str], static_preds: frozenset[str],
                static_true: frozenset[Atom], positive: bool = True, objects_of: ObjectsOf | None = None) -> list[_Clause]:
    """The ground DNF of ``cond`` (negated when not ``positive``) with static atoms and equalities folded.

    ``forall`` / ``exists`` expand over ``objects_of`` (the domain's objects by type).
    """
    if isinstance(cond, Lit):
        atom = cond.atom.ground(binding)
        want = cond.positive == positive
        if atom.predicate in static_preds:
            return _TRUE if (atom in static_true) == want else []
        return [(frozenset([atom]), frozenset())] if want else [(frozenset(), frozenset([atom]))]
    if isinstance(cond, Eq):
        same = binding.get(cond.left, cond.left) == binding.get(cond.right, cond.right)
        return _TRUE if (same == cond.positive) == positive else []
    if isinstance(cond, Not):
        return compile_dnf(cond.part, binding, static_preds, static_true, not positive, objects_of)
    if isinstance(cond, (Forall, Exists)):
        if objects_of is None:
            raise ValueError("compiling forall/exists needs objects_of")
        expanded = [_Bound(cond.part, b) for b in extend(binding, cond.params, objects_of)]
        cond = And(tuple(expanded)) if isinstance(cond, Forall) else Or(tuple(expanded))
    if isinstance(cond, _Bound):
        return compile_dnf(cond.part, cond.binding, static_preds, static_true, positive, objects_of)
    if isinstance(cond, (And, Or)):
        conj = isinstance(cond, And) == positive  # De Morgan: a negated Or is a conjunction
        parts = [compile_dnf(p, binding, static_preds, static_true, positive, objects_of) for p in cond.parts]
        if conj:
            result = _TRUE
            for part in parts:
                result = _and(result, part)
                if not result:
                    break
            return result
        result = []
        for part in parts:
            for clause in part:
                if clause not in result:
                    result.append(clause)
        return result
    raise TypeError(f"unknown condition {cond!r}")


@dataclass(frozen=True)
class _Bound:
    """One instance of a quantifier's body: the body with the variables' binding."""

    part: Condition
    binding: Mapping[str, str]


def static_predicates(domain: SymbolicDomain) -> frozenset[str]:
    """Predicates no outcome of any action adds or deletes."""
    changed = {a.predicate for act in domain.actions for o in act.outcomes
               for a in (*o.add, *o.delete, *(x for w in o.when for x in (*w.add, *w.delete)))}
    return frozenset(name for name, _ in domain.predicates if name not in changed)


def _may_happen(prob: Prob) -> bool:
    if prob.mode == "rest":
        return True
    if prob.mode == "const":
        return prob.value > 0.0
    return any(v > 0.0 for _, v in prob.table)


class Grounding:
    """Reachable ground atoms and actions of a domain, and the bitmask state encoding."""

    def __init__(self, domain: SymbolicDomain, atoms: tuple[Atom, ...], static: frozenset[Atom],
                 static_preds: frozenset[str], actions: tuple[GroundAction, ...], goal: tuple[tuple[int, int], ...]):
        self.domain = domain
        self.atoms = atoms
        self.index = {a: i for i, a in enumerate(atoms)}
        self.static = static
        self.static_preds = static_preds
        self.actions = actions
        self.goal = goal
        self._by_label = {(g.name, g.args): g for g in actions}
        self._index_triggers()

    def _index_triggers(self) -> None:
        """File each clause of each action under one of its positive atoms, so an applicability scan
        only looks at actions one of whose trigger atoms holds. The trigger is an atom false in the
        initial state where the clause has one (states a search visits resemble it: spare-in(l) holds in
        most triangle-tireworld states, vehicle-at(l) in few), else its rarest atom among the clauses."""
        freq = [0] * len(self.atoms)
        for g in self.actions:
            for pos, _ in g.pre:
                for i in bits(pos):
                    freq[i] += 1
        init = 0
        for atom in self.domain.init:
            i = self.index.get(atom)
            if i is not None:
                init |= 1 << i
        self._always: list[int] = []
        self._trigger: list[list[int]] = [[] for _ in self.atoms]
        self._trigger_mask = 0
        for g in self.actions:
            for pos, _ in g.pre:
                indices = bits(pos)
                if not indices:
                    self._always.append(g.index)
                    continue
                i = min(indices, key=lambda b: (init >> b & 1, freq[b], b))
                bucket = self._trigger[i]
                self._trigger_mask |= 1 << i
                if not bucket or bucket[-1] != g.index:
                    bucket.append(g.index)

    # -- state encoding
    def try_mask(self, state: Iterable[Atom]) -> int | None:
        """The bitmask of ``state``, or None when it has a fluent atom this grounding does not know
        or its static atoms differ from the grounding's."""
        mask = 0
        statics = set()
        index = self.index
        for atom in state:
            i = index.get(atom)
            if i is not None:
                mask |= 1 << i
            elif atom.predicate in self.static_preds:
                statics.add(atom)
            else:
                return None
        return mask if statics == self.static else None

    def mask(self, state: Iterable[Atom]) -> int:
        m = self.try_mask(state)
        if m is None:
            raise KeyError("state has atoms outside this grounding")
        return m

    def atoms_of(self, mask: int) -> frozenset[Atom]:
        """The full state (fluent atoms of ``mask`` plus the static atoms)."""
        out = set(self.static)
        atoms = self.atoms
        while mask:
            low = mask & -mask
            out.add(atoms[low.bit_length() - 1])
            mask ^= low
        return frozenset(out)

    # -- queries
    def holds(self, dnf: tuple[tuple[int, int], ...], state: int) -> bool:
        return any((state & pos) == pos and not state & neg for pos, neg in dnf)

    def is_goal(self, state: int) -> bool:
        return self.holds(self.goal, state)

    def applicable(self, state: int) -> list[GroundAction]:
        """Applicable ground actions in the fixed (file, binding) order."""
        cands = set(self._always)
        trig = self._trigger
        for i in bits(state & self._trigger_mask):
            cands.update(trig[i])
        acts = self.actions
        return [acts[k] for k in sorted(cands) if acts[k].applicable(state)]

    def find(self, action: str, args: tuple[str, ...]) -> GroundAction | None:
        return self._by_label.get((action, tuple(args)))


def bits(mask: int) -> list[int]:
    """The indices of the set bits of ``mask``, ascending."""
    if mask.bit_count() > 16:  # peeling bits off a big int costs O(size) each: unpack it in one go
        raw = np.frombuffer(mask.to_bytes((mask.bit_length() + 7) // 8, "little"), dtype=np.uint8)
        return np.flatnonzero(np.unpackbits(raw, bitorder="little")).tolist()
    out = []
    while mask:
        low = mask & -mask
        out.append(low.bit_length() - 1)
        mask ^= low
    return out


def _static_conjuncts(cond: Condition, static_preds: frozenset[str]) -> list[Atom]:
    """The positive static atoms of the top-level conjunction of ``cond`` (each must hold)."""
    if isinstance(cond, And):
        return [a for part in cond.parts for a in _static_conjuncts(part, static_preds)]
    if isinstance(cond, Lit) and cond.positive and cond.atom.predicate in static_preds:
        return [cond.atom]
    return []


def joined_bindings(act: Action, domain: SymbolicDomain, static_preds: frozenset[str] = frozenset(),
              static: frozenset[Atom] = frozenset()) -> Iterable[dict[str, str]]:
    """Typed bindings of ``act``'s parameters, in the order of ``itertools.product`` over the typed pools,
    pruned by a join with the static atoms: a static literal the precondition requires (``road(from, to)``)
    limits each of its parameters to the values static atoms give it once the earlier ones are bound, so
    grounding does not enumerate the n**2 pairs of which few are roads."""
    names, pools, joins = _joins(act, domain, static_preds, static)
    if not any(joins):
        for combo in itertools.product(*pools):
            yield dict(zip(names, combo))
        return
    rank = [{o: k for k, o in enumerate(pool)} for pool in pools]

    def extend_from(i: int, binding: dict[str, str]):
        if i == len(names):
            yield dict(binding)
            return
        pool = pools[i]
        if joins[i]:
            allowed = None
            for earlier, index in joins[i]:
                vals = index.get(tuple(binding[e] for e in earlier), set())
                allowed = vals if allowed is None else allowed & vals
            pool = sorted((o for o in allowed if o in rank[i]), key=rank[i].__getitem__)
        for o in pool:
            binding[names[i]] = o
            yield from extend_from(i + 1, binding)
        binding.pop(names[i], None)

    yield from extend_from(0, {})


def joined_binding_sizes(act: Action, domain: SymbolicDomain, static_preds: frozenset[str],
                         static: frozenset[Atom]) -> list[int]:
    """Per parameter, at most how many values it takes once the earlier ones are bound (the static join's
    largest fan-out, else its typed pool): their product bounds :func:`joined_bindings` cheaply."""
    _, pools, joins = _joins(act, domain, static_preds, static)
    return [min([len(pool)] + [max(map(len, index.values()), default=0) for _, index in join])
            for pool, join in zip(pools, joins)]


def _joins(act: Action, domain: SymbolicDomain, static_preds: frozenset[str], static: frozenset[Atom]):
    """(parameter names, typed pools, per parameter the static literals that hold it, each with an index
    from the values of the literal's earlier parameters to the values this parameter may take)."""
    names = [p for p, _ in act.params]
    pools = [domain.objects_of(t) for _, t in act.params]
    place = {n: i for i, n in enumerate(names)}
    joins: list[list[tuple[tuple[str, ...], dict[tuple[str, ...], set[str]]]]] = [[] for _ in names]
    needed = _static_conjuncts(act.pre, static_preds)
    if not needed:
        return names, pools, joins
    by_pred = _by_predicate(static)
    # per parameter and static literal holding it: (the literal's earlier parameters, index from their
    # values to the values this parameter may take): a generic join, one variable at a time
    for atom in needed:
        params = sorted({t for t in atom.terms if t in place}, key=place.__getitem__)
        matches = []
        for terms in by_pred.get(atom.predicate, ()):
            seen: dict[str, str] = {}
            if len(terms) == len(atom.terms) and all(
                    (seen.setdefault(t, v) == v) if t in place else t == v for t, v in zip(atom.terms, terms)):
                matches.append(seen)
        for k, t in enumerate(params):
            earlier = tuple(params[:k])
            index: dict[tuple[str, ...], set[str]] = {}
            for seen in matches:
                index.setdefault(tuple(seen[e] for e in earlier), set()).add(seen[t])
            joins[place[t]].append((earlier, index))
    return names, pools, joins


@functools.lru_cache(maxsize=8)
def _by_predicate(static: frozenset[Atom]) -> dict[str, list[tuple[str, ...]]]:
    """The static atoms' terms by predicate (one grounding asks once per action)."""
    out: dict[str, list[tuple[str, ...]]] = {}
    for a in static:
        out.setdefault(a.predicate, []).append(a.terms)
    return out


def _ground_when(outcome, binding: Mapping[str, str], static_preds: frozenset[str], static: frozenset[Atom],
                 objects_of: ObjectsOf) -> list[tuple[list[_Clause], frozenset[Atom], frozenset[Atom]]]:
    """The conditional effects of one outcome under ``binding``, one per binding of their variables;
    effects whose condition is statically false are dropped."""
    out = []
    for effect in outcome.when:
        for b in extend(binding, effect.params, objects_of):
            dnf = compile_dnf(effect.cond, b, static_preds, static, objects_of=objects_of)
            if dnf:
                out.append((dnf, frozenset(a.ground(b) for a in effect.add), frozenset(a.ground(b) for a in effect.delete)))
    return out


def ground(domain: SymbolicDomain, seed: frozenset[Atom] | None = None) -> Grounding:
    """Ground ``domain`` reachably from ``seed`` (default ``domain.init``).

    The seed's static atoms fix the static predicates; its fluent atoms start the
    delete-free fixpoint, so every atom reachable from the seed is indexed.
    """
    seed = domain.init if seed is None else frozenset(seed)
    static_preds = static_predicates(domain)
    static = frozenset(a for a in seed if a.predicate in static_preds)
    # Candidate ground actions: typed bindings whose precondition survives static folding.
    objects_of = domain.objects_of
    cands = []
    for act in domain.actions:
        for binding in joined_bindings(act, domain, static_preds, static):
            pre = compile_dnf(act.pre, binding, static_preds, static, objects_of=objects_of)
            if pre:
                cands.append((act, binding, pre))
    reached = {a for a in seed if a.predicate not in static_preds}
    # conditional effects ground per candidate: (condition DNF, atoms added, atoms deleted)
    conditional = [{id(o): _ground_when(o, binding, static_preds, static, objects_of) for o in act.outcomes}
                   for act, binding, _ in cands]
    enabled = [False] * len(cands)
    changed = True
    while changed:  # delete-free fixpoint: negative literals are ignored (an over-approximation)
        changed = False
        for k, (act, binding, pre) in enumerate(cands):
            if enabled[k] or not any(pos <= reached for pos, _ in pre):
                continue
            enabled[k] = changed = True
            for o in act.outcomes:
                if _may_happen(o.prob):
                    reached.update(a.ground(binding) for a in o.add)
                    for _, add, _ in conditional[k][id(o)]:
                        reached.update(add)
    goal_dnf = compile_dnf(domain.goal, {}, static_preds, static, objects_of=objects_of)
    atoms = tuple(sorted(reached))
    index = {a: i for i, a in enumerate(atoms)}

    def masks(dnf: list[_Clause]) -> tuple[tuple[int, int], ...]:
        out = []
        for pos, neg in dnf:
            if not pos <= reached:
                continue  # needs an unreachable atom: never holds
            pm = sum(1 << index[a] for a in pos)
            nm = sum(1 << index[a] for a in neg if a in index)  # unreachable atoms are always false
            if (pm, nm) not in out:
                out.append((pm, nm))
        # drop clauses implied by a weaker one (e.g. anything next to an always-true clause)
        kept = [c for c in out if not any(o != c and (o[0] & c[0]) == o[0] and (o[1] & c[1]) == o[1] for o in out)]
        return tuple(kept)

    ground_actions = []
    for k, (act, binding, pre) in enumerate(cands):
        if not enabled[k]:
            continue
        outs = []
        for o in act.outcomes:
            # atoms only an impossible (always zero-probability) outcome adds were never reached
            add = sum(1 << index[ga] for ga in (a.ground(binding) for a in o.add) if ga in index)
            dele = 0
            for a in o.delete:
                ga = a.ground(binding)
                if ga in index:
                    dele |= 1 << index[ga]
            when = []
            for dnf, cadd, cdel in conditional[k][id(o)]:
                clauses = masks(dnf)
                cadd_mask = sum(1 << index[a] for a in cadd if a in index)
                cdel_mask = sum(1 << index[a] for a in cdel if a in index)
                if clauses == ((0, 0),):  # always triggers (e.g. an unconditional forall)
                    add, dele = add | cadd_mask, dele | cdel_mask
                elif clauses and (cadd_mask or cdel_mask):
                    when.append((clauses, cadd_mask, cdel_mask))
            dele &= ~add  # PDDL semantics: delete first, then add
            outs.append(GroundOutcome(o.name, o.prob, add, dele, o.why, o.reward, tuple(when)))
        args = tuple(binding[p] for p, _ in act.params)
        ground_actions.append(GroundAction(len(ground_actions), act, args, masks(pre), tuple(outs)))
    log.debug("grounded %s: %d atoms, %d actions (of %d candidates)", domain.name, len(atoms),
              len(ground_actions), len(cands))
    return Grounding(domain, atoms, static, static_preds, tuple(ground_actions), masks(goal_dnf))
