generated_by: python -m tamp.request_mdp.datagen domains/backpack --seed 0
seed: 0
generated_at: '2026-12-14T18:22:23Z'
responses:
  file: responses.csv
  people:
  - broken_arm
  - cooperative
  - noisy
  - reluctant
  per_request: 50
  rows: 1000
  protocol: fresh random start pose (arm down for raise_right_arm), one request, the
    response recorded
demos:
  file: demos.npz
  count: 23
  poses_tried: 35
  teacher: IK search along the strap path from a few fixed starts (stands in for kinesthetic
    teaching)
  posture: right arm raised to the side, positions from the teacher's start area
poses:
  file: poses.csv
  count: 48
  positive: 24
  negative: 24
  label: ProMP-conditioned strap motion is IK-feasible, collision-free and reaches
    the shoulder
