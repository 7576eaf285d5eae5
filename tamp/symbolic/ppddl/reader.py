"""Translate a PPDDL domain and problem (the IPPC 2006/2008 subset) into tamp's YAML domain format.

Supported: :typing (type hierarchies), :constants, :equality, :negative-, :disjunctive-,
:universal- and :existential-preconditions (and imply), :probabilistic-effects (nested),
:conditional-effects, universal effects (forall over deterministic effects), and :rewards
((increase|decrease (reward) n) and the problem's :goal-reward / :metric). Probabilistic
effects are flattened into the action's outcome list (probabilities multiply, exactly, as
fractions); a when around a probabilistic effect becomes the conditional effect of each branch.
Anything else stops with the file, line and column and what to do.

Rewards: tamp's planner minimises cost to the goal, so every action costs its PPDDL reward
decrease, and 1 when the PPDDL action has no reward effect (the IPPC problems are scored
by goal probability first). The problem's :goal-reward becomes ``goal_reward:`` and
:horizon becomes ``horizon:``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from ...errors import InputError
from .sexpr import Node, SList, Sym, parse_file

REQUIREMENTS = {":strips", ":typing", ":equality", ":probabilistic-effects", ":conditional-effects",
                ":negative-preconditions", ":disjunctive-preconditions", ":universal-preconditions",
                ":existential-preconditions", ":quantified-preconditions", ":adl", ":rewards",
                ":mdp"}  # IPPC 2008's name for probabilistic effects with rewards
DEFAULT_COST = -1.0


@dataclass
class _Effect:
    """One branch of a flattened effect: atoms added and deleted, conditional effects, reward."""

    add: list[str] = field(default_factory=list)
    delete: list[str] = field(default_factory=list)
    when: list[dict] = field(default_factory=list)
    reward: Fraction = Fraction(0)

    def merged(self, other: "_Effect") -> "_Effect":
        return _Effect(list(dict.fromkeys(self.add + other.add)), list(dict.fromkeys(self.delete + other.delete)),
                       self.when + other.when, self.reward + other.reward)



class _Reader:
    def __init__(self, path: Path):
        self.path = path
        self.names: dict[str, str] = {}  # variable (?x) -> tamp name, per action
        self.objects: set[str] = set()

    def fail(self, node: Node, message: str, fix: str) -> InputError:
        return InputError.at(self.path, node.line, node.col, message, fix)

    # -- top level
    def define(self, kind: str) -> SList:
        forms = parse_file(self.path)
        for form in forms:
            if isinstance(form, SList) and form.head() == "define" and len(form.items) > 1 \
                    and isinstance(form.items[1], SList) and form.items[1].head() == kind:
                return form
        raise InputError.at(self.path, 1, 1, f"no (define ({kind} ...)) in this file",
                            f"give the {kind} file as the {'first' if kind == 'domain' else 'second'} argument")

    def sym(self, node: Node, what: str) -> str:
        if not isinstance(node, Sym):
            raise self.fail(node, f"expected {what}, found a list", f"write {what} as a plain name")
        return node.text

    def typed_list(self, items: tuple[Node, ...], what: str) -> list[tuple[str, str]]:
        """``a b - t c`` -> [(a, t), (b, t), (c, object)]."""
        out: list[tuple[str, str]] = []
        pending: list[str] = []
        i = 0
        while i < len(items):
            node = items[i]
            name = self.sym(node, f"a name in {what}")
            if name == "-":
                if i + 1 >= len(items):
                    raise self.fail(node, f"'-' at the end of {what} has no type after it", "write '- type' after the names")
                typ = items[i + 1]
                if isinstance(typ, SList):
                    raise self.fail(typ, f"{what} uses a type expression {'(either ...)' if typ.head() == 'either' else ''}, "
                                         "which tamp does not support", "give each name a single type")
                out.extend((n, typ.text) for n in pending)
                pending = []
                i += 2
                continue
            pending.append(name)
            i += 1
        return out + [(n, "object") for n in pending]

    # -- domain sections
    def domain(self) -> dict[str, Any]:
        form = self.define("domain")
        data: dict[str, Any] = {"domain": self.sym(form.items[1].items[1], "the domain name"), "kind": "symbolic"}
        self.type_parents: list[tuple[str, str]] = []
        self.constants: list[tuple[str, str]] = []
        self.predicates: dict[str, list[str]] = {}
        self.actions: list[SList] = []
        for section in form.items[2:]:
            if not isinstance(section, SList) or not section.head().startswith(":"):
                raise self.fail(section, "expected a section such as (:action ...)", "check the parentheses")
            head = section.head()
            if head == ":requirements":
                for req in section.items[1:]:
                    if self.sym(req, "a requirement") not in REQUIREMENTS:
                        raise self.fail(req, f"the requirement {req.text} is outside the PPDDL subset tamp reads",
                                        f"tamp reads {', '.join(sorted(REQUIREMENTS))}; remove what the domain does not use")
            elif head == ":types":
                self.type_parents = self.typed_list(section.items[1:], ":types")
            elif head == ":constants":
                self.constants = self.typed_list(section.items[1:], ":constants")
            elif head == ":predicates":
                for pred in section.items[1:]:
                    if not isinstance(pred, SList) or not pred.items:
                        raise self.fail(pred, "a predicate must be written (name ?x - type ...)", "wrap it in parentheses")
                    self.predicates[self.sym(pred.items[0], "a predicate name")] = \
                        [t for _, t in self.typed_list(pred.items[1:], f"predicate {pred.head()}")]
            elif head == ":action":
                self.actions.append(section)
            else:
                raise self.fail(section, f"the section {head} is outside the PPDDL subset tamp reads",
                                "tamp reads :requirements, :types, :constants, :predicates and :action")
        return data

    def problem(self, path: Path) -> SList:
        self.path = path
        return self.define("problem")

    # -- terms, conditions
    def term(self, node: Node) -> str:
        name = self.sym(node, "a term")
        if name.startswith("?"):
            if name not in self.names:
                raise self.fail(node, f"the variable {name} is not a parameter or a quantified variable here",
                                "declare it in :parameters or in the forall/exists")
            return self.names[name]
        return name

    def bind(self, variables: list[tuple[str, str]]) -> dict[str, str]:
        """tamp names for PDDL variables: without '?', renamed when an object has the same name."""
        out = {}
        for var, typ in variables:
            name = var.lstrip("?")
            while name in self.objects or name in self.names.values():
                name += "_"
            self.names[var] = name
            out[name] = typ
        return out

    def atom(self, node: SList) -> str:
        pred = node.head()
        if pred not in self.predicates:
            raise self.fail(node, f"unknown predicate '{pred}'", "declare it under (:predicates ...)")
        args = [self.term(t) for t in node.items[1:]]
        return f"{pred}({', '.join(args)})" if args else pred

    def bare(self, node: Node) -> SList | None:
        """A zero-arity predicate written without parentheses (``dead``), as some IPPC files do."""
        if isinstance(node, Sym) and self.predicates.get(node.text) == []:
            return SList((node,), node.line, node.col)
        return None

    def condition(self, node: Node) -> Any:
        node = self.bare(node) or node
        if not isinstance(node, SList) or not node.items:
            raise self.fail(node, "expected a condition in parentheses", "write e.g. (and (p ?x) (not (q ?x)))")
        head = node.head()
        args = node.items[1:]
        if head == "and":
            return {"and": [self.condition(a) for a in args]}
        if head == "or":
            return {"or": [self.condition(a) for a in args]}
        if head == "not":
            inner = self.condition(args[0])
            return f"not {inner}" if isinstance(inner, str) and "==" not in inner else \
                (inner.replace("==", "!=") if isinstance(inner, str) else {"not": inner})
        if head == "imply":
            return {"if": self.top(args[0]), "then": self.top(args[1])}
        if head in ("forall", "exists"):
            saved = dict(self.names)
            variables = self.bind(self.typed_list(args[0].items, f"the variables of {head}"))
            body = self.top(args[1])
            self.names = saved
            return {head: variables, "holds": body}
        if head in ("=", "equal"):
            return f"{self.term(args[0])} == {self.term(args[1])}"
        return self.atom(node)

    def top(self, node: Node) -> list:
        """A condition as tamp's top-level list (a conjunction)."""
        cond = self.condition(node)
        return cond["and"] if isinstance(cond, dict) and list(cond) == ["and"] else [cond]

    # -- effects
    def effect(self, node: Node) -> list[tuple[Fraction, _Effect]]:
        """The branches of an effect: (probability, effect); probabilities sum to at most 1."""
        node = self.bare(node) or node
        if not isinstance(node, SList) or not node.items:
            raise self.fail(node, "expected an effect in parentheses", "write e.g. (and (p ?x) (not (q ?x)))")
        head, args = node.head(), node.items[1:]
        if head == "and":
            branches = [(Fraction(1), _Effect())]
            for part in args:
                branches = [(p * q, e.merged(f)) for p, e in branches for q, f in self.effect(part)]
            return [(p, e) for p, e in branches if p > 0]
        if head == "probabilistic":
            out, total = [], Fraction(0)
            for i in range(0, len(args), 2):
                p = self.probability(args[i])
                if i + 1 >= len(args):
                    raise self.fail(args[i], "a probability without an effect after it", "write (probabilistic p1 e1 p2 e2 ...)")
                total += p
                out.extend((p * q, e) for q, e in self.effect(args[i + 1]))
            if total > 1:
                raise self.fail(node, f"the probabilities of this probabilistic effect sum to {total} > 1", "make them sum to at most 1")
            if total < 1:
                out.append((1 - total, _Effect()))
            return [(p, e) for p, e in out if p > 0]
        if head == "when":
            cond = self.top(args[0])
            out = []
            for p, e in self.effect(args[1]):
                if e.when or e.reward:
                    raise self.fail(node, "a when inside a when, or a reward under a when, is outside the subset tamp reads",
                                    "combine the conditions into one when, and keep rewards unconditional")
                out.append((p, _Effect(when=[_when({}, cond, e)] if (e.add or e.delete) else [])))
            return out
        if head == "forall":
            saved = dict(self.names)
            variables = self.bind(self.typed_list(args[0].items, "the variables of forall"))
            branches = self.effect(args[1])
            self.names = saved
            if len(branches) != 1 or branches[0][0] != 1 or branches[0][1].reward:
                raise self.fail(node, "a probabilistic effect or a reward inside forall is outside the subset tamp reads",
                                "move the probabilistic effect out of the forall (one action per object)")
            e = branches[0][1]
            whens = [{"forall": {**variables, **w.get("forall", {})}, **{k: v for k, v in w.items() if k != "forall"}}
                     for w in e.when]
            if e.add or e.delete:
                whens.insert(0, _when(variables, None, e))
            return [(Fraction(1), _Effect(when=whens))]
        if head in ("increase", "decrease"):
            fluent = args[0] if args else node
            is_reward = (isinstance(fluent, SList) and fluent.head() == "reward" and len(fluent.items) == 1) or \
                (isinstance(fluent, Sym) and fluent.text == "reward")  # IPPC 2008 writes (decrease reward 10)
            if len(args) != 2 or not is_reward:
                raise self.fail(node, "numeric fluents other than (reward) are outside the subset tamp reads",
                                "use (increase (reward) n) or (decrease (reward) n)")
            amount = self.number(args[1])
            return [(Fraction(1), _Effect(reward=amount if head == "increase" else -amount))]
        if head == "not":
            return [(Fraction(1), _Effect(delete=[self.atom(_literal(self, args[0]))]))]
        return [(Fraction(1), _Effect(add=[self.atom(node)]))]

    def top_reward(self, node: Node) -> Fraction:
        """The reward every branch gets: the reward effects outside any probabilistic (the action's reward)."""
        parts = node.items[1:] if isinstance(node, SList) and node.head() == "and" else (node,)
        total = Fraction(0)
        for part in parts:
            if isinstance(part, SList) and part.head() in ("increase", "decrease"):
                total += self.effect(part)[0][1].reward
        return total

    def number(self, node: Node) -> Fraction:
        text = self.sym(node, "a number")
        try:
            return Fraction(text)
        except (ValueError, ZeroDivisionError):
            raise self.fail(node, f"'{text}' is not a number", "write a number such as 5, 0.25 or 1/4") from None

    def probability(self, node: Node) -> Fraction:
        p = self.number(node)
        if not 0 <= p <= 1:
            raise self.fail(node, f"the probability {node.text} is outside [0, 1]", "write a probability between 0 and 1")
        return p

    # -- actions
    def action(self, section: SList) -> tuple[str, dict]:
        name = self.sym(section.items[1], "the action name")
        self.names = {}
        fields = {section.items[i].text: section.items[i + 1] for i in range(2, len(section.items) - 1, 2)
                  if isinstance(section.items[i], Sym)}
        for key, value in fields.items():
            if key not in (":parameters", ":precondition", ":effect"):
                raise self.fail(value, f"{key} in action {name} is outside the subset tamp reads",
                                "an action has :parameters, :precondition and :effect")
        params = self.bind(self.typed_list(fields[":parameters"].items, f"the parameters of {name}")) \
            if ":parameters" in fields else {}
        data: dict[str, Any] = {"plain": True}
        if params:
            data["params"] = params
        if ":precondition" in fields and fields[":precondition"].items:
            data["pre"] = self.top(fields[":precondition"])
        branches = self.effect(fields[":effect"]) if ":effect" in fields else [(Fraction(1), _Effect())]
        common = self.top_reward(fields[":effect"]) if ":effect" in fields else Fraction(0)
        data["outcomes"] = [_outcome(k, p, e, common, rest=_nothing(e, common) and k == len(branches) and p < 1)
                            for k, (p, e) in enumerate(branches, start=1)]
        data["reward"] = float(common) if common else DEFAULT_COST
        return name, data


