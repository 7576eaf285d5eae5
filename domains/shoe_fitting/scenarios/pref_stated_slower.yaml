name: the person asks for slower motions; the user model changes and the robot replans
domain: ../domain.yaml
user: ../users/default.yaml
world: symbolic
seed: 14
events:
  - after: grasp_shoe
    user: {speed: slow}
expect:
  goal: reached
  speeds_include: [medium, slow]
  user_updates: {min: 1, max: 1}
  replans: {min: 1}
