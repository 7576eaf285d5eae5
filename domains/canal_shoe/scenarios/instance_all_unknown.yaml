name: Canal's instance - every preference unknown, no informs, both shoes in 9 steps
description: >
  Canal's shipped instance leaves every preference at its unknown value. His reward then gives +10
  for grasping at any speed and -1 for an inform, so the optimum (64) is the 8 motions and the goal
  step, with no inform and every motion at the "unknown" speed (nominal timing).
domain: ../domain.yaml
user: ../users/canal_instance.yaml
world: symbolic
seed: 0
expect:
  goal: reached
  steps: {min: 9, max: 9}
  speeds: [tl_unknown]
  actions_include: [grasp_shoe, approach_top, insert_straight, release_simple, grasp_shoe, approach_top, insert_straight, release_simple, finish]
