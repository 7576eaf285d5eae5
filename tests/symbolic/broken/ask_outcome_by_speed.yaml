# expect: is not a motion, so the planner chooses no speed
domain: tiny_handover
kind: symbolic
description: hand a cup to a person who may not take it
types: [cup, person]
objects: {cup: [cup], person: [alice]}
predicates: {holding: [cup], offered: [cup, person], has: [person, cup]}
preferences:
  speed: {levels: [slow, medium, quick], penalty: 3}
  verbosity: {levels: [informative, quiet], penalty: 2}
actions:
  pick:
    params: {c: cup}
    primitive: {name: pick, frames: {target: c}}
    inform: "I am picking up the cup."
    pre: [not holding(c)]
    outcomes:
      - {name: picked, p: 1.0, add: [holding(c)]}
  offer:
    params: {c: cup, h: person}
    primitive: {name: offer, frames: {target: h}}
    inform: "Here is your cup."
    pre: [holding(c), "not offered(c, h)"]
    outcomes:
      - {name: offered, p: {slow: 0.95, medium: 0.9, quick: 0.8}, add: ["offered(c, h)"]}
      - {name: dropped, p: rest, del: [holding(c)], why: the cup slips, person: retract_foot}
  ask_take:
    params: {c: cup, h: person}
    speech: "Please take the {c}."
    pre: ["offered(c, h)"]
    outcomes:
      - {name: took, p: {slow: 0.7, medium: 0.7, quick: 0.7}, add: ["has(h, c)"], del: [holding(c), "offered(c, h)"]}
      - {name: ignored, p: rest}
init: []
goal:
  - has(alice, cup)
