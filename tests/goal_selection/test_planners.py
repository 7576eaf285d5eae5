import numpy as np

from tamp.goal_selection.annealing import AnnealConfig, anneal, exhaustive, random_placements
from tamp.goal_selection.features import feature_map
from tamp.goal_selection.plan import assign, expand, relocations, rollout
from tamp.goal_selection.profile import Dataset, fit_profile
from tamp.goal_selection.restricted import (astar, bfs_depth, feature_intervals, restricted_plan, tidy_level,
                                           value_upper_bound)
from tamp.goal_selection.model import TidyState


def corner_profile(scene, rng):
    """Good: every object on the two right-most columns of the top row; bad: random placements."""
    fmap = feature_map(scene)
    g = scene.grid
    good = [(g.cell(3, 2), g.cell(2, 2), g.cell(3, 1)), (g.cell(3, 1), g.cell(3, 2), g.cell(2, 2))]
    bad = random_placements(rng, g.free_cells(), 3, 30)
    x = fmap(np.vstack([np.array(good), bad]))
    y = np.r_[np.ones(len(good)), np.zeros(len(bad))]
    return fit_profile(Dataset(x, y), fmap.names)


def test_annealing_reaches_the_exhaustive_optimum_on_a_small_grid(small_scene, rng):
    prof = corner_profile(small_scene, rng)
    fmap = feature_map(small_scene)
    free = small_scene.grid.free_cells()
    best, n = exhaustive(prof, fmap, free, 3)
    found, _ = anneal(prof, fmap, free, 3, np.random.default_rng(1), AnnealConfig(restarts=8, iterations=300))
    assert n == 12 * 11 * 10
    assert found.value >= 0.99 * best.value


def test_annealing_is_deterministic_for_a_seed(small_scene, rng):
    prof = corner_profile(small_scene, rng)
    fmap = feature_map(small_scene)
    free = small_scene.grid.free_cells()
    a = anneal(prof, fmap, free, 3, np.random.default_rng(5), AnnealConfig(restarts=4, iterations=50))
    b = anneal(prof, fmap, free, 3, np.random.default_rng(5), AnnealConfig(restarts=4, iterations=50))
    assert a == b


def test_value_upper_bound_holds_for_every_placement_with_the_object_fixed(small_scene, rng):
    prof = corner_profile(small_scene, rng)
    fmap = feature_map(small_scene)
    ub = value_upper_bound(prof, feature_intervals(small_scene, fmap))  # (objects, cells)
    allp = np.array([p for p in np.ndindex(12, 12, 12) if len(set(p)) == 3])
    v = prof.value(fmap(allp))
    for o in range(3):
        for c in range(12):
            mask = allp[:, o] == c
            assert v[mask].max() <= ub[o, c] + 1e-9


def test_astar_path_is_as_short_as_breadth_first_search(small_scene, rng):
    prof = corner_profile(small_scene, rng)
    fmap = feature_map(small_scene)
    g = small_scene.grid
    best, _ = exhaustive(prof, fmap, g.free_cells(), 3)
    tau = 0.95 * best.value
    for start in [(g.cell(0, 0), g.cell(1, 0), g.cell(0, 1)), (g.cell(3, 2), g.cell(0, 0), g.cell(1, 1))]:
        res = astar(prof, small_scene, fmap, start, tau)
        depth, _ = bfs_depth(prof, small_scene, fmap, start, tau)
        assert res.found and len(res.path) == depth
        assert prof.value(fmap(np.array([res.cells])))[0] >= tau


def test_restricted_planner_alone_reaches_near_the_exhaustive_optimum(small_scene, rng):
    prof = corner_profile(small_scene, rng)
    fmap = feature_map(small_scene)
    g = small_scene.grid
    best, _ = exhaustive(prof, fmap, g.free_cells(), 3)
    for start in [(g.cell(0, 0), g.cell(1, 0), g.cell(0, 1)), (g.cell(3, 2), g.cell(0, 0), g.cell(1, 1))]:
        plan = restricted_plan(prof, small_scene, fmap, start)
        assert plan.search.found and plan.search.value >= plan.tau >= 0.9 * best.value
        assert plan.tau <= 0.98 * tidy_level(prof) + 1e-12  # the goal test comes from the profile
        cells = list(start)
        for o, c in plan.search.path:  # the path is a sequence of legal relocations
            assert c not in cells
            cells[o] = c
        assert tuple(cells) == plan.search.cells


def test_plan_steps_reach_the_goal_through_a_swap(small_scene):
    g = small_scene.grid
    a, b, c = g.cell(0, 0), g.cell(3, 2), g.cell(1, 1)
    state = TidyState((a, b, c), g.cell(2, 0))
    goal = (b, a, c)  # pink and blue_block swap places: a cycle
    moves = relocations(small_scene, state.cells, goal)
    steps = expand(small_scene, state, moves)
    final = rollout(small_scene, state, steps)[-1]
    assert final.cells == goal and final.held == ()
    assert len(moves) == 3  # one object parks on a spare cell


