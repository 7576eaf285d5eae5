# expect: has the unknown type 'blok'
domain: mini
kind: symbolic
types: [block]
objects: {block: [a, b]}
predicates:
  clear: [block]
  held: [block]
actions:
  take:
    plain: true
    params: {x: block}
    pre: [clear(x)]
    outcomes:
      - {p: 1, add: [held(x)]}
init: [clear(a), clear(b)]
goal:
  - held(a)
invariants:
  - exists: {y: blok}
    holds: [clear(y)]
