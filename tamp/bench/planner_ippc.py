"""IPPC problems as tamp YAML, written from the competitions' published domain definitions.

:func:`triangle_tireworld` is the IPPC 2008 triangle-tireworld (Little & Thiebaux 2007): a car
drives from the triangle's corner ``l-1-1`` to ``l-1-n`` (n = 2k + 1 for problem pk) along one-way
roads; every move flats the tyre with probability 0.5, and a flat tyre is changed only with a spare
loaded where one lies. The short path along the first row has no spares; the safe path runs along
the triangle's other two sides. PPDDL's ``(:goal-reward 100)`` has no counterpart here (the tamp
objective reaches the goal first, then minimises the number of actions; the policy is the same).
"""

from __future__ import annotations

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
