person: cooperative
description: Follows nearly every request with steps of about 12 cm and raises the arm to the side.
compliance: 0.95
sway: 0.01
start: {x: [0.20, 0.75], y: [-0.05, 0.90], raised: 0.3}   # robot base frame; the raised-arm strap motion is feasible for y in about [0.2, 0.75]
requests:
  move_forward: {step: 0.12, noise: 0.03}
  move_backward: {step: 0.12, noise: 0.03}
  move_left: {step: 0.12, noise: 0.03}
  move_right: {step: 0.12, noise: 0.03}
  raise_right_arm: {step: 85, noise: 6}     # degrees: the elevation the arm reaches
person: again
