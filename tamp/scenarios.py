"""Scenario regression tests: a domain, a user, a world, a seed, scripted events, and what must hold.

```yaml
name: shoe pulled off after fitting
domain: ../domain.yaml
user: ../users/default.yaml
world: symbolic
seed: 3
events:
  - {after: release_shoe, set: [not fitted(shoe, right_foot)]}
expect:
  goal: reached                    # or not_reached
  status: goal reached             # optional: exact final status
  reason_contains: does not respond
  actions_include: [grasp_shoe, grasp_shoe]   # a multiset: at least twice
  actions_exclude: [retreat]
  outcomes_include: [pulled_off]   # a modelled outcome that must have been observed
  speeds: [slow]                   # every motion used one of these speeds
  speeds_include: [medium]         # each of these speeds was used at least once
  informs: present                 # or absent
  replans: {min: 1, max: 4}
  steps: {max: 20}
  user_updates: {min: 1}
  preempted: {min: 1}              # steps the executive stopped mid-way (a person's stop, a lost target)
  failed_steps: {max: 0}           # steps the world could not carry out
```
"""

from __future__ import annotations

import tempfile
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .sdk import Domain, Personal, StepStatus, WorldConfig
from .worlds import check_world, open_world
from .errors import Collector, InputError, did_you_mean
from .executive import Episode, run_episode
from .kinds import load_domain
from .profiles import ProfileStore, recall, remember
from .yamlsource import YList, YMap, domain_folder, inside_domain, load_file

_TOP = ("name", "description", "domain", "user", "world", "seed", "events", "expect", "max_steps", "max_replans", "adapt",
        "visits", "expect_first", "slow", "known_failure")  # slow: true -> pytest deselects it by default (conftest.py); CI runs it with -m slow
_EXPECT = ("goal", "status", "reason_contains", "actions_include", "actions_exclude", "outcomes_include", "speeds", "speeds_include",
           "informs", "replans", "steps", "user_updates", "preempted", "failed_steps")
_BOUNDS = ("replans", "steps", "user_updates", "preempted", "failed_steps")


@dataclass(frozen=True)
class Scenario:
    name: str
    path: Path
    domain: Any
    user: Any
    world: str
    seed: int
    events: tuple
    expect: dict
    max_steps: int
    max_replans: int
    adapt: bool
    visits: int = 1  # runs of the same person, each starting from what the earlier ones learned
    expect_first: dict | None = None  # what must hold on the first visit (``expect`` is for the last)
    known_failure: str = ""  # why this scenario is known to fail today (strict: passing again is reported)


@dataclass(frozen=True)
class ScenarioResult:
    scenario: Scenario
    episode: Episode
    failures: tuple[str, ...]

    @property
    def passed(self) -> bool:
        return not self.failures


def _bounds_ok(value: Any) -> bool:
    """``{min: a, max: b}`` with whole numbers 0 <= a <= b (either may be left out)."""
    if not isinstance(value, YMap) or not value:
        return False
    if not all(k in ("min", "max") and isinstance(v, int) and not isinstance(v, bool) and v >= 0 for k, v in value.items()):
        return False
    return value.get("min", 0) <= value.get("max", value.get("min", 0))


