# Paper profile (b), as in Fig. 7: pink objects bottom-left, all the others top-right.
user: pink_bottom_left
description: pink objects in the bottom-left corner, all others in the top-right corner
hidden_profile:
  - {objects: pink, near: bottom_left, within: 2}
  - {objects: others, near: top_right, within: 2}
interactions: 13
target_fraction: 0.9
noise: {mislabel: 0.1, misplace: 0.1, inconsistent: 0.1, slips: 0.05}   # an imprecise teacher (users.Noise)
seed: 2
dataset: ../data/pink_bottom_left.json
