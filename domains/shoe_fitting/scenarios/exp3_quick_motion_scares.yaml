name: experiment 3 - quick motion scares the person; slower after replanning
description: >
  Seed 002 section VI-C. The impatient person asked for quick motions, but pulls the foot back twice
  when the arm approaches quickly. The executive adapts the user model (quick -> medium), replans,
  and finishes at the slower speed.
domain: ../domain.yaml
user: ../users/impatient.yaml
world: symbolic
seed: 7
events:
  - {after: approach_foot, nth: 1, set: [not reachable(right_foot), not near(right_foot)]}
  - {after: approach_foot, nth: 2, set: [not reachable(right_foot), not near(right_foot)]}
expect:
  goal: reached
  speeds_include: [quick, medium]
  user_updates: {min: 1, max: 2}
  replans: {min: 1, max: 4}
  actions_include: [ask_foot_back, ask_foot_back]
