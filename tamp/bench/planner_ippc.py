"""IPPC problems as tamp YAML, written from the competitions' published domain definitions.

:func:`triangle_tireworld` is the IPPC 2008 triangle-tireworld (Little & Thiebaux 2007): a car
drives from the triangle's corner ``l-1-1`` to ``l-1-n`` (n = 2k + 1 for problem pk) along one-way
roads; every move flats the tyre with probability 0.5, and a flat tyre is changed only with a spare
loaded where one lies. The short path along the first row has no spares; the safe path runs along
the triangle's other two sides. PPDDL's ``(:goal-reward 100)`` has no counterpart here (the tamp
objective reaches the goal first, then minimises the number of actions; the policy is the same).
"""

from __future__ import annotations

import resource
import tempfile
import time
from pathlib import Path

HEADER = """\
# IPPC 2008 triangle-tireworld, problem p{k:02d} ({n} x {n} triangle), written by
# tamp.bench.planner_ippc.triangle_tireworld({k}) from the competition's domain and problem generator.
domain: triangle_tireworld_p{k:02d}
kind: symbolic
types: [location]
objects:
  location: [{objects}]
predicates:
  vehicle-at: [location]
  spare-in: [location]
  road: [location, location]
  not-flattire: []
  hasspare: []
actions:
  move-car:
    params: {{from: location, to: location}}
    speech: "driving from {{from}} to {{to}}"
    pre:
      - vehicle-at(from)
      - road(from, to)
      - not-flattire
    outcomes:
      - {{name: flat, p: 0.5, add: [vehicle-at(to)], del: [vehicle-at(from), not-flattire]}}
      - {{name: intact, p: rest, add: [vehicle-at(to)], del: [vehicle-at(from)]}}
    reward: -1
  loadtire:
    params: {{loc: location}}
    speech: "loading the spare at {{loc}}"
    pre:
      - vehicle-at(loc)
      - spare-in(loc)
    outcomes:
      - {{name: loaded, p: 1, add: [hasspare], del: [spare-in(loc)]}}
    reward: -1
  changetire:
    speech: "changing the tyre"
    pre:
      - hasspare
    outcomes:
      - {{name: changed, p: 1, add: [not-flattire], del: [hasspare]}}
    reward: -1
init:
"""


def _loc(i: int, j: int) -> str:
    return f"l-{i}-{j}"


def triangle_layout(k: int) -> tuple[int, list[tuple[str, str]], list[str]]:
    """(n, roads, spares) of triangle-tireworld problem ``k``: row i holds l-i-1 .. l-i-(n+1-i)."""
    if k < 1:
        raise ValueError("triangle-tireworld problems start at p01")
    n = 2 * k + 1
    roads: list[tuple[str, str]] = []
    spares: list[str] = []
    for i in range(1, n + 1):
        last = n - i  # the last column a road leaves from in row i
        if i % 2:  # odd rows: a road along the row, and links to the row below from every column
            roads += [(_loc(i, j), _loc(i, j + 1)) for j in range(1, last + 1)]
            if i < n:
                roads += [(_loc(i, j), _loc(i + 1, j)) for j in range(1, last + 1)]
            if i > 1:
                spares += sorted({_loc(i, 1), _loc(i, n + 1 - i)})
        else:  # even rows: spares everywhere; links back up, and down from odd columns only
            spares += [_loc(i, j) for j in range(1, n + 2 - i)]
            roads += [(_loc(i, j), _loc(i - 1, j + 1)) for j in range(1, last + 2)]
            roads += [(_loc(i, j), _loc(i + 1, j)) for j in range(1, last + 1, 2)]
            roads += [(_loc(i + 1, j), _loc(i, j + 1)) for j in range(1, last + 1, 2)]
    return n, roads, spares


