domain: handover
kind: policy-search
description: >
  A robot hands an object to a person's left hand. The trajectory is a linear-Gaussian basis-function policy
  in the person's frame, initialised by imitation from ten demonstrations and improved by sparse latent space
  policy search; the person stands or sits, may wear a sling, and the robot's base may drive along a rail.
scene: scene.yaml
frame: person                 # the trajectory is expressed in the person's frame (observed at each rollout's start)
hand: left_hand               # the distance cost is to this hand (tracked with noise)
groups: {arm: [x, y, z], base: [x]}   # the base group is used only with a mobile base
basis: {count: 10, duration: 2.5, steps: 100, width: 1.0}
latent_dim: 2
costs: {jerk_weight: 0.0, end_rate: 1.0, jerk_unit: 10.0, correlation_weight: 0.0}   # distance only: the paper's human-experiment setting
learning:
  method: slsps
  iterations: 8
  rollouts: 10
  first_rollouts: 20
  initial_std: 0.15
  min_std: 0.004
  beta: 8.0
  keep: 10
  correlation: 0.4            # time-correlated exploration (0: the paper's independent noise)
  condition: true             # shift each rollout to the hand and position observed at its start
  patience: 10
demos: demos/handover.npz     # python -m primitives.handover.teacher --seed 1 --out domains/handover/demos/handover.npz
tracking_noise: 0.02          # m, standard deviation per axis of the tracked hand (Kinect-like)
robot: {reach: 0.74, min_reach: 0.25, shoulder_height: 0.63, base_range: [0.0, 0.8], start: [0.42, 0.0, 0.90],
        mobile_robot: panda_rail,   # robots/panda_rail.yaml: the base on a prismatic rail joint (sim world)
        reach_map: reach/panda_offer.npz}   # where the Panda can hold the object out (python -m tamp.policy_search.reach_map)
users: users
default_user: subject1
