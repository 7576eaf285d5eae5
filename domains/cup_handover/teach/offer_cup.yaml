# Teaching spec: bring the held cup over the person's open hand and lower it onto the point 7 cm
# above the palm (scene.yaml: cup_spot), keeping the cup upright (tamp teach, docs/teaching.md).
primitive: offer_cup
demos: 10
seed: 12
duration: 2.2
objects:
  cup: {position: [0.40, -0.45, 0.55], spread: [0.06, 0.06, 0.02], rpy: [0, 0, 0], rpy_spread: [0, 0, 0.5]}
  spot:                            # the point above the palm, where the person holds the hand out
    position: [0.55, 0.22, 0.70]
    spread: [0.10, 0.10, 0.08]
    rpy: [0, 0, 3.1416]            # the seated person faces the robot
    rpy_spread: [0.1, 0.1, 0.4]
start: {frame: cup, position: [0, 0, 0.03], spread: [0.005, 0.005, 0.005], rpy: [3.1416, 0, 0], rpy_spread: [0, 0, 0.3]}
target: spot
waypoints:
  - {frame: start, position: [0, 0, 0.12], at: 0.0, length: 0.40}          # lift the cup off the table
  - {frame: spot, position: [0, 0, 0.12], rpy: [3.1416, 0, 3.1416], at: 0.28, length: 0.45}   # over the hand, facing the robot
  - {frame: spot, position: [0, 0, 0.0], at: 0.62, length: 0.38}    # down onto the hand-over point
variability: {path: 0.004, timing: 0.015, orientation: 0.02, duration: 0.02}
