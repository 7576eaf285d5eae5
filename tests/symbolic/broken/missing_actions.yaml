# expect: no 'actions:' section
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
init: [near(right_foot)]
goal:
  - fitted(shoe, right_foot)
