name: the broken-arm person comes back; the policy continues from the weights refined on the first visit
domain: ../domain.yaml
user: ../users/broken_arm.yaml
world: symbolic
slow: true   # runs the trained backpack policy (~75 s of training on a clean clone)
seed: 0
visits: 2
expect_first:
  goal: reached
expect:
  goal: reached
  steps: {max: 10}
