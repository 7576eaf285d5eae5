"""The preference-aware probabilistic planner of ``kind: symbolic`` (paper 002, section III).

``SymbolicPlanner(domain, user).solve(state)`` returns a :class:`tamp.sdk.PlanResult` (status and
policy; a budget overrun is a status); ``compute(state)`` returns the :class:`SymbolicPolicy` itself
and raises :class:`PlanningBudgetExceeded`. The policy maximises
the expected total reward of eq. (1) until the goal, with ``domain.dead_end_penalty`` for not
reaching it (see :mod:`tamp.symbolic.mdp` for the exact objective).

Method choice (``method="auto"``): enumerate the reachable MDP from the state; if it has at most
``AUTO_VI_MAX_STATES`` states solve it exactly by value iteration, otherwise run ILAO* with the
admissible h_max heuristic (which only touches the states the optimal policy can reach, and
states it must rule out). Once an enumeration has overflowed, later auto solves on the same
grounding go straight to search (replans stay cheap). ``method="lrtdp"`` runs labelled RTDP
(:mod:`tamp.symbolic.lrtdp`) on the same graph machinery and heuristic instead of ILAO*. Grounding happens once per planner (again only when a state brings
static atoms or atoms the grounding has never seen); value tables and search graphs persist
across solves, so a replan reuses everything computed before.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

from ..sdk import Budget, Planner, PlanResult, PlanStats, PlanStatus
from .grounding import Grounding, ground, static_predicates
from .bellman import TIE, policy_values
from .clock import Deadline
from .heuristic import HEURISTICS, HMax
from .lrtdp import LRTDPGraph
from .mdp import GroundMDP
from .model import Atom, SymbolicDomain, UserModel
from .policy import SymbolicPolicy
from .relevance import Relevance
from .search import SearchGraph
from .vi import StateLimit, ValueTable, enumerate_space, value_iteration

log = logging.getLogger(__name__)

AUTO_VI_MAX_STATES = 5_000
METHODS = ("auto", "vi", "search", "lrtdp")


class PlanningBudgetExceeded(RuntimeError):
    """A solve ran out of time or states before converging; ``status`` says which, and ``policy`` is
    the best policy found so far (heuristic search) with its bounds in ``policy.stats``, or None."""

    def __init__(self, message: str, status: PlanStatus, policy: SymbolicPolicy | None = None):
        super().__init__(message)
        self.status = status
        self.policy = policy


def auto_method(reachable_states: int | None) -> str:
    """The rule of ``method="auto"``: VI when the enumerated reachable space is at most
    ``AUTO_VI_MAX_STATES`` states, heuristic search when it is larger (None: enumeration stopped at the cap)."""
    return "vi" if reachable_states is not None and reachable_states <= AUTO_VI_MAX_STATES else "search"


@dataclass
class _Context:
    """Everything computed for one grounding (one set of static atoms)."""

    grounding: Grounding
    mdp: GroundMDP
    tables: list[ValueTable] = field(default_factory=list)
    graphs: dict[tuple[str, str], SearchGraph] = field(default_factory=dict)  # by (method, heuristic)
    too_big_for_vi: bool = False  # an auto enumeration overflowed: later auto solves go straight to search
    heuristics: dict[str, HMax] = field(default_factory=dict)
    _relevance: Relevance | None = None

    def search_graph(self, method: str = "search", heuristic: str = "hmax") -> SearchGraph:
        graph = self.graphs.get((method, heuristic))
        if graph is None:
            h = self._heuristic(heuristic)
            bound = None if h.admissible else self._heuristic("hmax")
            rel = self.relevance()
            graph = (LRTDPGraph if method == "lrtdp" else SearchGraph)(self.mdp, h, rel.reduce, bound, rel.reduce_many)
            self.graphs[(method, heuristic)] = graph
        return graph

    def _heuristic(self, name: str) -> HMax:
        h = self.heuristics.get(name)
        if h is None:
            h = self.heuristics[name] = HEURISTICS[name](self.mdp)
        return h

    def relevance(self) -> Relevance:
        if self._relevance is None:
            self._relevance = Relevance(self.grounding)
        return self._relevance


class SymbolicPlanner(Planner):
    """Plans for one domain and one user model."""

    def __init__(self, domain: SymbolicDomain, user: UserModel, method: str = "auto"):
        if method not in METHODS:
            raise ValueError(f"unknown method '{method}': use one of {', '.join(METHODS)}")
        self.domain, self.user, self.method = domain, user, method
        self._contexts: list[_Context] = []
        self._context_for(domain.init)

    def _context_for(self, state: frozenset[Atom]) -> tuple[_Context, int]:
        for ctx in self._contexts:
            mask = ctx.grounding.try_mask(state)
            if mask is not None:
                return ctx, mask
        static_preds = static_predicates(self.domain)
        # seeding with the initial fluents too keeps one grounding valid for states of either origin
        seed = frozenset(state) | {a for a in self.domain.init if a.predicate not in static_preds}
        g = ground(self.domain, seed)
        ctx = _Context(g, GroundMDP(g, self.user))
        self._contexts.append(ctx)
        log.debug("grounded for a new state: %d atoms, %d actions", len(g.atoms), len(g.actions))
        return ctx, g.mask(state)

    def solve(self, state: frozenset[Atom], budget: Budget | None = None) -> PlanResult:
        """Solve from ``state``: SOLVED, UNSOLVABLE (goal probability 0), TIMEOUT or STATE_LIMIT."""
        t0 = time.perf_counter()
        try:
            policy = self.compute(state, budget)
        except PlanningBudgetExceeded as exc:
            if exc.policy is not None:
                return PlanResult(exc.status, exc.policy.stats, exc.policy, str(exc))
            stats = PlanStats(time.perf_counter() - t0, 0, float("nan"), 0.0, float("nan"), self.method)
            return PlanResult(exc.status, stats, None, str(exc))
        if policy.stats.goal_probability <= 0.0:
            return PlanResult(PlanStatus.UNSOLVABLE, policy.stats, policy,
                              "no sequence of actions can reach the goal from this state")
        return PlanResult(PlanStatus.SOLVED, policy.stats, policy)

    def compute(self, state: frozenset[Atom], budget: Budget | None = None) -> SymbolicPolicy:
        """A policy from ``state``. ``stats.states_expanded`` counts this solve's new work: states
        enumerated for VI (0 when an earlier table already covers ``state``) or states expanded by
        search. Raises :class:`PlanningBudgetExceeded` when ``budget`` runs out (with the best policy
        found when the search had one). ``budget.method``, when given, overrides the planner's method."""
        t0 = time.perf_counter()
        budget = budget or Budget()
        deadline = Deadline(budget)
        ctx, mask = self._context_for(frozenset(state))
        method = budget.method or self.method
        if method not in METHODS:
            raise ValueError(f"unknown method '{method}': use one of {', '.join(METHODS)}")
        try:
            if method == "vi" or method == "auto":
                table = next((t for t in ctx.tables if t.covers(mask)), None)
                new = 0
                if table is None and not (method == "auto" and ctx.too_big_for_vi):
                    cap = budget.max_states if method == "vi" else min(budget.max_states, AUTO_VI_MAX_STATES)
                    try:
                        space = enumerate_space(ctx.mdp, mask, cap, deadline)
                    except StateLimit:
                        if method == "vi":
                            raise
                        space, ctx.too_big_for_vi = None, True
                    if space is not None:
                        values, _ = value_iteration(space, ctx.mdp.penalty, deadline=deadline)
                        table = ValueTable(ctx.mdp, space, values)
                        ctx.tables.append(table)
                        new = len(space.states)
                if table is not None:
                    method = "vi"
                    policy = SymbolicPolicy(ctx.grounding, ctx.mdp, mask, table.greedy, table.value, table.covers)
                    return policy.finish(t0, new, method)
                method = auto_method(None)
            heuristic = budget.heuristic or "hmax"
            if heuristic not in HEURISTICS:
                raise ValueError(f"unknown heuristic '{heuristic}': use one of {', '.join(HEURISTICS)}")
            graph = ctx.search_graph(method, heuristic)
            before = graph.expanded
            try:
                graph.solve(mask, deadline=deadline, max_states=budget.max_states)
            except (StateLimit, TimeoutError) as exc:
                best = _best_so_far(ctx, graph, mask, t0, graph.expanded - before)
                raise _exceeded(exc, budget, best) from exc
            # values are exact on the greedy solution graph only, so that is what the policy covers
            policy = SymbolicPolicy(ctx.grounding, ctx.mdp, mask, graph.greedy, graph.value, None, graph.reduce)
            return policy.finish(t0, graph.expanded - before, method if heuristic == "hmax" else f"{method} ({heuristic})")
        except (StateLimit, TimeoutError) as exc:
            raise _exceeded(exc, budget, None) from exc


