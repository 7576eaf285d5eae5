# Teaching spec: slide the shoe onto the foot along the foot's x axis while levelling it with the
# sole (tamp teach, docs/teaching.md). The foot frame has full rotations.
primitive: insert_shoe
demos: 10
seed: 22
duration: 1.83
objects:
  foot: {position: [0.55, 0.10, 0.42], spread: [0.07, 0.10, 0.06], rpy: [0, 0, 0], rpy_spread: [0.15, 0.2, 0.35]}
start: {frame: foot, position: [-0.15, 0.0, 0.03], spread: [0.01, 0.01, 0.01], rpy: [3.1416, 0.3, 0], rpy_spread: [0.03, 0.03, 0.05]}
target: foot
waypoints:
  - {frame: foot, position: [-0.12, 0.0, 0.0], at: 0.0, length: 0.35}
  - {frame: foot, position: [0.0, 0.0, 0.0], rpy: [3.1416, 0, 0], at: 0.25, length: 0.63}        # on, level with the sole
variability: {path: 0.004, timing: 0.015, orientation: 0.02, duration: 0.02}
