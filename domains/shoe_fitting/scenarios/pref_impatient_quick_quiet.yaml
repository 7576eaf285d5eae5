name: preferences - the impatient user gets quick, uninformed motions
domain: ../domain.yaml
user: ../users/impatient.yaml
world: symbolic
seed: 11
expect:
  goal: reached
  speeds: [quick]
  informs: absent
  steps: {max: 8}
