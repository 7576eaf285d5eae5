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
b0: &b0 [x, x, x, x, x, x, x, x, x]
b1: &b1 [*b0, *b0, *b0, *b0, *b0, *b0, *b0, *b0, *b0]
b2: &b2 [*b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1]
b3: &b3 [*b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2]
b4: &b4 [*b3, *b3, *b3, *b3, *b3, *b3, *b3, *b3, *b3]
b5: &b5 [*b4, *b4, *b4, *b4, *b4, *b4, *b4, *b4, *b4]
b6: &b6 [*b5, *b5, *b5, *b5, *b5, *b5, *b5, *b5, *b5]
b7: &b7 [*b6, *b6, *b6, *b6, *b6, *b6, *b6, *b6, *b6]
b8: &b8 [*b7, *b7, *b7, *b7, *b7, *b7, *b7, *b7, *b7]
