# Paper profile (a): all the objects in the top-right corner. The robot never reads the rules;
# the simulated person judges states by them and instructs the robot step by step.
user: top_right
description: all objects in the top-right corner
hidden_profile:
  - {objects: all, near: top_right, within: 2}
interactions: 13
target_fraction: 0.9
seed: 1
dataset: /etc/passwd     # labelled states from 13 simulated interactions
