# Paper profile (a) taught by the same person, who wants the robot slow and informative (the symbolic
# kind's speed and verbosity preferences: motions at the slow duration factor, each announced).
user: top_right_slow_informative
description: all objects in the top-right corner; likes a slow robot that says what it does
hidden_profile:
  - {objects: all, near: top_right, within: 2}
interactions: 13
target_fraction: 0.9
noise: {mislabel: 0.1, misplace: 0.1, inconsistent: 0.1, slips: 0.05}   # an imprecise teacher (users.Noise)
seed: 1
speed: slow
verbosity: informative
dataset: ../data/top_right.json     # labelled states from 13 simulated interactions
