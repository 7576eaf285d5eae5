generated_by: python -m tamp.request_mdp.datagen domains/backpack --seed 0
seed: 0
generated_at: '2026-12-14T18:39:34Z'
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
  count: 46
  poses_tried:
    raised: 35
    hanging: 154
  teacher: IK search along the strap path from a few fixed starts (stands in for kinesthetic
    teaching)
  posture: 23 with the right arm raised to the side, 23 with it hanging; positions
    from the teacher's start area; one ProMP per posture
poses:
  file: poses.csv
  count: 96
  positive: 69
  negative: 27
  label: the strap motion as executed is IK-feasible, collision-free and reaches the
    shoulder (ProMP-seeded IK, else the teacher's search)
  relabelled:
    by: python -m tamp.request_mdp.datagen domains/backpack --relabel
    at: '2026-12-15T11:15:52Z'
    changed: 14
stage3_labels:
  file: stage3_labels.csv
  count: 1572
  positive: 727
  negative: 845
  kept_by: python -m tamp.request_mdp.datagen domains/backpack --keep-stage3 CACHE
    CACHE
  at: '2026-12-15T18:12:31Z'
  label: 'as poses.csv: the strap check at poses stage 3 chose where the classifier
    was unsure'
  from: 'two `tamp learn` runs'' caches of session 7: main''s (600 labels in rounds
    of 40) and one of 1000 labels in rounds of 80 whose selection also spread labels
    away from earlier ones (28 poses in both, kept once)'
