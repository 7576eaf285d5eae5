name: dead end - the person never puts the foot back; stop within budget with a reason
domain: ../domain.yaml
user: users/never_complies.yaml
world: symbolic
seed: 15
events:
  - after: approach_foot
    set:
      - not reachable(right_foot)
expect:
  goal: not_reached
  status: no progress
  reason_contains: does not respond
  steps: {max: 15}
