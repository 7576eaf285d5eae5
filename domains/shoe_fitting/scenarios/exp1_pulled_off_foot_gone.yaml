name: experiment 1 - the shoe is pulled off and the foot moved away; re-grasp, ask, approach again
description: >
  Seed 002 section VI-A, second branch: after the shoe is pulled off the person also moved the foot
  away, so the robot takes the shoe back, asks for the foot and approaches it again.
domain: ../domain.yaml
user: ../users/default.yaml
world: symbolic
seed: 4
events:
  - after: release_shoe
    set:
      - not fitted(shoe, right_foot)
      - not reachable(right_foot)
      - not near(right_foot)
expect:
  goal: reached
  actions_include: [grasp_shoe, grasp_shoe, ask_foot_back, approach_foot, approach_foot]
  replans: {min: 1, max: 5}
  steps: {max: 18}
