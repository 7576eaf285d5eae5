name: sim - experiment 2 - the foot is taken away after the approach; ask for it and resume
description: Seed 002 section VI-B in the pybullet world. The person retracts the foot; the robot asks for it back.
domain: ../domain.yaml
user: ../users/default.yaml
world: sim
seed: 5
events:
  - after: approach_foot
    set:
      - not reachable(right_foot)
      - not near(right_foot)
expect:
  goal: reached
  actions_include: [ask_foot_back, insert_shoe, release_shoe]
  steps: {max: 14}
