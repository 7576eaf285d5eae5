"""``tamp plan`` output that stays proportional to the policy: an id table of states, and a summary.

Each state is written once, as an id into ``states``; the atoms every listed state shares (static
atoms such as a road map, and whatever the policy never changes) are written once under
``static``, and each state lists only the others. Outcomes name their successor by id.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from .sdk import PolicyRow


def policy_json(table: list[PolicyRow]) -> dict[str, Any]:
    """``{"static": [...], "states": [[...], ...], "policy": [...]}`` for a tabulated policy."""
    every = [row.state for row in table] + [o.state for row in table for o in row.outcomes]
    shared = set(every[0]).intersection(*every[1:]) if every else set()
    ids: dict[tuple[str, ...], int] = {}

    def sid(state: tuple[str, ...]) -> int:
        return ids.setdefault(state, len(ids))

    rows = []
    for row in table:
        rows.append({"state": sid(row.state), "goal": row.goal, "step": row.step.to_json() if row.step else None,
                     "value": row.value, "goal_probability": row.goal_probability,
                     "expected_steps": row.expected_steps,
                     "outcomes": [{"name": o.name, "p": o.probability, "why": o.why, "next": sid(o.state)}
                                  for o in row.outcomes]})
    return {"static": sorted(shared), "states": [[a for a in st if a not in shared] for st in ids], "policy": rows}


def policy_summary(table: list[PolicyRow]) -> dict[str, Any]:
    """Counts for a policy too large to read: states, goal states, dead ends, steps per action."""
    decided = [row for row in table if row.step is not None]
    return {"states": len(table), "goal_states": sum(row.goal for row in table),
            "states_without_step": sum(1 for row in table if row.step is None and not row.goal),
            "steps_by_action": dict(Counter(row.step.action for row in decided).most_common())}


def summary_lines(summary: dict[str, Any]) -> list[str]:
    actions = ", ".join(f"{name} {n}" for name, n in summary["steps_by_action"].items()) or "none"
    return [f"{summary['states']} states in the policy: {summary['goal_states']} goal, "
            f"{summary['states_without_step']} without a step (dead ends or not yet planned)",
            f"steps by action: {actions}"]
