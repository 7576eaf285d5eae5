"""Scripted scenario events for symbolic domains.

```yaml
events:
  - after: release_shoe        # an action name (fires after its first execution)
    nth: 1                     # optional: after the n-th execution (default 1)
    set:
      - not fitted(shoe, right_foot)
  - at_step: 3                 # or after step number N
    user: {speed: slow}        # the person tells the robot a new preference
  - during: approach_foot      # while the step runs, at a fraction of its nominal duration
    at: 0.5
    set: [not inside(right_foot, foot_area)]   # the person moves away mid-motion
  - {during: insert_shoe, at: 0.3, stop: true} # the person says "stop"
```
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import Collector
from ..errors import did_you_mean
from ..yamlsource import YList, YMap
from .conditions_parse import join_split_atoms, parse_literal
from .model import Atom, SymbolicDomain

_KEYS = ("after", "during", "at", "stop", "nth", "at_step", "set", "user")
PERSON_SAYS = "person says: "
PERSON_REACTS = "person: "  # a world's note of the reaction the person acted out (tamp.symbolic.worlds.sim_person too)


@dataclass(frozen=True)
class Event:
    after: str | None
    nth: int
    at_step: int | None
    add: frozenset[Atom]
    delete: frozenset[Atom]
    user: tuple[tuple[str, str], ...] = ()
    during: str | None = None  # fires while this action runs, once ``at`` of its nominal duration has passed
    at: float = 0.0
    stop: bool = False  # the person says "stop"

    def fires(self, action: str, executions: int, step_index: int) -> bool:
        """Due after a step: ``executions`` counts ``action`` including this step."""
        if self.during is not None:
            return False
        if self.at_step is not None:
            return step_index == self.at_step
        return action == self.after and executions == self.nth

    def fires_during(self, action: str, executions: int, progress: float) -> bool:
        """Due while a step runs: ``executions`` counts ``action`` including the running step."""
        return self.during == action and executions == self.nth and progress >= self.at

    def describe(self) -> list[str]:
        """Trace notes: the scripted change, and what the person says (read by the adapter)."""
        notes = []
        changes = [f"+{a}" for a in sorted(self.add)] + [f"-{a}" for a in sorted(self.delete)]
        if changes:
            notes.append("event: " + ", ".join(changes))
        notes += [f"{PERSON_SAYS}{key}={value}" for key, value in self.user]
        if self.stop:
            notes.append(f"{PERSON_SAYS}stop")
        return notes


def load_events(domain: SymbolicDomain, node: Any, source: Path) -> tuple[Event, ...]:
    """Validate and build the events of a scenario against ``domain``."""

    problems = Collector(source)
    if node is None:
        return ()
    if not isinstance(node, YList):
        problems.error(getattr(node, "pos", None), "events: must be a list of events", "write one '- after: ...' item per event")
        problems.raise_if_errors()
    actions = [a.name for a in domain.actions]
    events = []
    for index, item in enumerate(node):
        pos = node.where(index)
        if not isinstance(item, YMap):
            problems.error(pos, "each event must be a mapping", "write e.g. '- {after: release_shoe, set: [not fitted(shoe, right_foot)]}'")
            continue
        problems.unknown_keys(item, _KEYS, "an event")
        after, at_step, during = item.get("after"), item.get("at_step"), item.get("during")
        if sum(x is not None for x in (after, at_step, during)) != 1:
            problems.error(pos, "an event needs exactly one of 'after: <action>', 'during: <action>' or 'at_step: <n>'",
                           "add 'after: <action name>' (or 'during: <action>' with 'at: 0.5', or 'at_step: 3')")
        for key, name in (("after", after), ("during", during)):
            if name is not None and str(name) not in actions:
                problems.error(item.where(key), f"unknown action '{name}'{did_you_mean(name, actions)}",
                               f"use one of {', '.join(actions)}")
        at = item.get("at", 0.0)
        if "at" in item and during is None:
            problems.error(item.where("at"), "at: belongs to a 'during:' event", "add 'during: <action>' or drop at:")
        if isinstance(at, bool) or not isinstance(at, (int, float)) or not 0.0 <= at <= 1.0:
            problems.error(item.where("at"), "at: must be a fraction of the step between 0 and 1", "write e.g. 'at: 0.5'")
            at = 0.0
        stop = item.get("stop", False)
        if not isinstance(stop, bool):
            problems.error(item.where("stop"), "stop: must be true or false", "write 'stop: true'")
            stop = False
        if stop and during is None:
            problems.error(item.where("stop"), "stop: true belongs to a 'during:' event (the person stops a running step)",
                           "write '{during: <action>, at: 0.5, stop: true}'")
        nth = item.get("nth", 1)
        if not isinstance(nth, int) or isinstance(nth, bool) or nth < 1:
            problems.error(item.where("nth"), "nth: must be a whole number >= 1", "write e.g. 'nth: 2'")
            nth = 1
        if at_step is not None and (not isinstance(at_step, int) or isinstance(at_step, bool) or at_step < 1):
            problems.error(item.where("at_step"), "at_step: must be a whole number >= 1", "write e.g. 'at_step: 3'")
            at_step = None
        add, delete = set(), set()
        sets = item.get("set", YList())
        if not isinstance(sets, YList):
            problems.error(item.where("set"), "set: must be a list of atoms", "write e.g. 'set: [not fitted(shoe, right_foot)]' as a block list")
            sets = []
        for text, where in join_split_atoms(sets, problems, "set:"):
            literal = parse_literal(text, collector=problems, domain=domain, pos=where)
            if literal is not None:
                atom, positive = literal
                (add if positive else delete).add(atom)
        user = item.get("user", YMap())
        pairs = []
        if not isinstance(user, YMap):
            problems.error(item.where("user"), "user: must be a mapping such as {speed: slow}", "write 'user: {speed: slow}'")
        else:
            for key, value in user.items():
                levels = {"speed": domain.speed.levels, "verbosity": domain.verbosity.levels}.get(key)
                if levels is None:
                    problems.error(user.where_key(key), f"unknown user preference '{key}'", "use speed or verbosity")
                elif value not in levels:
                    problems.error(user.where(key), f"unknown {key} level '{value}'{did_you_mean(value, levels)}",
                                   f"use one of {', '.join(levels)}")
                else:
                    pairs.append((str(key), str(value)))
        events.append(Event(None if after is None else str(after), nth, at_step, frozenset(add), frozenset(delete), tuple(pairs),
                            None if during is None else str(during), float(at), bool(stop)))
    problems.raise_if_errors()
    return tuple(events)
