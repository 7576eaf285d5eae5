name: blue together, yellow beside it (our inter-class profile)
domain: ../domain.yaml
user: ../users/yellow_beside_blue.yaml
world: symbolic
seed: 5
events: []
expect:
  goal: reached
  actions_include: [place]
  steps: {max: 24}
  replans: {max: 0}
