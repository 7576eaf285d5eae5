# Our own inter-class profile: the blue objects kept together and every yellow object right beside
# them, wherever that is; the pink ones may go anywhere. It depends on the yellow-blue distance
# (an inter-class feature) and the blue dispersion, on no landmark. A less fluent speaker than the
# others (more slips of the tongue, like the paper's non-native user in Table 1).
user: yellow_beside_blue
description: blue objects together, yellow objects beside them, pink anywhere
hidden_profile:
  - {objects: blue, clustered: true, within: 1}
  - {objects: yellow, beside: blue, within: 1}
interactions: 13
target_fraction: 0.9
noise: {mislabel: 0.1, misplace: 0.1, inconsistent: 0.1, slips: 0.2}   # an imprecise teacher (users.Noise)
seed: 4
dataset: ../data/yellow_beside_blue.json
