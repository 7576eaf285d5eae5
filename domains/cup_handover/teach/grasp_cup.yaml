# Teaching spec: pick the cup from the side table, from above (tamp teach, docs/teaching.md).
primitive: grasp_cup
demos: 10
seed: 11
duration: 1.83                     # s, the motion itself (the demonstrations rest 8 % longer)
objects:                           # the scene, drawn anew for every demonstration (world poses)
  cup: {position: [0.40, -0.45, 0.55], spread: [0.06, 0.06, 0.02], rpy: [0, 0, 0], rpy_spread: [0, 0, 0.5]}
start:                             # where the tool starts: above the robot's base, pointing down
  frame: world
  position: [0.32, 0.0, 0.58]
  spread: [0.08, 0.08, 0.08]
  rpy: [3.1416, 0, 0]
  rpy_spread: [0.05, 0.05, 0.3]
target: cup                        # the demonstrations' target frame
waypoints:                         # sub-movements; at / length: fractions of the motion time
  - {frame: cup, position: [0, 0, 0.12], rpy: [3.1416, 0, 0], at: 0.0, length: 0.60}
  - {frame: cup, position: [0, 0, 0.03], at: 0.52, length: 0.36}
variability: {path: 0.004, timing: 0.015, orientation: 0.02, duration: 0.02}
