"""The request-MDP domain as immutable data, parsed and checked from YAML (all problems at once)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import Collector
from ..errors import did_you_mean
from ..yamlsource import YList, YMap, inside_domain

TOP_KEYS = ("domain", "kind", "description", "state", "requests", "execute", "cost", "discount", "features",
            "learning", "models", "data", "users", "default_user", "start", "scene")
JOINTS = ("shoulder", "elbow", "hand")
KNOWN_REQUESTS = ("move_forward", "move_backward", "move_left", "move_right", "raise_right_arm")


@dataclass(frozen=True)
class Request:
    name: str
    speech: str
    label: str  # e.g. MOVE FORWARD, for tables and plots
    cost: float | None = None  # multiples of C; None: the domain's cost.request


@dataclass(frozen=True)
class Execute:
    name: str
    speech: str
    primitive: str
    demos: Path


@dataclass(frozen=True)
class Cost:
    C: float = 1.0
    failed: float = 5.0  # multiples of C
    request: float = 1.0
    success: float = -1.0


@dataclass(frozen=True)
class Features:
    p: int = 150
    gamma: float = 0.5  # RBF kernel the random Fourier features approximate, on standardised poses


@dataclass(frozen=True)
class Learning:
    iterations: int = 30_000
    step_size: float = 0.1
    exploration: float = 0.2
    max_steps: int = 10  # requests + EXECUTE per episode before it counts as a failure
    online_step_size: float = 0.2
    planning_steps: int = 20  # Dyna planning updates per real step during online refinement
    seed: int = 0
    exact_execute: bool = False  # False: Q(x, EXECUTE) approximated by the features (the paper); True: its average cost
    active_labels: int = 0  # stage 3 in `tamp learn`: poses labelled by the pybullet strap check where the classifier is unsure
    active_batch: int = 25  # labels per round (the classifier is refitted and the policy retrained after each)


@dataclass(frozen=True)
class Models:
    kde_bandwidths: tuple[float, ...] = (0.005, 0.01, 0.02, 0.03, 0.05, 0.08)
    kde_folds: int = 5
    svm_C: tuple[float, ...] = (0.1, 1.0, 10.0, 100.0)
    svm_gamma: tuple[float, ...] = (0.01, 0.03, 0.1, 0.3, 1.0)
    svm_folds: int = 4


@dataclass(frozen=True)
class Data:
    responses: Path
    poses: Path
    people: tuple[str, ...]  # whose recordings build the displacement model (stage 1)
    per_request: int = 50
    labelled: int = 48
    demos: int = 23
    # pybullet labels kept from earlier stage-3 runs (poses.csv's columns): stage 3 starts from them
    stage3: Path | None = None


@dataclass(frozen=True)
class Spec:
    name: str
    description: str
    source: Path
    joints: tuple[str, ...]
    requests: tuple[Request, ...]
    execute: Execute
    cost: Cost
    discount: float
    features: Features
    learning: Learning
    models: Models
    data: Data
    users: Path
    default_user: str
    scene: Path | None = None  # scene.yaml of the sim world (robots/scene.py reads it)

    @property
    def actions(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.requests) + (self.execute.name,)

    @property
    def requests_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.requests)

    @property
    def request_costs(self) -> dict[str, float]:
        """Each request's cost in multiples of C (a physically demanding request may cost more)."""
        return {r.name: self.cost.request if r.cost is None else r.cost for r in self.requests}

    @property
    def root(self) -> Path:
        return self.source.parent


class _Reader:
    """Typed reads from YAML mappings that record problems instead of raising."""

    def __init__(self, c: Collector):
        self.c = c

    def keys(self, node: YMap, allowed: tuple[str, ...], what: str) -> None:
        for key in node:
            if key not in allowed:
                self.c.error(node.where_key(key), f"unknown key '{key}' in {what}{did_you_mean(key, allowed)}",
                             f"allowed keys: {', '.join(allowed)}")

    def mapping(self, node: YMap, key: str, example: str, required: bool = False) -> YMap:
        value = node.get(key)
        if value is None:
            if required:
                self.c.error(node.where(), f"missing '{key}:'", f"add {example}")
            return YMap()
        if not isinstance(value, YMap):
            self.c.error(node.where(key), f"{key}: must be a mapping", f"write {example}")
            return YMap()
        return value

    def number(self, node: YMap, key: str, default: float, lo: float, hi: float, integer: bool = False) -> Any:
        value = node.get(key, default)
        ok = isinstance(value, int) if integer else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok:
            self.c.error(node.where(key), f"{key}: must be {'an integer' if integer else 'a number'}, got {value!r}",
                         f"write a value between {lo} and {hi}")
            return default
        if not lo <= value <= hi:
            self.c.error(node.where(key), f"{key}: {value} is outside [{lo}, {hi}]", f"use a value between {lo} and {hi}")
            return default
        return int(value) if integer else float(value)

    def numbers(self, node: YMap, key: str, default: tuple[float, ...]) -> tuple[float, ...]:
        value = node.get(key, list(default))
        if (not isinstance(value, list) or not value
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0 for v in value)):
            self.c.error(node.where(key), f"{key}: must be a non-empty list of positive numbers", "write e.g. [0.01, 0.1, 1]")
            return default
        return tuple(float(v) for v in value)

    def text(self, node: YMap, key: str, default: str | None, example: str) -> str:
        value = node.get(key, default)
        if not isinstance(value, str) or not value.strip():
            self.c.error(node.where(key) if key in node else node.where(), f"'{key}:' must be a non-empty text",
                         f"write {example}")
            return default or ""
        return str(value)

    def path(self, node: YMap, key: str, root: Path, default: str, must_exist: bool = True) -> Path:
        value = self.text(node, key, default, f"{key}: {default}")
        path = inside_domain(value, root / "domain.yaml", node.where(key), key)
        if must_exist and not path.exists():
            self.c.error(node.where(key) if key in node else node.where(), f"{key}: {value} does not exist (looked in {root})",
                         "give a path relative to the domain file; `python -m tamp.request_mdp.datagen` writes the data")
        return path


