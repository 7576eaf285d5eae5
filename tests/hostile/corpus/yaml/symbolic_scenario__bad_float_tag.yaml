name: experiment 1 - the shoe is pulled off after fitting; re-grasp and refit
description: >
  Seed 002 section VI-A. The person removes the fitted shoe after the robot lets go. The foot is
  still close, so the planner re-grasps the shoe from the foot and inserts it again.
domain: ../domain.yaml
user: ../users/default.yaml
world: symbolic
seed: 3
events:
  - after: release_shoe
    set:
      - not fitted(shoe, right_foot)
expect:
  goal: reached
  actions_include: [grasp_shoe, grasp_shoe, insert_shoe, insert_shoe, release_shoe, release_shoe]
  actions_exclude: [ask_foot_back]
  outcomes_include: [pulled_off]        # the policy anticipated this outcome: no replan needed
  replans: {max: 4}
  steps: {max: 14}
zz_float: !!float x
