# Our own profile: each colour kept together (same-colour objects on neighbouring cells), anywhere
# on the table. It depends on dispersion features, not on landmarks.
user: colour_groups
description: objects of one colour grouped together, anywhere
hidden_profile:
  - {objects: all, clustered: true, within: 1}
interactions: 13
target_fraction: 0.9
noise: {mislabel: 0.1, misplace: 0.1, inconsistent: 0.1, slips: 0.1}   # an imprecise teacher (users.Noise)
seed: 3
dataset: ../data/colour_groups.json
