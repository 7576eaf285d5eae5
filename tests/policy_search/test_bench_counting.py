"""How ``tamp bench handover`` counts the pybullet replay: a rollout the safety monitor stopped is a violation."""

from __future__ import annotations

from tamp.bench.handover_sim import summarise, violations_of


def _row(status: str, violations, distance=0.05, taken=True) -> dict:
    return {"scenario": "fixed/standing/no-sling", "subject": "subject1", "status": status,
            "final_distance": distance, "true_distance": distance, "taken": taken, "violations": violations,
            "kinematic_final_distance": 0.04, "reason": ""}


def test_a_stopped_rollout_is_a_violation():
    stopped_stats = ["joint 3 acceleration 12.1 > 10.0"]  # what a stopped rollout's stats hold
    rows = [_row("succeeded", 0), _row("succeeded", 0),
            _row("stopped", stopped_stats, None, None), _row("stopped", [], None, None), _row("failed", None, None, None)]
    s = summarise(rows)
    assert s["violations"] == 2  # the old count (completed rollouts only) said 0
    assert (s["handovers"], s["succeeded"], s["stopped"], s["failed"], s["taken"]) == (5, 2, 2, 1, 2)


def test_completed_rollouts_count_what_they_recorded():
    assert violations_of("succeeded", 3) == 3
    assert violations_of("succeeded", None) == 0
    assert violations_of("stopped", ["a", "b"]) == 2
    assert violations_of("failed", None) == 0  # IK failed: nothing moved
