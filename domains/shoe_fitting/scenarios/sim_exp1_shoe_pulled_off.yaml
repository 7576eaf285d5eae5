name: sim - experiment 1 - the shoe is pulled off after fitting; re-grasp from the foot and refit
description: >
  Seed 002 section VI-A in the pybullet world. After the release the person pushes the shoe half
  off the toes; the robot grasps it where it hangs on the foot and fits it again.
domain: ../domain.yaml
user: ../users/default.yaml
world: sim
seed: 3
events:
  - after: release_shoe
    set:
      - not fitted(shoe, right_foot)
expect:
  goal: reached
  actions_include: [grasp_shoe, grasp_shoe, insert_shoe, insert_shoe, release_shoe, release_shoe]
  actions_exclude: [ask_foot_back]
  steps: {max: 14}