def parse_spec(node: YMap, source: Path, c: Collector) -> Spec:
    """Read a whole request-MDP domain; problems go to ``c`` (the caller raises)."""
    r = _Reader(c)
    root = source.parent
    r.keys(node, TOP_KEYS, "a request-mdp domain")
    name = r.text(node, "domain", source.parent.name, "domain: backpack")
    state = r.mapping(node, "state", "state: {joints: [shoulder, elbow, hand]}", required=True)
    r.keys(state, ("joints", "frame"), "state")
    joints = state.get("joints", list(JOINTS))
    if list(joints) != list(JOINTS):
        c.error(state.where("joints"), f"state joints must be {list(JOINTS)} (the person's right arm), got {joints!r}",
                "write joints: [shoulder, elbow, hand]")
    requests: list[Request] = []
    req_node = r.mapping(node, "requests", "requests: {move_forward: {speech: 'Please step forward.'}}", required=True)
    for key in req_node:
        value = req_node[key]
        if key not in KNOWN_REQUESTS:
            c.error(req_node.where_key(key), f"unknown request '{key}'{did_you_mean(key, KNOWN_REQUESTS)}",
                    f"the simulated person understands: {', '.join(KNOWN_REQUESTS)}")
            continue
        if not isinstance(value, YMap):
            c.error(req_node.where(key), f"request '{key}' must be a mapping with its speech",
                    f"write {key}: {{speech: \"Please ...\"}}")
            continue
        r.keys(value, ("speech", "label", "cost"), f"request '{key}'")
        speech = r.text(value, "speech", None, 'speech: "Please raise your right arm."')
        cost_of = r.number(value, "cost", 1.0, 0.0, 1e3) if "cost" in value else None
        requests.append(Request(str(key), speech, str(value.get("label", key.replace("_", " ").upper())), cost_of))
    if req_node and not requests:
        c.error(node.where("requests"), "no usable request", "declare at least one request")
    ex = r.mapping(node, "execute", "execute: {name: execute, speech: ..., primitive: {...}}", required=True)
    r.keys(ex, ("name", "speech", "primitive"), "execute")
    prim = r.mapping(ex, "primitive", "primitive: {kind: interaction-promp, demos: data/demos.npz, condition_on: pose}",
                     required=bool(ex))
    r.keys(prim, ("kind", "demos", "condition_on"), "execute.primitive")
    if prim.get("kind", "interaction-promp") != "interaction-promp":
        c.error(prim.where("kind"), f"primitive kind '{prim.get('kind')}' is not supported", "use kind: interaction-promp")
    if prim.get("condition_on", "pose") != "pose":
        c.error(prim.where("condition_on"), "the strap ProMP can only be conditioned on the pose", "write condition_on: pose")
    execute = Execute(r.text(ex, "name", "execute", "name: execute"),
                      r.text(ex, "speech", "I will put the strap on now.", 'speech: "..."'),
                      "interaction-promp", r.path(prim, "demos", root, "data/demos.npz", must_exist=False))
    if execute.name in {q.name for q in requests}:
        c.error(ex.where("name"), f"the execute action is named like a request ('{execute.name}')", "use name: execute")
    cn = r.mapping(node, "cost", "cost: {C: 1, failed: 5, request: 1, success: -1}")
    r.keys(cn, ("C", "failed", "request", "success"), "cost")
    cost = Cost(r.number(cn, "C", 1.0, 1e-6, 1e6), r.number(cn, "failed", 5.0, -1e3, 1e3),
                r.number(cn, "request", 1.0, -1e3, 1e3), r.number(cn, "success", -1.0, -1e3, 1e3))
    if cost.success >= cost.failed:
        c.error(cn.where("success"), "a successful execution must cost less than a failed one",
                "keep success: -1 and failed: 5 (multiples of C) as in the paper")
    discount = r.number(node, "discount", 0.9, 0.0, 1.0)
    fn = r.mapping(node, "features", "features: {kind: random-fourier, p: 150, gamma: 0.5}")
    r.keys(fn, ("kind", "p", "gamma"), "features")
    if fn.get("kind", "random-fourier") != "random-fourier":
        c.error(fn.where("kind"), f"feature kind '{fn.get('kind')}' is not supported", "use kind: random-fourier")
    features = Features(r.number(fn, "p", 150, 1, 100_000, integer=True), r.number(fn, "gamma", 0.5, 1e-6, 1e3))
    ln = r.mapping(node, "learning", "learning: {iterations: 30000, step_size: 0.1}")
    r.keys(ln, ("iterations", "step_size", "exploration", "max_steps", "online_step_size", "planning_steps", "seed",
                "exact_execute", "active_labels", "active_batch"), "learning")
    exact = ln.get("exact_execute", False)
    if not isinstance(exact, bool):
        c.error(ln.where("exact_execute"), "exact_execute: must be true or false", "write exact_execute: false")
        exact = False
    d = Learning()
    learning = Learning(r.number(ln, "iterations", d.iterations, 1, 10_000_000, integer=True),
                        r.number(ln, "step_size", d.step_size, 1e-6, 1.0),
                        r.number(ln, "exploration", d.exploration, 0.0, 1.0),
                        r.number(ln, "max_steps", d.max_steps, 1, 1000, integer=True),
                        r.number(ln, "online_step_size", d.online_step_size, 0.0, 1.0),
                        r.number(ln, "planning_steps", d.planning_steps, 0, 10_000, integer=True),
                        r.number(ln, "seed", d.seed, 0, 2 ** 31, integer=True), exact,
                        r.number(ln, "active_labels", 0, 0, 100_000, integer=True),
                        r.number(ln, "active_batch", d.active_batch, 1, 10_000, integer=True))
    mn = r.mapping(node, "models", "models: {kde: {bandwidths: [...], folds: 5}, svm: {...}}")
    r.keys(mn, ("kde", "svm"), "models")
    kde = r.mapping(mn, "kde", "kde: {bandwidths: [0.01, 0.02, 0.05], folds: 5}")
    r.keys(kde, ("bandwidths", "folds"), "models.kde")
    svm = r.mapping(mn, "svm", "svm: {C: [1, 10], gamma: [0.1, 1], folds: 4}")
    r.keys(svm, ("C", "gamma", "folds"), "models.svm")
    m = Models()
    models = Models(r.numbers(kde, "bandwidths", m.kde_bandwidths), r.number(kde, "folds", 5, 2, 50, integer=True),
                    r.numbers(svm, "C", m.svm_C), r.numbers(svm, "gamma", m.svm_gamma),
                    r.number(svm, "folds", 4, 2, 50, integer=True))
    dn = r.mapping(node, "data", "data: {responses: data/responses.csv, poses: data/poses.csv, people: [...]}",
                   required=True)
    r.keys(dn, ("responses", "poses", "people", "per_request", "labelled", "demos", "stage3_labels"), "data")
    people = dn.get("people", [])
    if not isinstance(people, YList) or not people or not all(isinstance(p, str) for p in people):
        c.error(dn.where("people") if "people" in dn else dn.where(),
                "data.people must list the simulated people whose recordings build the response model",
                "write people: [cooperative, noisy]")
        people = []
    data = Data(r.path(dn, "responses", root, "data/responses.csv", must_exist=False),
                r.path(dn, "poses", root, "data/poses.csv", must_exist=False), tuple(str(p) for p in people),
                r.number(dn, "per_request", 50, 5, 10_000, integer=True),
                r.number(dn, "labelled", 48, 10, 10_000, integer=True),
                r.number(dn, "demos", 23, 3, 1_000, integer=True),
                r.path(dn, "stage3_labels", root, "data/stage3_labels.csv", must_exist=False) if "stage3_labels" in dn else None)
    users = r.path(node, "users", root, "users")
    default_user = r.text(node, "default_user", "cooperative", "default_user: cooperative")
    scene = r.path(node, "scene", root, "scene.yaml") if "scene" in node else None
    if users.is_dir():
        known = sorted(p.stem for p in users.glob("*.yaml"))
        for who, where in [(default_user, node.where("default_user"))] + [
                (p, dn["people"].where(i) if isinstance(dn.get("people"), YList) else None) for i, p in enumerate(people)]:
            if who not in known:
                c.error(where, f"no user file '{who}.yaml' in {users}{did_you_mean(who, known)}",
                        f"known users: {', '.join(known)}")
    return Spec(name, str(node.get("description", "")), source, JOINTS, tuple(requests), execute, cost, discount,
                features, learning, models, data, users, default_user, scene)
