name: the person keeps ending up too close; the robot tries other requests and never runs a strap motion it predicts to fail
domain: ../domain.yaml
user: ../users/cooperative.yaml
world: symbolic
seed: 1
events:
  - after: start
    set: {x: 0.25, y: -0.15, elevation: 85, swing: 15, flexion: 15}
  - after: move_forward
    set: {x: 0.2}                 # every time, the person ends up close to the robot again
expect: {goal: not_reached, actions_include: [move_forward, move_forward], actions_exclude: [execute], steps: {max: 10}}