def load_scenario(path: str | Path) -> Scenario:
    path = Path(path)
    node = load_file(path, "scenario file", finite=True)
    problems = Collector(path)
    if not isinstance(node, YMap):
        raise InputError.at(path, 1, 1, "a scenario must be a mapping", "start with 'name:', 'domain:', 'expect:'")
    problems.unknown_keys(node, _TOP, "the scenario")
    for key in ("domain", "expect"):
        if key not in node:
            problems.error(node.pos, f"missing '{key}:'", f"add '{key}:' (see the scenario format in the README)")
    expect = _expectations(node, "expect", problems)
    expect_first = _expectations(node, "expect_first", problems) if "expect_first" in node else None
    visits = node.get("visits", 1)
    if not isinstance(visits, int) or isinstance(visits, bool) or not 1 <= visits <= 20:
        problems.error(node.where("visits"), "visits: must be a whole number from 1 to 20", "write 'visits: 2'")
        visits = 1
    if expect_first is not None and visits < 2:
        problems.error(node.where("expect_first"), "expect_first: needs 'visits: 2' or more", "add 'visits: 2'")
    seed = node.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        problems.error(node.where("seed"), "seed: must be a whole number >= 0", "write 'seed: 3'")
    for key, minimum in (("max_steps", 1), ("max_replans", 0)):
        value = node.get(key, minimum)
        if not isinstance(value, int) or isinstance(value, bool) or value < minimum:
            problems.error(node.where(key), f"{key}: must be a whole number >= {minimum}", f"write '{key}: 20'")
    problems.raise_if_errors()

    for key in ("domain", "user"):
        if key in node and (domain_folder(path) / "domain.yaml").is_file():  # a scenario of a domain stays in it
            inside_domain(node[key], path, node.where(key), key)
        if key in node and not (path.parent / str(node[key])).exists():
            raise InputError.at(path, *(node.where(key) or (None, None)),
                                f"{key}: {node[key]} does not exist (paths are relative to this scenario file)",
                                f"fix the path; from here it points to {(path.parent / str(node[key])).resolve()}")
    domain = load_domain(path.parent / str(node["domain"]))
    user = domain.load_user(path.parent / str(node["user"])) if "user" in node else domain.default_user()
    world = str(node.get("world", default_scenario_world(domain)))
    check_world(domain, world, path, node.where("world"))
    events = domain.load_events(node.get("events"), path)
    _check_names(domain, expect, path)
    if expect_first is not None:
        _check_names(domain, expect_first, path)
    if visits > 1 and not isinstance(domain, Personal):
        raise InputError.at(path, *(node.where("visits") or (None, None)),
                            f"visits: {visits}, but kind {domain.info.kind} keeps nothing about a person between runs",
                            "drop visits: (each visit would start afresh)")
    limits = domain.info.limits
    return Scenario(
        name=str(node.get("name", path.stem)), path=path, domain=domain, user=user, world=world, seed=int(seed),
        events=events, expect=dict(expect), max_steps=int(node.get("max_steps", limits.max_steps)),
        max_replans=int(node.get("max_replans", limits.max_replans)), adapt=bool(node.get("adapt", True)),
        visits=int(visits), expect_first=None if expect_first is None else dict(expect_first),
        known_failure=str(node.get("known_failure", "") or ""),
    )


def _expectations(node: YMap, key: str, problems: Collector) -> YMap:
    """The ``expect:``-style mapping under ``key``, its keys and value shapes checked."""
    expect = node.get(key, YMap())
    if not isinstance(expect, YMap):
        problems.error(node.where(key), f"{key}: must be a mapping", f"write e.g. '{key}: {{goal: reached}}'")
        return YMap()
    problems.unknown_keys(expect, _EXPECT, f"{key}:")
    if not expect:
        problems.error(node.where(key), f"{key}: checks nothing, so the scenario could never fail",
                       f"say what must hold, e.g. '{key}: {{goal: reached}}'")
    for name, value in expect.items():
        if name == "goal" and value not in ("reached", "not_reached"):
            problems.error(expect.where(name), "goal: must be 'reached' or 'not_reached'", "write 'goal: reached'")
        elif name == "informs" and value not in ("present", "absent"):
            problems.error(expect.where(name), "informs: must be 'present' or 'absent'", "write 'informs: present'")
        elif name in _BOUNDS and not _bounds_ok(value):
            problems.error(expect.where(name), f"{name}: must be a mapping with min and/or max whole numbers >= 0, "
                           "min not above max", f"write '{name}: {{min: 1, max: 4}}'")
        elif name in ("actions_include", "actions_exclude", "outcomes_include", "speeds", "speeds_include") \
                and not isinstance(value, YList):
            problems.error(expect.where(name), f"{name}: must be a list", f"write '{name}: [name, ...]'")
    return expect


def default_scenario_world(domain: Domain) -> str:
    """A scenario without ``world:`` runs in the domain's first world without motion (fast), else its first."""
    worlds = domain.worlds()
    return next((w.name for w in worlds if not w.motion), worlds[0].name)


def _check_names(domain: Domain, expect: YMap, path: Path) -> None:
    """Names in expectations must exist, or a typo would make a test that cannot fail."""
    info = domain.info
    known = {"actions_include": info.actions, "actions_exclude": info.actions,
             "speeds": info.preferences.get("speed", ()), "speeds_include": info.preferences.get("speed", ()),
             "outcomes_include": info.outcomes}
    problems = Collector(path)
    for key, choices in known.items():
        if not choices:
            if expect.get(key):
                what = {"speeds": "speed preference", "speeds_include": "speed preference",
                        "outcomes_include": "named outcomes"}.get(key, "action names")
                problems.error(expect.where(key), f"{key}: this domain (kind {info.kind}) has no {what} to check",
                               f"drop {key}:")
            continue
        for i, name in enumerate(expect.get(key, [])):
            if name not in choices:
                what = key.split("_")[0].rstrip("s")
                problems.error(expect[key].where(i), f"unknown {what} '{name}'{did_you_mean(name, choices)}",
                               f"use one of {', '.join(map(str, choices))}")
    problems.raise_if_errors()


