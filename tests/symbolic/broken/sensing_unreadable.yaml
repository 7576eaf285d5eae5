# expect: cannot read the sensing test
domain: mini
kind: symbolic
types: [shoe, foot]
objects: {shoe: [shoe], foot: [right_foot]}
predicates: {grasped: [shoe], near: [foot], fitted: [shoe, foot]}
preferences:
  speed: {levels: [slow, medium, quick], penalty: 3}
  verbosity: {levels: [informative, quiet], penalty: 2}
primitives:
  grasp: {demos: demos/grasp, model: tp-hsmm, states: 6}
  fit: {demos: demos/fit, model: tp-hsmm, states: 6}
actions:
  grasp:
    params: {s: shoe}
    primitive: {name: grasp, frames: {target: s}}
    inform: "I take the shoe."
    pre:
      - not grasped(s)
    outcomes:
      - {name: ok, p: {slow: 0.95, medium: 0.9, quick: 0.8}, add: [grasped(s)]}
      - {name: missed, p: rest}
    reward: -1
  fit:
    params: {s: shoe, f: foot}
    primitive: {name: fit, frames: {target: f}}
    pre:
      - grasped(s)
    outcomes:
      - name: fitted
        p: 0.9
        add:
          - fitted(s, f)
      - {name: moved, p: 0.1, del: [near(f)], person: retract_foot}
  ask:
    params: {f: foot}
    speech: "Could you move your foot, please?"
    pre: [not near(f)]
    outcomes:
      - {name: complied, p: 0.8, add: [near(f)]}
      - {name: ignored, p: rest}
init: [near(right_foot)]
sensing:
  near(f): the gripper is near f
goal:
  - fitted(shoe, right_foot)
