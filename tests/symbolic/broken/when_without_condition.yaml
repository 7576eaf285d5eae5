# expect: has neither if: nor forall:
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
      - p: 1
        when:
          - {add: [held(x)]}
init: [clear(a), clear(b)]
goal:
  - held(a)

