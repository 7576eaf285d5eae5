"""Load simulated people (``domains/backpack/users/*.yaml``) with positions in every message."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ..errors import Collector, InputError
from ..errors import did_you_mean
from ..yamlsource import YMap, load_file
from .person import RAISE, Person, RequestResponse, StartDistribution

PERSON_KEYS = ("person", "description", "compliance", "sway", "max_elevation", "start", "requests", "costs")
REQUEST_KEYS = ("compliance", "step", "noise", "direction_noise")
START_KEYS = ("x", "y", "raised")


def _number(c: Collector, node: YMap, key: str, default: float, lo: float, hi: float) -> float:
    value = node.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        c.error(node.where(key), f"{key}: must be a number, got {value!r}", f"write a number between {lo} and {hi}")
        return default
    if not lo <= value <= hi:
        c.error(node.where(key), f"{key}: {value} is outside [{lo}, {hi}]", f"use a value between {lo} and {hi}")
        return default
    return float(value)


def _unknown(c: Collector, node: YMap, allowed: tuple[str, ...], what: str) -> None:
    for key in node:
        if key not in allowed:
            c.error(node.where_key(key), f"unknown key '{key}' in {what}{did_you_mean(key, allowed)}",
                    f"allowed keys: {', '.join(allowed)}")


def _range(c: Collector, node: YMap, key: str, default: tuple[float, float]) -> tuple[float, float]:
    value = node.get(key, list(default))
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value) or value[0] > value[1]):
        c.error(node.where(key), f"{key}: must be a range [low, high] in metres, got {value!r}", "write e.g. [0.2, 0.75]")
        return default
    return float(value[0]), float(value[1])


def parse_person(node: Any, source: Path, requests: tuple[str, ...]) -> Person:
    """A Person from a YAML mapping; every problem is reported at once."""
    c = Collector(source)
    if not isinstance(node, YMap):
        raise InputError.at(source, 1, 1, "a user file must be a mapping (person:, compliance:, requests:)",
                            "start the file with 'person: <name>'")
    _unknown(c, node, PERSON_KEYS, "the user file")
    name = node.get("person")
    if not isinstance(name, str):
        c.error(node.where("person") if "person" in node else node.where(), "missing 'person: <name>'",
                "add e.g. 'person: cooperative' at the top")
        name = source.stem
    compliance = _number(c, node, "compliance", 0.9, 0.0, 1.0)
    sway = _number(c, node, "sway", 0.01, 0.0, 0.2)
    max_el = _number(c, node, "max_elevation", 110.0, 0.0, 180.0)
    start = StartDistribution()
    if "start" in node:
        s = node["start"]
        if isinstance(s, YMap):
            _unknown(c, s, START_KEYS, "start")
            start = StartDistribution(_range(c, s, "x", start.x), _range(c, s, "y", start.y),
                                      _number(c, s, "raised", start.raised, 0.0, 1.0))
        else:
            c.error(node.where("start"), "start: must be a mapping", "write start: {x: [0.2, 0.75], y: [-0.2, 0.75], raised: 0.3}")
    responses: dict[str, RequestResponse] = {}
    given = _per_request(c, node, "requests", requests, "a mapping from request name to its response",
                         "write requests: {move_forward: {step: 0.12}}")
    for req in requests:
        r = given.get(req, YMap())
        if not isinstance(r, YMap):
            c.error(given.where(req), f"{req}: must be a mapping", "write e.g. {compliance: 0.9, step: 0.12, noise: 0.03}")
            r = YMap()
        _unknown(c, r, REQUEST_KEYS, f"request '{req}'")
        raise_arm = req == RAISE
        step = _number(c, r, "step", 85.0 if raise_arm else 0.12, 0.0, 180.0 if raise_arm else 1.0)
        noise = _number(c, r, "noise", 6.0 if raise_arm else 0.03, 0.0, 90.0 if raise_arm else 0.5)
        responses[req] = RequestResponse(
            compliance=_number(c, r, "compliance", compliance, 0.0, 1.0),
            step=math.radians(step) if raise_arm else step,
            noise=math.radians(noise) if raise_arm else noise,
            direction_noise=math.radians(_number(c, r, "direction_noise", 10.0, 0.0, 90.0)))
    costs: list[tuple[str, float]] = []
    given_costs = _per_request(c, node, "costs", requests, "a mapping from request names to costs (multiples of C)",
                               "write costs: {raise_right_arm: 3}")
    for key in given_costs:
        if key in requests:
            costs.append((str(key), _number(c, given_costs, key, 1.0, 0.0, 1000.0)))
    c.raise_if_errors()
    description = node.get("description", "")
    return Person(str(name), str(description), responses, sway, math.radians(max_el), start, tuple(costs))


def load_person(path: Path, requests: tuple[str, ...]) -> Person:
    return parse_person(load_file(path, "user file", finite=True), Path(path), requests)


def _per_request(c: Collector, node: YMap, key: str, requests, what: str, example: str) -> YMap:
    """The mapping under ``key`` whose keys must be request names (unknown ones reported); empty if absent."""
    given = node.get(key, YMap())
    if not isinstance(given, YMap):
        c.error(node.where(key), f"{key}: must be {what}", example)
        return YMap()
    for name in given:
        if name not in requests:
            c.error(given.where_key(name), f"unknown request '{name}' in {key}:{did_you_mean(name, requests)}",
                    f"the domain's requests are: {', '.join(requests)}")
    return given


def load_people(spec) -> dict[str, Person]:
    """Every shipped person of a request-MDP domain (``users/*.yaml``), by file stem."""
    names = tuple(r.name for r in spec.requests)
    return {p.stem: load_person(p, names) for p in sorted(spec.users.glob("*.yaml"))}
