person: noisy
description: Complies less often, with uneven steps and a wandering direction.
compliance: 0.8
sway: 0.02
start: {x: [0.20, 0.75], y: [-0.05, 0.90], raised: 0.3}   # robot base frame; the raised-arm strap motion is feasible for y in about [0.2, 0.75]
requests:
  move_forward: {step: 0.15, noise: 0.06, direction_noise: 20}
  move_backward: {step: 0.10, noise: 0.05, direction_noise: 20}
  move_left: {step: 0.14, noise: 0.06, direction_noise: 20}
  move_right: {step: 0.14, noise: 0.06, direction_noise: 20}
  raise_right_arm: {step: 78, noise: 12}