def triangle_tireworld(k: int) -> str:
    """The YAML text of triangle-tireworld problem ``k`` (p01 .. p10 in the competition)."""
    n, roads, spares = triangle_layout(k)
    objects = ", ".join(_loc(i, j) for i in range(1, n + 1) for j in range(1, n + 1))
    init = ["vehicle-at(l-1-1)", "not-flattire"]
    init += [f"road({a}, {b})" for a, b in roads] + [f"spare-in({s})" for s in spares]
    lines = [HEADER.format(k=k, n=n, objects=objects)]
    lines += [f'  - "{atom}"\n' for atom in init]
    lines.append(f"goal:\n  - vehicle-at(l-1-{n})\n")
    return "".join(lines)


def triangle_problem_pddl(k: int) -> str:
    """Problem ``k`` in the competition's PPDDL (for the importer), the same layout as :func:`triangle_tireworld`."""
    n, roads, spares = triangle_layout(k)
    objects = " ".join(_loc(i, j) for i in range(1, n + 1) for j in range(1, n + 1))
    init = "(vehicle-at l-1-1)" + "".join(f"(road {a} {b})" for a, b in roads)
    init += "".join(f"(spare-in {s})" for s in spares) + "(not-flattire)"
    return (f"(define (problem triangle-tire-{k}) (:domain triangle-tire)\n (:objects {objects} - location)\n"
            f" (:init {init})\n (:goal (vehicle-at l-1-{n})) (:goal-reward 100) (:metric maximize (reward)))\n")


# ----------------------------------------------------------------------------- the ippc block of `tamp bench planner`

PPDDL = Path(__file__).resolve().parents[2] / "tests" / "symbolic" / "ppddl" / "ippc"
VI_MAX_STATES = 1_000_000  # the baseline enumerates at most this many states (p04: 843,098; p05: about 20 M)
VI_CPU_SECONDS = 300.0
LONG_SIZES = (15, 20, 25, 30, 40, 50, 60, 70, 80, 90, 100)
METHODS = ("search", "lrtdp")  # ILAO* and LRTDP, both with h_max (admissible: optimal)


def _imported(domain_file: Path, problem_text: str, name: str):
    """An IPPC problem through tamp's PPDDL importer, loaded as a tamp domain."""
    import yaml

    from ..symbolic.loader import load_symbolic
    from ..symbolic.ppddl.reader import read_ppddl
    from ..yamlsource import load_text

    with tempfile.TemporaryDirectory() as tmp:
        problem = Path(tmp) / f"{name}.pddl"
        problem.write_text(problem_text)
        text = yaml.safe_dump(read_ppddl(domain_file, problem), sort_keys=False)
    source = Path(tmp) / f"{name}.yaml"
    return load_symbolic(load_text(text, source), source)[0]


