# expect: has nested outcomes, so its p: cannot be rest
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
      - {p: 0.5, add: [held(x)]}
      - p: rest
        outcomes:
          - {p: 1, del: [clear(x)]}
init: [clear(a), clear(b)]
goal:
  - held(a)

