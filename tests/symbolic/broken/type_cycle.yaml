# expect: is its own ancestor
domain: mini
kind: symbolic
types: [block, {thing: item}, {item: thing}]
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

