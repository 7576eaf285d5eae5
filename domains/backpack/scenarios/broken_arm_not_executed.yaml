name: broken-arm person (cannot raise the arm) is not given a strap motion predicted to fail
domain: ../domain.yaml
user: ../users/broken_arm.yaml
world: symbolic
seed: 3
events:
  - after: start
    set: {x: 0.7, y: 0.1, elevation: 10, swing: 15, flexion: 15}   # arm down, too far away
# the strap primitive is taught with the arm raised (as in the paper); with the arm hanging it is rarely
# feasible in pybullet and the classifier predicts failure, so the robot keeps asking and never executes
expect: {goal: not_reached, actions_exclude: [execute], steps: {max: 10}}
