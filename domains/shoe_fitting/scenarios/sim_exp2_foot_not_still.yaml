name: sim - experiment 2 - the foot slips out during the insertion; ask the person to keep still
description: Seed 002 section VI-B in the pybullet world. The foot moves out of the held shoe and keeps fidgeting.
domain: ../domain.yaml
user: ../users/default.yaml
world: sim
seed: 6
events:
  - after: insert_shoe
    set:
      - not fitted(shoe, right_foot)
      - not still(right_foot)
expect:
  goal: reached
  actions_include: [ask_keep_still, insert_shoe, insert_shoe]
  steps: {max: 14}
