# IPPC 2008 triangle-tireworld, problem p03 (7 x 7 triangle), written by
# tamp.bench.planner_ippc.triangle_tireworld(3) from the competition's domain and problem generator.
domain: triangle_tireworld_p03
kind: symbolic
types: [location]
objects:
  location: [l-1-1, l-1-2, l-1-3, l-1-4, l-1-5, l-1-6, l-1-7, l-2-1, l-2-2, l-2-3, l-2-4, l-2-5, l-2-6, l-2-7, l-3-1, l-3-2, l-3-3, l-3-4, l-3-5, l-3-6, l-3-7, l-4-1, l-4-2, l-4-3, l-4-4, l-4-5, l-4-6, l-4-7, l-5-1, l-5-2, l-5-3, l-5-4, l-5-5, l-5-6, l-5-7, l-6-1, l-6-2, l-6-3, l-6-4, l-6-5, l-6-6, l-6-7, l-7-1, l-7-2, l-7-3, l-7-4, l-7-5, l-7-6, l-7-7]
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
  - "road(l-1-3, l-1-4)"
  - "road(l-1-4, l-1-5)"
  - "road(l-1-5, l-1-6)"
  - "road(l-1-6, l-1-7)"
  - "road(l-1-1, l-2-1)"
  - "road(l-1-2, l-2-2)"
  - "road(l-1-3, l-2-3)"
  - "road(l-1-4, l-2-4)"
  - "road(l-1-5, l-2-5)"
  - "road(l-1-6, l-2-6)"
  - "road(l-2-1, l-1-2)"
  - "road(l-2-2, l-1-3)"
  - "road(l-2-3, l-1-4)"
  - "road(l-2-4, l-1-5)"
  - "road(l-2-5, l-1-6)"
  - "road(l-2-6, l-1-7)"
  - "road(l-2-1, l-3-1)"
  - "road(l-2-3, l-3-3)"
  - "road(l-2-5, l-3-5)"
  - "road(l-3-1, l-2-2)"
  - "road(l-3-3, l-2-4)"
  - "road(l-3-5, l-2-6)"
  - "road(l-3-1, l-3-2)"
  - "road(l-3-2, l-3-3)"
  - "road(l-3-3, l-3-4)"
  - "road(l-3-4, l-3-5)"
  - "road(l-3-1, l-4-1)"
  - "road(l-3-2, l-4-2)"
  - "road(l-3-3, l-4-3)"
  - "road(l-3-4, l-4-4)"
  - "road(l-4-1, l-3-2)"
  - "road(l-4-2, l-3-3)"
  - "road(l-4-3, l-3-4)"
  - "road(l-4-4, l-3-5)"
  - "road(l-4-1, l-5-1)"
  - "road(l-4-3, l-5-3)"
  - "road(l-5-1, l-4-2)"
  - "road(l-5-3, l-4-4)"
  - "road(l-5-1, l-5-2)"
  - "road(l-5-2, l-5-3)"
  - "road(l-5-1, l-6-1)"
  - "road(l-5-2, l-6-2)"
  - "road(l-6-1, l-5-2)"
  - "road(l-6-2, l-5-3)"
  - "road(l-6-1, l-7-1)"
  - "road(l-7-1, l-6-2)"
  - "spare-in(l-2-1)"
  - "spare-in(l-2-2)"
  - "spare-in(l-2-3)"
  - "spare-in(l-2-4)"
  - "spare-in(l-2-5)"
  - "spare-in(l-2-6)"
  - "spare-in(l-3-1)"
  - "spare-in(l-3-5)"
  - "spare-in(l-4-1)"
  - "spare-in(l-4-2)"
  - "spare-in(l-4-3)"
  - "spare-in(l-4-4)"
  - "spare-in(l-5-1)"
  - "spare-in(l-5-3)"
  - "spare-in(l-6-1)"
  - "spare-in(l-6-2)"
  - "spare-in(l-7-1)"
goal:
  - vehicle-at(l-1-7)
