name: experiment 2 - the foot moves during the insertion; ask the person to keep still
description: Seed 002 section VI-B. The insertion fails because the foot moves; the robot asks, then retries.
domain: ../domain.yaml
user: ../users/default.yaml
world: symbolic
seed: 6
events:
  - after: insert_shoe
    set:
      - not fitted(shoe, right_foot)
      - not still(right_foot)
expect:
  goal: reached
  actions_include: [ask_keep_still, insert_shoe, insert_shoe]
  outcomes_include: [foot_moved]        # the policy anticipated this outcome: no replan needed
  replans: {max: 4}
  steps: {max: 12}
