# Every construct of the logic layer in one small domain: a type hierarchy, forall / exists / if-then
# conditions, conditional and universal effects, nested outcomes, fractions, outcome rewards,
# plain actions and invariants.
domain: depot
kind: symbolic
types:
  - place
  - vehicle
  - truck: vehicle
  - van: vehicle
objects: {place: [depot, shop], truck: [t1], van: [v1]}
predicates:
  at: [vehicle, place]
  loaded: [vehicle]
  delivered: [vehicle]
  open: [place]
  alarm: []
actions:
  open_shop:
    plain: true
    pre: [not open(shop)]
    outcomes:
      - {p: 1, add: [open(shop)]}
    reward: -1
  load:
    plain: true
    params: {v: vehicle}
    pre:
      - at(v, depot)
      - not loaded(v)
      - not delivered(v)
    outcomes:
      - p: 3/4
        add: [loaded(v)]
      - {p: rest}
    reward: -1
  drive:
    plain: true
    params: {v: vehicle, from: place, to: place}
    pre:
      - at(v, from)
      - from != to
      - {if: [loaded(v)], then: [open(to)]}
    outcomes:
      - p: 0.9
        add: ["at(v, to)"]
        del: ["at(v, from)"]
        when:
          - if: [loaded(v), to == shop]
            add: [delivered(v)]
            del: [loaded(v)]
      - name: breakdown
        p: 0.1
        outcomes:
          - {name: towed, p: 1/2, add: ["at(v, depot)"], del: ["at(v, from)"], reward: -4}
          - {name: stuck, p: rest, add: [alarm]}
    reward: -2
  reset_alarm:
    plain: true
    pre: [alarm]
    outcomes:
      - p: 1
        del: [alarm]
        when:
          - forall: {w: vehicle}
            if: [not delivered(w)]
            add: ["at(w, depot)"]
            del: ["at(w, shop)", loaded(w)]
    reward: -3
init: ["at(t1, depot)", "at(v1, depot)"]
goal:
  - forall: {w: vehicle}
    holds: [delivered(w)]
invariants:
  - forall: {w: vehicle}
    holds:
      - exists: {x: place}
        holds: ["at(w, x)"]
  - if: [delivered(t1)]
    then: [not loaded(t1)]
