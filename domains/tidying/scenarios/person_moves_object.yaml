name: a person moves a tidied object back mid-plan; the robot replans and still tidies
domain: ../domain.yaml
user: ../users/top_right.yaml
world: symbolic
seed: 3
events:
  - after: place                      # right after the robot's first placement
    move: {pink_block: [0, 0]}
expect:
  goal: reached
  actions_include: [pick, place]
  steps: {max: 30}
  replans: {min: 1, max: 3}
