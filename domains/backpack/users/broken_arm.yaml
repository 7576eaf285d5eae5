person: broken_arm
description: Cannot raise the right arm (the paper's broken-arm case); otherwise cooperative.
compliance: 0.95
sway: 0.01
max_elevation: 20        # degrees: the arm stays down whatever is asked
costs: {raise_right_arm: 3}   # the limitation declared (the paper's rule of thumb): asking to raise it costs 3C
start: {x: [0.20, 0.75], y: [-0.05, 0.90], raised: 0.0}   # robot base frame; the hanging-arm strap motion is feasible (about half the time) for y in about [-0.05, 0.3]
requests:
  move_forward: {step: 0.12, noise: 0.03}
  move_backward: {step: 0.12, noise: 0.03}
  move_left: {step: 0.12, noise: 0.03}
  move_right: {step: 0.12, noise: 0.03}
  raise_right_arm: {step: 85, noise: 6}