def run_scenario(scenario: Scenario) -> ScenarioResult:
    """Run the scenario; with ``visits: N`` the same person comes N times (seeds seed, seed + 1, ...),
    each visit starting from what the earlier ones left in a profile store of the scenario's own."""
    if scenario.visits == 1:
        episode = _visit(scenario, scenario.user, scenario.seed)
        return ScenarioResult(scenario, episode, tuple(check(scenario.expect, episode)))
    person = scenario.domain.user_info(scenario.user).name
    with tempfile.TemporaryDirectory(prefix="tamp-profiles-") as folder:
        store = ProfileStore(Path(folder))
        episodes = []
        for visit in range(scenario.visits):
            episode = _visit(scenario, recall(store, person, scenario.domain, scenario.user), scenario.seed + visit)
            remember(store, person, scenario.domain, episode.user, episode.policy)
            episodes.append(episode)
    failures = check(scenario.expect, episodes[-1])
    if scenario.expect_first is not None:
        failures += [f"first visit: {f}" for f in check(scenario.expect_first, episodes[0])]
    return ScenarioResult(scenario, episodes[-1], tuple(failures))


def _visit(scenario: Scenario, user: Any, seed: int) -> Episode:
    world = open_world(scenario.domain, WorldConfig(scenario.world, user, np.random.default_rng(seed), scenario.events))
    try:
        return run_episode(scenario.domain, user, world, max_steps=scenario.max_steps,
                           max_replans=scenario.max_replans, adapt=scenario.adapt)
    finally:
        world.close()


def check(expect: dict, episode: Episode) -> list[str]:
    """Every expectation that does not hold, in words."""
    failures = []
    actions = [line.step.action for line in episode.lines]
    speeds = [line.step.speed for line in episode.lines if line.step.speed]
    informs = [line for line in episode.lines if line.step.motion and line.step.utterance]
    goal = expect.get("goal")
    if goal == "reached" and not episode.succeeded:
        failures.append(f"goal not reached: {episode.status.value} ({episode.reason})")
    if goal == "not_reached" and episode.succeeded:
        failures.append("goal reached but the scenario expects it not to be")
    if "status" in expect and episode.status.value != expect["status"]:
        failures.append(f"status is '{episode.status.value}', expected '{expect['status']}'")
    if "reason_contains" in expect and str(expect["reason_contains"]) not in episode.reason:
        failures.append(f"reason '{episode.reason}' does not contain '{expect['reason_contains']}'")
    have = Counter(actions)
    for name, count in Counter(map(str, expect.get("actions_include", []))).items():
        if have[name] < count:
            failures.append(f"expected {name} at least {count} time(s), got {have[name]}")
    for name in expect.get("actions_exclude", []):
        if have[name]:
            failures.append(f"expected no {name}, got {have[name]}")
    happened = {name for line in episode.lines if line.outcome for name in line.outcome.split(" | ")}
    for name in expect.get("outcomes_include", []):
        if name not in happened:
            failures.append(f"outcome {name} never observed (observed {sorted(happened)})")
    allowed = set(map(str, expect.get("speeds", [])))
    if allowed and not set(speeds) <= allowed:
        failures.append(f"speeds used {sorted(set(speeds))}, expected only {sorted(allowed)}")
    for speed in expect.get("speeds_include", []):
        if speed not in speeds:
            failures.append(f"speed {speed} never used (used {sorted(set(speeds))})")
    if expect.get("informs") == "present" and not informs:
        failures.append("expected the robot to inform before a motion, it never did")
    if expect.get("informs") == "absent" and informs:
        failures.append(f"expected no informs, got {len(informs)}")
    updates = sum(1 for line in episode.lines if line.user_update)
    counts = (("replans", episode.replans), ("steps", episode.steps), ("user_updates", updates),
              ("preempted", episode.count(StepStatus.PREEMPTED)), ("failed_steps", episode.count(StepStatus.FAILED)))
    for key, value in counts:
        bounds = expect.get(key, {})
        if "min" in bounds and value < bounds["min"]:
            failures.append(f"{key} = {value}, expected at least {bounds['min']}")
        if "max" in bounds and value > bounds["max"]:
            failures.append(f"{key} = {value}, expected at most {bounds['max']}")
    return failures


def find_scenarios(paths: list[str | Path]) -> list[Path]:
    """Scenario files under the given files or folders (default: every domains/*/scenarios/*.yaml)."""
    found: list[Path] = []
    for raw in paths:
        p = Path(raw)
        if p.is_file() and p.name == "domain.yaml":  # a domain: run its scenarios
            found.extend(sorted((p.parent / "scenarios").glob("*.yaml")))
        elif p.is_file():
            found.append(p)
        elif p.is_dir():
            found.extend(sorted(p.glob("**/scenarios/*.yaml")) or sorted(p.glob("*.yaml")))
        else:
            raise InputError.at(p, None, None, "no such scenario file or folder", "check the path")
    return found
