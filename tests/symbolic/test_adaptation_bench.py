"""The adaptation block of tamp bench planner, on one series per person."""

from tamp.bench import adaptation
from tamp.kinds import load_domain


def test_bayes_and_heuristic_arms_run_side_by_side_for_people_unlike_the_prior():
    result = adaptation._compare(load_domain(adaptation.SHOE), range(1))
    assert len(result) == len(adaptation.CASES)
    for row in result.values():
        assert max(row["prior"], key=row["prior"].get) != row["true_speed"]
        for arm in ("bayes", "heuristic"):
            assert row[arm]["goal_rate"] > 0.9
            assert row[arm]["median_total_reward"] < 0  # every step costs
        assert isinstance(row["bayes_no_worse"], bool)
