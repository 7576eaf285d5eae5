name: preferences - the default user gets medium speed and informs
domain: ../domain.yaml
user: ../users/default.yaml
world: symbolic
seed: 13
expect:
  goal: reached
  speeds: [medium]
  informs: present
  replans: {max: 0}
