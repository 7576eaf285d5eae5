# Demonstration set (see primitives/demos.py for the format)
format: "tamp-demos"
format_version: 1
primitive: "grasp_shoe"
dt: 0.01
units: "m, m/s; frames: yaw rotations"
generated_by: "python -m primitives.teacher shoe --seed 1 --n 10 --out domains/shoe_fitting/demos"
seed: 1
n_demos: 10
fields: {position: 3, velocity: 3}
frames: ["start", "target"]
data: "demos.npz"
zz_int: !!int abc
