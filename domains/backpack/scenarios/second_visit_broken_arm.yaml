name: the broken-arm person comes back; the policy continues from the weights refined on the first visit
domain: ../domain.yaml
user: ../users/broken_arm.yaml
world: symbolic
slow: true   # runs the trained backpack policy (~75 s of training on a clean clone)
known_failure: "issue 14: at the seed-0 start (x 0.22, y -0.03; p = 0.44 last session, 0.33 with this session's policy) executing is the lower expected cost: the classifier gives the nearest hanging-arm island (one or two steps forward) only p = 0.6-0.7, because in pybullet hanging-arm feasibility is fragmented by IK failures at the first waypoint and elbow flips (open)"
seed: 0
visits: 2
expect_first:
  goal: reached
expect:
  goal: reached
  steps: {max: 10}
