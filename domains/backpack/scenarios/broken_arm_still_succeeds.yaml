name: broken-arm person (cannot raise the arm) still gets the strap on
domain: ../domain.yaml
user: ../users/broken_arm.yaml
world: symbolic
seed: 3
events:
  - after: start
    set: {x: 0.7, y: 0.1, elevation: 10, swing: 15, flexion: 15}   # arm down, too far away
expect: {goal: reached, actions_include: [execute], steps: {max: 10}}
