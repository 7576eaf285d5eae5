# Demonstration set (see primitives/demos.py for the format)
format: "tamp-demos"
format_version: 1
primitive: "strap"
dt: 0.01
units: "m"
generated_by: "python -m primitives.teacher strap --seed 2 --n 25 --out domains/backpack/demos/strap"
seed: 2
n_demos: 25
fields: {shoulder: 3, elbow: 3, hand: 3, position: 3}
frames: []
data: "demos.npz"
