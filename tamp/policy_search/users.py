"""Simulated subjects (users/*.yaml): arm length, reach range and speed, reaction delay, and the visit's
condition (posture, sling, fixed or mobile base, distance)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Mapping

from robots.reaching import Subject

from ..errors import Collector, InputError
from ..yamlsource import YMap, load_file
from .model import Condition

USER_KEYS = ("name", "arm_length", "reach_range", "speed", "reaction_delay", "sling_range", "reaches", "take_radius",
             "notice", "condition")
CONDITION_KEYS = ("posture", "sling", "base", "distance")
MOBILE_DISTANCE = 1.30  # m: with a mobile base the person stands beyond the arm's reach from the base at rest
FIXED_DISTANCE = 0.88


@dataclass(frozen=True)
class HandoverUser:
    subject: Subject
    condition: Condition
    profile: Mapping[str, Any] | None = None  # a stored learning state (Personal.recall)

    def with_condition(self, **changes: Any) -> "HandoverUser":
        return replace(self, condition=replace(self.condition, **changes))


def condition_of(standing: bool, sling: bool, mobile: bool, distance: float | None = None) -> Condition:
    return Condition(standing, sling, mobile, distance if distance is not None else
                     (MOBILE_DISTANCE if mobile else FIXED_DISTANCE))


def parse_condition(node: Any, c: Collector, where: Any) -> Condition:
    if node is None:
        return condition_of(True, False, False)
    if not isinstance(node, YMap):
        c.error(where, "condition: must be a mapping", "write condition: {posture: standing, sling: false, base: fixed}")
        return condition_of(True, False, False)
    c.unknown_keys(node, CONDITION_KEYS, "condition:")
    posture = node.get("posture", "standing")
    if posture not in ("standing", "sitting"):
        c.error(node.where("posture"), f"posture: '{posture}' is not standing or sitting", "write posture: sitting")
    base = node.get("base", "fixed")
    if base not in ("fixed", "mobile"):
        c.error(node.where("base"), f"base: '{base}' is not fixed or mobile", "write base: mobile")
    sling = node.get("sling", False)
    if not isinstance(sling, bool):
        c.error(node.where("sling"), "sling: must be true or false", "write sling: true")
        sling = False
    distance = node.get("distance")
    if distance is not None and (isinstance(distance, bool) or not isinstance(distance, (int, float)) or distance <= 0.3):
        c.error(node.where("distance"), "distance: must be a number of metres > 0.3", "write distance: 1.0")
        distance = None
    return condition_of(posture == "standing", bool(sling), base == "mobile",
                        None if distance is None else float(distance))


def load_user(path: Path) -> HandoverUser:
    node = load_file(path, "user file", finite=True)
    if not isinstance(node, YMap):
        raise InputError.at(path, 1, 1, "a user file must be a mapping", "write 'name: subject1' and arm_length: 0.66")
    c = Collector(path)
    c.unknown_keys(node, USER_KEYS, "a handover user")
    values: dict[str, Any] = {}
    for key, default in (("arm_length", 0.66), ("reach_range", 0.20), ("speed", 0.8), ("reaction_delay", 0.4),
                         ("sling_range", 0.4), ("take_radius", 0.08), ("notice", 0.35)):
        v = node.get(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 or (key != "reaction_delay" and v == 0):
            c.error(node.where(key), f"{key}: must be a positive number (got {v!r})", f"write {key}: {default}")
            v = default
        values[key] = float(v)
    reaches = node.get("reaches", True)
    if not isinstance(reaches, bool):
        c.error(node.where("reaches"), "reaches: must be true or false", "write reaches: false")
        reaches = True
    condition = parse_condition(node.get("condition"), c, node.where("condition"))
    c.raise_if_errors()
    subject = Subject(str(node.get("name", Path(path).stem)), values["arm_length"], values["reach_range"],
                      values["speed"], values["reaction_delay"], values["sling_range"], bool(reaches),
                      values["take_radius"], values["notice"])
    return HandoverUser(subject, condition)
