name: preferences - the cautious user gets slow motions, each announced
domain: ../domain.yaml
user: ../users/cautious.yaml
world: symbolic
seed: 12
expect:
  goal: reached
  speeds: [slow]
  informs: present
  steps: {max: 8}
