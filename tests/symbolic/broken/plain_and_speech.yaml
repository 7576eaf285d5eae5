# expect: is plain: true but also has speech:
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
    speech: "I take it."
    outcomes:
      - {p: 1, add: [held(x)]}
init: [clear(a), clear(b)]
goal:
  - held(a)

