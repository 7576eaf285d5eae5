# Demonstration set (see primitives/demos.py for the format)
format: "tamp-demos"
format_version: 1
primitive: "approach_foot"
dt: 0.01
units: "m, m/s; orientation: unit quaternion w, x, y, z; frames: start, target (full pose)"
seed: 21
generated_by: "tamp teach domains/shoe_fitting/teach/approach_foot.yaml --out domains/shoe_fitting/demos_pose/approach_foot"
n_demos: 10
fields: {position: 3, velocity: 3, orientation: 4}
frames: ["start", "target"]
data: "demos.npz"
