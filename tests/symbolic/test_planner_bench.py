"""The planner-core benchmark in quick mode: exact against VI, and search expands far fewer states."""

from tamp.bench.planner_core import run


def test_quick_planner_core_benchmark_is_exact_and_search_expands_fewer_states():
    result = run(quick=True)
    ex = result["exactness"]
    assert ex["random_domains"] >= 200 and ex["max_abs_error"] < 1e-6
    assert all(err < 1e-6 for err in ex["shipped"].values())
    rows = result["scale"]
    assert all(r["abs_value_difference"] < 1e-6 for r in rows)
    largest = max(rows, key=lambda r: r["reachable_states"])
    assert largest["reachable_states"] > 10_000 and largest["expansion_ratio"] >= 10
