# IPPC 2008 triangle-tireworld, problem p01 (3 x 3 triangle), written by
# tamp.bench.planner_ippc.triangle_tireworld(1) from the competition's domain and problem generator.
domain: triangle_tireworld_p01
kind: symbolic
types: [location]
objects:
  location: [l-1-1, l-1-2, l-1-3, l-2-1, l-2-2, l-2-3, l-3-1, l-3-2, l-3-3]
predicates:
  vehicle-at: [location]
  spare-in: [location]
  road: [location, location]
  not-flattire: []
  hasspare: []
actions:
  move-car:
    params: {from: location, to: location}
    speech: "driving from {from} to {to}"
    pre:
      - vehicle-at(from)
      - road(from, to)
      - not-flattire
    outcomes:
      - {name: flat, p: 0.5, add: [vehicle-at(to)], del: [vehicle-at(from), not-flattire]}
      - {name: intact, p: rest, add: [vehicle-at(to)], del: [vehicle-at(from)]}
    reward: -1
  loadtire:
    params: {loc: location}
    speech: "loading the spare at {loc}"
    pre:
      - vehicle-at(loc)
      - spare-in(loc)
    outcomes:
      - {name: loaded, p: 1, add: [hasspare], del: [spare-in(loc)]}
    reward: -1
  changetire:
    speech: "changing the tyre"
    pre:
      - hasspare
    outcomes:
      - {name: changed, p: 1, add: [not-flattire], del: [hasspare]}
    reward: -1
init:
  - "vehicle-at(l-1-1)"
  - "not-flattire"
  - "road(l-1-1, l-1-2)"
  - "road(l-1-2, l-1-3)"
  - "road(l-1-1, l-2-1)"
  - "road(l-1-2, l-2-2)"
  - "road(l-2-1, l-1-2)"
  - "road(l-2-2, l-1-3)"
  - "road(l-2-1, l-3-1)"
  - "road(l-3-1, l-2-2)"
  - "spare-in(l-2-1)"
  - "spare-in(l-2-2)"
  - "spare-in(l-3-1)"
goal:
  - vehicle-at(l-1-3)