def _exceeded(exc: Exception, budget: Budget, best: SymbolicPolicy | None) -> PlanningBudgetExceeded:
    status = PlanStatus.STATE_LIMIT if isinstance(exc, StateLimit) else PlanStatus.TIMEOUT
    reason = f"{exc} (budget: {budget.max_states} states)" if status is PlanStatus.STATE_LIMIT else str(exc)
    if best is not None:
        st = best.stats
        reason += (f"; best policy so far: value in [{st.value_lower:.4g}, {st.value_upper:.4g}], "
                   f"goal probability >= {st.goal_probability:.4g}")
    return PlanningBudgetExceeded(reason, status, best)


def _best_so_far(ctx: _Context, graph: SearchGraph, mask: int, t0: float, expanded: int) -> SymbolicPolicy:
    """The best policy of an unfinished search, judged as a user would judge it: by what it surely gets,
    its exact value when it gives up wherever it has no decision (a lower bound on the optimum; the
    search's value at the start, or h there, is the upper bound). Two candidates: the greedy policy the
    search steers by (optimistic values, towards unexplored states, where the executive replans) and the
    best policy within the explored graph (:meth:`SearchGraph.safe_rows`). The second wins only when its
    lower bound is higher; where it would give up but the first goes on, it asks for a replan instead.
    The values the policy reports per state are its evaluated ones."""
    def step_of(greedy):
        def step(s: int):
            if not graph.settled(s):
                return None
            c, trans = greedy(s)
            return None if c is None else (c.reward, trans)
        return step

    start = graph.reduce(mask)
    penalty = ctx.mdp.penalty
    steer = graph.greedy
    values = policy_values(start, step_of(steer), ctx.mdp.is_goal, penalty)
    greedy, settled = steer, graph.settled
    safe = graph.safe_rows()

    def safe_greedy(s: int):
        return graph.greedy(s, safe)

    safe_values = policy_values(start, step_of(safe_greedy), ctx.mdp.is_goal, penalty)
    # the bounds count a policy worse than giving up at once as giving up (always possible), so a safe
    # policy that would only give up sooner never replaces one that explores
    lower, safe_lower = max(-penalty, values[start]), max(-penalty, safe_values[start])
    if safe_lower > lower + TIE * max(1.0, abs(lower)):
        greedy, values, lower = safe_greedy, safe_values, safe_lower
        settled = lambda s: graph.settled(s) and (safe_greedy(s)[0] is not None or steer(s)[0] is None)  # noqa: E731
    upper = max(lower, graph.upper_bound(start))
    policy = SymbolicPolicy(ctx.grounding, ctx.mdp, mask, greedy, lambda s: values.get(s, -penalty), None,
                            graph.reduce, settled)
    method = "lrtdp" if isinstance(graph, LRTDPGraph) else "search"
    return policy.finish(t0, expanded, f"{method} (unfinished)", (lower, upper))
