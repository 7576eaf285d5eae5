name: a person who wants to be informed - seven informs, the goal on the 16th step
description: >
  ip_always pays +15 per inform, but an inform is a step of its own and at most one fits between two
  motions: 8 motions, 7 informs and the goal step fill the 16-step horizon (informing before all 8
  motions would lose the goal reward of 50).
domain: ../domain.yaml
user: ../users/default.yaml
world: symbolic
seed: 0
expect:
  goal: reached
  steps: {min: 16, max: 16}
  speeds: [med]
  actions_include: [inform, inform, inform, inform, inform, inform, inform, finish]
