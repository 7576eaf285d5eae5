# Demonstration set (see primitives/demos.py for the format)
format: "tamp-demos"
format_version: 1
primitive: "insert_shoe"
dt: 0.01
units: "m, m/s; orientation: unit quaternion w, x, y, z; frames: start, target (full pose)"
seed: 22
generated_by: "tamp teach domains/shoe_fitting/teach/insert_shoe.yaml --out domains/shoe_fitting/demos_pose/insert_shoe"
n_demos: 10
fields: {position: 3, velocity: 3, orientation: 4}
frames: ["start", "target"]
data: "demos.npz"
