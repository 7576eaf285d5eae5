"""The shoe sim world executes its primitives as learned: a foot that moves mid-motion is followed by
regenerating the primitive, and the dynamics mode (motors, constraints) reaches the goal too."""

from pathlib import Path

import numpy as np
import pytest

SHOE_DIR = Path(__file__).resolve().parents[2] / "domains" / "shoe_fitting"
pytestmark = pytest.mark.sim


def test_a_foot_moved_half_way_through_the_insertion_is_reached(shoe_domain):
    from tamp.bench.moving_foot import moved_foot

    r = moved_foot(shoe_domain, shoe_domain.default_user(), "insert_shoe")
    assert r["status"] == "succeeded" and r["foot_moved_m"] == pytest.approx(0.05, abs=1e-3)
    assert r["regenerations"] >= 1 and r["jerk_violations"] == 0 and r["safety_violations"] == 0
    assert r["final_position_error_m"] < 0.01 and r["final_heading_error_deg"] < 5.0
    # from the last re-evaluation (the foot at rest) on, the executed path is the primitive generated anew there
    assert r["last_regeneration_after_foot_rest_s"] >= 0.0 and r["replanned_rmse_from_last_regeneration_m"] < 0.01


def test_a_dynamics_episode_reaches_the_goal_tracking_within_a_centimetre(shoe_domain):
    from tamp.executive import run_episode
    from tamp.sdk import WorldConfig
    from tamp.symbolic.worlds.sim import SimWorld

    user = shoe_domain.default_user()
    world = SimWorld(shoe_domain.model, WorldConfig("sim", user, np.random.default_rng(1), dynamics=True))
    try:
        ep = run_episode(shoe_domain, user, world)
    finally:
        world.close()
    assert ep.succeeded, ep.reason
    motions = [l.result.motion for l in ep.lines if "tracking_rmse_m" in l.result.motion]
    assert motions and max(m["tracking_rmse_m"] for m in motions) < 0.01
    assert all(not m["violations"] for m in motions)



def test_tamp_run_dynamics_runs_the_sim_world_with_motors(capsys):
    from tamp.cli import main

    assert main(["run", str(SHOE_DIR / "domain.yaml"), "--world", "sim", "--dynamics", "--seed", "1", "--json"]) == 0
    assert "tracking_rmse_m" in capsys.readouterr().out