def _literal(reader: _Reader, node: Node) -> SList:
    node = reader.bare(node) or node
    if not isinstance(node, SList):
        raise reader.fail(node, "expected an atom after not", "write (not (pred ?x))")
    return node


def _nothing(e: _Effect, common: Fraction) -> bool:
    """Whether a branch changes nothing beyond the action's common reward (PPDDL's implicit remainder)."""
    return not (e.add or e.delete or e.when) and e.reward == common


def _when(variables: dict, cond: list | None, e: _Effect) -> dict:
    out: dict[str, Any] = {}
    if variables:
        out["forall"] = dict(variables)
    if cond is not None:
        out["if"] = cond
    if e.add:
        out["add"] = list(e.add)
    if e.delete:
        out["del"] = list(e.delete)
    return out


def _outcome(k: int, p: Fraction, e: _Effect, common: Fraction, rest: bool) -> dict:
    out: dict[str, Any] = {"name": "nothing" if rest else f"o{k}", "p": "rest" if rest else (1 if p == 1 else float(p))}
    if e.add:
        out["add"] = e.add
    if e.delete:
        out["del"] = e.delete
    if e.when:
        out["when"] = e.when
    if e.reward != common:
        out["reward"] = float(e.reward - common)
    return out


def read_ppddl(domain_file: Path, problem_file: Path) -> dict[str, Any]:
    """The tamp YAML data (plain dicts and lists) of a PPDDL domain and problem."""
    reader = _Reader(Path(domain_file))
    data = reader.domain()
    problem = reader.problem(Path(problem_file))
    objects = list(reader.constants)
    sections = {}
    for section in problem.items[2:]:
        if not isinstance(section, SList) or not section.head().startswith(":"):
            raise reader.fail(section, "expected a section such as (:init ...)", "check the parentheses")
        sections[section.head()] = section
    for head, section in sections.items():
        if head not in (":domain", ":objects", ":init", ":goal", ":goal-reward", ":metric", ":horizon"):
            raise reader.fail(section, f"the problem section {head} is outside the subset tamp reads",
                              "a problem has :domain, :objects, :init, :goal, :goal-reward and :metric")
    if ":objects" in sections:
        objects += reader.typed_list(sections[":objects"].items[1:], ":objects")
    reader.objects = {o for o, _ in objects}
    used_types = {t for _, t in objects} | {t for args in reader.predicates.values() for t in args}
    reader.path = Path(domain_file)
    for section in reader.actions:  # actions read with every object known (parameters are renamed around them)
        name, action = reader.action(section)
        data.setdefault("actions", {})[name] = action
        used_types |= set(action.get("params", {}).values())
    data["types"] = _types(reader.type_parents, used_types)
    grouped: dict[str, list[str]] = {}
    for obj, typ in objects:
        grouped.setdefault(typ, []).append(obj)
    data["objects"] = grouped
    data["predicates"] = reader.predicates
    data["actions"] = data.pop("actions", {})
    reader.names, reader.path = {}, Path(problem_file)
    init = []
    for fact in sections[":init"].items[1:] if ":init" in sections else ():
        if not isinstance(fact, SList) or fact.head() in ("=", "not"):
            raise reader.fail(fact, "only positive atoms are allowed in :init", "list the atoms that hold at the start")
        init.append(reader.atom(fact))
    data["init"] = list(dict.fromkeys(init))
    if ":goal" not in sections:
        raise InputError.at(problem_file, problem.line, problem.col, "the problem has no (:goal ...)", "add the goal")
    data["goal"] = reader.top(sections[":goal"].items[1])
    if ":metric" in sections:
        metric = sections[":metric"]
        if [i.text if isinstance(i, Sym) else i.head() for i in metric.items[1:]] != ["maximize", "reward"]:
            raise reader.fail(metric, "only (:metric maximize (reward)) is supported", "use it or drop the metric")
    if ":goal-reward" in sections:
        data["goal_reward"] = float(reader.number(sections[":goal-reward"].items[1]))
    if ":horizon" in sections:
        data["horizon"] = int(reader.number(sections[":horizon"].items[1]))
    return data


def _types(parents: list[tuple[str, str]], used: set[str]) -> list:
    """tamp's types: list; PDDL's root type object is declared only when something uses it."""
    declared = {t for t, _ in parents}
    roots = (used | {p for _, p in parents}) - declared - {"object"}  # types only named, never declared
    need_object = "object" in used
    out: list[Any] = ["object"] if need_object else []
    for t in sorted(roots):
        out.append({t: "object"} if need_object else t)
    for t, parent in parents:
        if t == "object":
            continue
        out.append({t: parent} if parent != "object" or need_object else t)
    return out
