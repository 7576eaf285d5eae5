# expect: a division by zero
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
      - {p: 1/0, add: [held(x)]}
      - {p: rest}
init: [clear(a), clear(b)]
goal:
  - held(a)