def test_assignment_keeps_objects_of_a_class_that_already_stand_on_a_goal_cell(small_scene):
    g = small_scene.grid
    cells = (g.cell(0, 0), g.cell(3, 2), g.cell(1, 1))
    goal = (g.cell(0, 0), g.cell(2, 2), g.cell(3, 2))  # blue goal cells {x2y2, x3y2}: blue_block may stay
    assert assign(small_scene, cells, goal) == (g.cell(0, 0), g.cell(3, 2), g.cell(2, 2))


def test_capacity_two_picks_two_objects_before_placing(small_scene):
    from dataclasses import replace
    scene = replace(small_scene, capacity=2)
    g = scene.grid
    state = TidyState((g.cell(0, 0), g.cell(1, 0), g.cell(2, 0)), g.cell(0, 0))
    goal = (g.cell(0, 2), g.cell(1, 2), g.cell(2, 0))
    steps = expand(scene, state, relocations(scene, state.cells, goal))
    actions = [s.action for s in steps if s.action != "move"]
    assert actions == ["pick", "pick", "place", "place"]
    assert rollout(scene, state, steps)[-1].cells == goal


def test_pair_bound_holds_for_every_placement_with_two_objects_fixed(small_scene, rng):
    from tamp.goal_selection.restricted import pair_allowed
    prof = corner_profile(small_scene, rng)
    fmap = feature_map(small_scene)
    allp = np.array([p for p in np.ndindex(12, 12, 12) if len(set(p)) == 3])
    v = prof.value(fmap(allp))
    tau = 0.9 * v.max()
    ok = pair_allowed(prof, fmap, 0, 2, tau)
    good = allp[v >= tau]
    assert len(good) > 0 and all(ok[a, c] for a, _, c in good)
    assert not ok.all()  # the bound does prune something


def test_heuristic_never_exceeds_the_breadth_first_distance(small_scene, rng):
    from tamp.goal_selection.restricted import _heuristic, feature_intervals, value_upper_bound
    prof = corner_profile(small_scene, rng)
    fmap = feature_map(small_scene)
    best, _ = exhaustive(prof, fmap, small_scene.grid.free_cells(), 3)
    tau = 0.95 * best.value
    allowed = value_upper_bound(prof, feature_intervals(small_scene, fmap)) >= tau
    h = _heuristic(prof, fmap, allowed, tau, 3)
    starts = random_placements(np.random.default_rng(3), small_scene.grid.free_cells(), 3, 12)
    hs = h(starts)
    for s, hv in zip(starts, hs):
        depth, _ = bfs_depth(prof, small_scene, fmap, tuple(int(c) for c in s), tau)
        assert hv <= depth
    assert hs.max() > 0


def test_tie_break_never_gives_up_more_than_its_tolerance_of_v(small_scene, rng):
    prof = corner_profile(small_scene, rng)
    fmap = feature_map(small_scene)
    free = small_scene.grid.free_cells()
    best, _ = exhaustive(prof, fmap, free, 3)
    for seed in range(4):
        cfg = AnnealConfig(restarts=8, iterations=200, tie_tolerance=0.05)
        found, _ = anneal(prof, fmap, free, 3, np.random.default_rng(seed), cfg)
        assert found.value >= best.value - 0.05 - 1e-12
        strict, _ = anneal(prof, fmap, free, 3, np.random.default_rng(seed), AnnealConfig(restarts=8, iterations=200,
                                                                                       tie_tolerance=0.0))
        assert strict.value >= 0.99 * best.value


def test_tie_break_prefers_the_state_closest_to_a_tidy_example_among_equal_values():
    from tamp.goal_selection.annealing import _lexicographic
    v = np.array([0.80, 0.8005, 0.70, 0.7999])
    s = np.array([-3.0, -2.0, 0.0, -1.0])  # minus distance to the nearest tidy example
    assert _lexicographic(v, s, 1e-3) == 3  # closest inside the V band, never the far-better-closeness 0.70
    assert _lexicographic(v, s, 0.0) == 1  # no tolerance: plain argmax V


def test_polish_neighbours_are_every_single_relocation_or_swap(small_scene):
    from tamp.goal_selection.annealing import _neighbours
    free = small_scene.grid.free_cells()
    p = np.array([0, 5, 7])
    q = _neighbours(p, free)
    assert len(q) == 3 * (len(free) - 1)
    assert all(len(set(row)) == 3 and (row != p).sum() in (1, 2) for row in q.tolist())
