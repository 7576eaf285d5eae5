name: sim - preferences - the cautious user gets slow, announced motions
domain: ../domain.yaml
user: ../users/cautious.yaml
world: sim
seed: 12
expect:
  goal: reached
  speeds: [slow]
  informs: present
  steps: {max: 8}
