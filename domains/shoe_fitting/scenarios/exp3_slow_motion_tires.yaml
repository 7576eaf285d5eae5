name: experiment 3 - slow motion tires the person; quicker after replanning
description: >
  Seed 002 section VI-C, the other case. The cautious person asked for slow motions but lowers the
  foot twice during slow insertions; the model moves to medium speed and the task completes.
domain: ../domain.yaml
user: ../users/cautious.yaml
world: symbolic
seed: 8
events:
  - after: insert_shoe
    nth: 1
    set:
      - not fitted(shoe, right_foot)
      - not reachable(right_foot)
      - not near(right_foot)
  - after: insert_shoe
    nth: 2
    set:
      - not fitted(shoe, right_foot)
      - not reachable(right_foot)
      - not near(right_foot)
expect:
  goal: reached
  speeds_include: [slow, medium]
  user_updates: {min: 1, max: 2}
  actions_include: [ask_foot_back, ask_foot_back]
