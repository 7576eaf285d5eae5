name: all objects to the top-right corner (paper profile a)
domain: ../domain.yaml
user: ../users/top_right.yaml
world: symbolic
seed: 1
events: []
expect:
  goal: reached
  actions_include: [move, pick, place]
  steps: {min: 12, max: 20}
  replans: {max: 0}
zz_bool: !!bool maybe
