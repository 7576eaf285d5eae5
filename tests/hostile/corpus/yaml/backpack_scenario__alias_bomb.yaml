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
b0: &b0 [x, x, x, x, x, x, x, x, x]
b1: &b1 [*b0, *b0, *b0, *b0, *b0, *b0, *b0, *b0, *b0]
b2: &b2 [*b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1]
b3: &b3 [*b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2]
b4: &b4 [*b3, *b3, *b3, *b3, *b3, *b3, *b3, *b3, *b3]
b5: &b5 [*b4, *b4, *b4, *b4, *b4, *b4, *b4, *b4, *b4]
b6: &b6 [*b5, *b5, *b5, *b5, *b5, *b5, *b5, *b5, *b5]
b7: &b7 [*b6, *b6, *b6, *b6, *b6, *b6, *b6, *b6, *b6]
b8: &b8 [*b7, *b7, *b7, *b7, *b7, *b7, *b7, *b7, *b7]
