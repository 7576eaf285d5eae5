name: pink bottom-left, others top-right (paper profile b, Fig. 7)
domain: ../domain.yaml
user: ../users/pink_bottom_left.yaml
world: symbolic
seed: 2
events: []
expect:
  goal: reached
  actions_include: [pick, place]
  steps: {min: 12, max: 20}
  replans: {max: 0}
