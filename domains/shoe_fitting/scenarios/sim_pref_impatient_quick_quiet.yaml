name: sim - preferences - the impatient user gets quick, silent motions
domain: ../domain.yaml
user: ../users/impatient.yaml
world: sim
seed: 11
expect:
  goal: reached
  speeds: [quick]
  informs: absent
  steps: {max: 8}
