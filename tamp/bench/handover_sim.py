"""The pybullet part of ``tamp bench handover``: the policies learned in the kinematic sweep handed over on
the robot (Robot.follow under the safety monitor) for every scenario and subject, and, in the full run, one
complete learning session in pybullet through the executive."""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

import numpy as np

from ..executive import run_seeded
from ..sdk import Step, StepStatus, WorldConfig
from ..policy_search.users import condition_of
from ..worlds import open_world


def replay(domain, users: dict, runs, seed: int = 0) -> dict:
    """One evaluation handover per (scenario, subject) with the mean policy each kinematic run learned."""
    from ..policy_search.domain import ACTION, encode

    rows, t0 = [], time.process_time()
    for label, name, s, run in runs:
        if s != seed:
            continue
        session = run.session
        base, posture, sling = label.split("/")
        user = replace(users[name], condition=condition_of(posture == "standing", sling == "sling", base == "mobile"))
        world = open_world(domain, WorldConfig("sim", user, np.random.default_rng(seed + 500)))
        try:
            state = world.observe().state
            theta = session.condition(session.mean(), np.array(state.hand), state.person_x)
            result = world.execute(Step(ACTION, encode("evaluate", np.round(theta, 6)), motion=True))
        finally:
            world.close()
        m = dict(result.motion)
        rows.append({"scenario": label, "subject": name, "status": result.status.value,
                     "final_distance": m.get("final_distance"), "true_distance": m.get("true_distance"),
                     "taken": m.get("taken"), "violations": m.get("violations"),
                     "kinematic_final_distance": round(run.evaluation[-1].final_distance, 4), "reason": result.reason})
    return {**summarise(rows), "cpu_seconds": round(time.process_time() - t0, 1), "rows": rows}


def violations_of(status: str, motion_violations) -> int:
    """Safety violations of one rollout. A rollout the monitor stopped is at least one violation: its stats
    list what was violated (a completed rollout records a count)."""
    if isinstance(motion_violations, (list, tuple)):
        n = len(motion_violations)
    else:
        n = int(motion_violations or 0)
    return max(n, 1) if status == StepStatus.STOPPED.value else n


def summarise(rows: list[dict]) -> dict:
    """The replay's figures over its rows; violations over every row, stopped rollouts included."""
    ok = [r for r in rows if r["status"] == StepStatus.SUCCEEDED.value]
    return {"handovers": len(rows), "succeeded": len(ok), "taken": sum(1 for r in ok if r["taken"]),
            "stopped": sum(1 for r in rows if r["status"] == StepStatus.STOPPED.value),
            "failed": sum(1 for r in rows if r["status"] == StepStatus.FAILED.value),
            "median_final_distance": round(statistics.median(r["final_distance"] for r in ok), 4) if ok else None,
            "median_kinematic_final_distance": round(statistics.median(r["kinematic_final_distance"] for r in rows), 4),
            "violations": int(sum(violations_of(r["status"], r["violations"]) for r in rows))}


def learn_in_sim(domain, user, seed: int = 0) -> dict:
    """A whole learning session (the paper's schedule) in pybullet through the executive."""
    t0 = time.process_time()
    episode = run_seeded(domain, user, "sim", seed)
    finals = [line.result.motion for line in episode.lines if line.result.motion]
    per_it, k = [], 0
    L = domain.spec.learning
    sizes = [L.first_rollouts] + [L.rollouts] * (L.iterations - 1)
    for size in sizes:
        chunk = [f["final_distance"] for f in finals[k:k + size] if "final_distance" in f]
        if chunk:
            per_it.append(round(statistics.median(chunk), 4))
        k += size
    return {"condition": user.condition.label, "subject": user.subject.name, "status": episode.status.value,
            "reason": episode.reason, "steps": episode.steps,
            "median_rollout_distance_per_iteration": per_it,
            "evaluation": finals[-1] if finals else None,
            "violations": int(sum(violations_of(line.result.status.value, (line.result.motion or {}).get("violations"))
                                  for line in episode.lines)),
            "stopped_or_failed": sum(1 for line in episode.lines if line.result.status in (StepStatus.STOPPED, StepStatus.FAILED)),
            "cpu_seconds": round(time.process_time() - t0, 1)}
