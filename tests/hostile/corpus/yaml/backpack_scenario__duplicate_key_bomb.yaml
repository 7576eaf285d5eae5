name: cooperative person gets the strap on in at most 5 actions
domain: ../domain.yaml
user: ../users/cooperative.yaml
world: symbolic
slow: true   # runs the trained backpack policy: on a clean clone that is ~75 s of training (stage 3 in pybullet)
seed: 1
events:
  - after: start
    set: {x: 0.25, y: -0.15, elevation: 85, swing: 15, flexion: 15}   # too close and too far right
expect: {goal: reached, actions_include: [execute], steps: {max: 5}}
name: again
