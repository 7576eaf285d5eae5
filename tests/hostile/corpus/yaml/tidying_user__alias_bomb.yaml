# Paper profile (a): all the objects in the top-right corner. The robot never reads the rules;
# the simulated person judges states by them and instructs the robot step by step.
user: top_right
description: all objects in the top-right corner
hidden_profile:
  - {objects: all, near: top_right, within: 2}
interactions: 13
target_fraction: 0.9
seed: 1
dataset: ../data/top_right.json     # labelled states from 13 simulated interactions
b0: &b0 [x, x, x, x, x, x, x, x, x]
b1: &b1 [*b0, *b0, *b0, *b0, *b0, *b0, *b0, *b0, *b0]
b2: &b2 [*b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1]
b3: &b3 [*b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2]
b4: &b4 [*b3, *b3, *b3, *b3, *b3, *b3, *b3, *b3, *b3]
b5: &b5 [*b4, *b4, *b4, *b4, *b4, *b4, *b4, *b4, *b4]
b6: &b6 [*b5, *b5, *b5, *b5, *b5, *b5, *b5, *b5, *b5]
b7: &b7 [*b6, *b6, *b6, *b6, *b6, *b6, *b6, *b6, *b6]
b8: &b8 [*b7, *b7, *b7, *b7, *b7, *b7, *b7, *b7, *b7]
