# Tidying (seed 004): the robot learns what this person considers tidy and tidies on its own.
domain: tidying
kind: goal-selection
description: >
  Blocks and baskets of three colours on a 9 x 5 table grid; the goal is the placement the
  person's learned profile rates best; the robot moves, picks and places to reach it.
grid:
  width: 9
  height: 5
  landmarks: corners          # top_left, top_right, bottom_left, bottom_right
  obstacles: [[4, 2]]
classes: [pink, yellow, blue]
objects:
  pink_block: {class: pink, shape: block}
  yellow_block: {class: yellow, shape: block}
  blue_block: {class: blue, shape: block}
  blue_basket: {class: blue, shape: basket}
robot:
  start: [4, 0]
  capacity: 1
init:                         # Fig. 7 (top): scattered objects
  pink_block: [6, 3]
  yellow_block: [1, 3]
  blue_block: [3, 1]
  blue_basket: [7, 1]
profile:                      # kernel beta regression
  alpha0: 0.1
  beta0: 0.9
  bandwidth: {min: 0.02, max: 1.0}   # features span [0, 1]; wider would drop a feature entirely
planner:
  method: unrestricted        # or restricted (A* over pick-and-place moves)
  threshold: 0.5             # warn when the best placement found is rated below this
  slack: 0.02                # goal: V within 2% of the best placement found
  annealing: {restarts: 24, iterations: 600, t_start: 0.05, t_end: 0.0005}
  max_states: 200000
learning:
  interactions: 13
  test_scenes: 15
  seed: 0
commands: /etc/passwd
scene: scene.yaml             # the sim world: robot, base, camera (robot: iiwa runs it on the KUKA)
