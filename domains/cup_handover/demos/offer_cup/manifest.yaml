# Demonstration set (see primitives/demos.py for the format)
format: "tamp-demos"
format_version: 1
primitive: "offer_cup"
dt: 0.01
units: "m, m/s; orientation: unit quaternion w, x, y, z; frames: start, target (full pose)"
seed: 12
generated_by: "tamp teach domains/cup_handover/teach/offer_cup.yaml --out domains/cup_handover/demos/offer_cup"
n_demos: 10
fields: {position: 3, velocity: 3, orientation: 4}
frames: ["start", "target"]
data: "demos.npz"
