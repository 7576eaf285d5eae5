name: colours grouped together (our own profile)
domain: ../domain.yaml
user: ../users/colour_groups.yaml
world: symbolic
seed: 4
events: []
expect:
  goal: reached
  actions_include: [place]
  steps: {max: 20}
  replans: {max: 0}
