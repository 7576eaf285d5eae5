name: sim - experiment 3 - quick approaches scare the person; the robot slows down
description: >
  Seed 002 section VI-C in the pybullet world. This person asked for quick motions but pulls the
  foot back when the arm approaches quickly (a reflex once the moving arm is near the body). After
  two such reactions the executive adapts the user model to a slower speed and finishes.
domain: ../domain.yaml
user: users/scared_by_quick.yaml
world: sim
seed: 7
expect:
  goal: reached
  speeds_include: [quick, medium]
  user_updates: {min: 1}
  actions_include: [ask_foot_back, ask_foot_back]