def _solve(domain, method: str, budget) -> dict:
    """One solve from scratch (grounding included) in CPU seconds, with its status and figures."""
    from ..symbolic.model import UserModel
    from ..symbolic.planner import SymbolicPlanner

    user = UserModel("default", domain.speed.levels[len(domain.speed.levels) // 2], domain.verbosity.levels[0])
    t0 = time.process_time()
    result = SymbolicPlanner(domain, user, method).solve(domain.init, budget)
    row = {"status": result.status.value, "cpu_seconds": round(time.process_time() - t0, 3),
           "expanded": result.stats.states_expanded}
    if result.policy is not None:
        row.update(value=result.stats.value, goal_probability=result.stats.goal_probability,
                   policy_states=len(result.policy.reachable))
    else:
        row["reason"] = result.reason
    return row


def _peak_mb() -> float:
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1)


def _row(name: str, domain, search_budget, vi: bool, skip: dict[str, str] | None = None) -> dict:
    """``skip``: methods not run (a reason each), e.g. those that failed on a smaller problem."""
    from ..sdk import Budget

    row: dict = {"problem": name}
    for method in METHODS:
        if skip and method in skip:
            row[method] = {"status": "not run", "reason": skip[method]}
        else:
            row[method] = _solve(domain, method, search_budget)
    search = row["search"]
    row["peak_rss_mb_after_search"] = _peak_mb()
    if vi:
        base = _solve(domain, "vi", Budget(seconds=10 * VI_CPU_SECONDS, max_states=VI_MAX_STATES,
                                           cpu_seconds=VI_CPU_SECONDS))
        row["vi"] = base
        if base["status"] == "solved":
            row["reachable_states"] = base["expanded"]
            row["abs_value_difference"] = abs(base["value"] - search.get("value", float("nan")))
            row["abs_value_difference_lrtdp"] = abs(base["value"] - row["lrtdp"].get("value", float("nan")))
            row["goal_probability_equal_1e-6"] = abs(base["goal_probability"] - search.get("goal_probability", -1)) <= 1e-6
            row["time_ratio_vi_over_search"] = round(base["cpu_seconds"] / max(search["cpu_seconds"], 1e-6), 2)
        else:
            row["reachable_states"] = f"> {VI_MAX_STATES}" if base["status"] == "state limit" else None
    return row


def _largest(rows: list[dict], cpu: float, method: str = "search") -> str | None:
    solved = [r for r in rows if method in r and r[method]["status"] == "solved" and r[method]["cpu_seconds"] <= cpu]
    return solved[-1]["problem"] if solved else None


def ippc(quick: bool = False, long: bool = False) -> dict:
    """Heuristic search (ILAO*, h_max, relevance-reduced states) against value iteration over the
    enumerated MDP, on IPPC problems imported from PPDDL; triangle-tireworld by size."""
    from ..sdk import Budget

    tri_domain = PPDDL / "triangle-tireworld" / "domain.pddl"
    sizes = (1, 2, 3) if quick else tuple(range(1, 11))
    budget = Budget(seconds=6000.0, max_states=5_000_000, cpu_seconds=60.0)
    triangle = []
    for k in sizes:
        domain = _imported(tri_domain, triangle_problem_pddl(k), f"p{k:02d}")
        triangle.append(_row(f"p{k:02d}", domain, budget, vi=k <= (3 if quick else 5)))
    others = []
    for folder in sorted(p for p in PPDDL.iterdir() if p.is_dir() and p.name != "triangle-tireworld"):
        for problem in sorted(folder.glob("p*.pddl")):
            domain = _imported(folder / "domain.pddl", problem.read_text(), problem.stem)
            others.append(_row(f"{folder.name}/{problem.stem}", domain, budget, vi=True))
    out = {"baseline": f"value iteration over the enumerated reachable MDP (same process, at most {VI_MAX_STATES} "
                       f"states and {VI_CPU_SECONDS:g} CPU-s)",
           "search": "ILAO* with h_max over relevance-reduced states; CPU seconds include grounding",
           "lrtdp": "labelled RTDP on the same graph, heuristic and reduction (seeded trials)",
           "triangle_tireworld": triangle, "other_problems": others,
           "largest_triangle_solved_in_60_cpu_s": _largest(triangle, 60.0),
           "largest_triangle_solved_in_60_cpu_s_lrtdp": _largest(triangle, 60.0, "lrtdp")}
    if long:
        long_budget = Budget(seconds=6000.0, max_states=50_000_000, cpu_seconds=600.0)
        beyond: list[dict] = []
        failed: dict[str, str] = {}  # a method that ran out of budget on a size is not run on larger ones
        for k in LONG_SIZES:
            domain = _imported(tri_domain, triangle_problem_pddl(k), f"p{k:02d}")
            beyond.append(_row(f"p{k:02d}", domain, long_budget, vi=False, skip=failed))
            failed.update({m: f"{beyond[-1][m]['status']} on p{k:02d}" for m in METHODS
                           if m not in failed and beyond[-1][m]["status"] != "solved"})
            if len(failed) == len(METHODS):
                break
        out["triangle_tireworld_beyond_p10"] = beyond
        for m in METHODS:
            tail = "" if m == "search" else f"_{m}"
            out[f"largest_triangle_solved_in_60_cpu_s{tail}"] = _largest(triangle + beyond, 60.0, m)
            out[f"largest_triangle_solved_in_600_cpu_s{tail}"] = _largest(triangle + beyond, 600.0, m)
    return out
