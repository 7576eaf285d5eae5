# The backpack task (seed 000): the robot puts the right strap of a backpack on a person. It may first
# ask the person to move or raise the arm; a learned policy (Dyna-Q over random Fourier features)
# trades the cost of bothering the person against the risk of a failed strap motion.
domain: backpack
kind: request-mdp
description: Put the right strap of a backpack on a person, asking them to move into a good pose first.
state:
  joints: [shoulder, elbow, hand]     # 3-D positions of the person's right arm, robot base frame
  frame: robot base
requests:                             # the communication actions and what the robot says
  move_forward: {speech: "Please take a step forward.", label: MOVE FORWARD}
  move_backward: {speech: "Please take a step back, towards me.", label: MOVE BACKWARD}
  move_left: {speech: "Please take a step to your left.", label: MOVE LEFT}
  move_right: {speech: "Please take a step to your right.", label: MOVE RIGHT}
  raise_right_arm: {speech: "Please raise your right arm to the side.", label: RAISE RIGHT ARM}
execute:                              # the execution action: the strap motion
  name: execute
  speech: "Hold still, I am putting the strap over your right arm."
  primitive: {kind: interaction-promp, demos: data/demos.npz, condition_on: pose}
cost: {C: 1, failed: 5, request: 1, success: -1}   # multiples of C: 5C failed, C per request, -C success
# a request may cost more (`cost:` in requests:); a person's `costs:` (users/*.yaml) declares a limitation
discount: 0.9
features: {kind: random-fourier, p: 150, gamma: 0.25}   # gamma of the RBF kernel on standardised poses
learning:
  iterations: 30000                   # stage 2: Q-learning updates on simulated experience
  step_size: 0.5
  exploration: 0.3                    # epsilon-greedy
  max_steps: 10                       # actions per episode before it counts as a failure
  online_step_size: 0.3               # stage 3: refinement with the person (eq. 2 on real steps)
  planning_steps: 50                  # Dyna planning updates per real step, with the adapted model
  exact_execute: true                 # Q(x, EXECUTE) is its average cost from the classifier (false: approximated by the features, as the paper; with it the scenarios fail)
  active_labels: 400                  # stage 3: `tamp learn` labels this many more poses by the pybullet strap check where the classifier is unsure (~0.25 s cpu each; 0 = stage 3 off)
  active_batch: 100                   # per round; the classifier is refitted and stage 2 rerun after each
  seed: 0
models:
  kde: {bandwidths: [0.005, 0.01, 0.02, 0.03, 0.05, 0.08], folds: 5}
  svm: {C: [0.1, 1, 10, 100, 1000], gamma: [0.01, 0.03, 0.1, 0.3, 1], folds: 4}
data:
  responses: data/responses.csv       # recorded (pose before, request, pose after)
  poses: data/poses.csv               # labelled poses: is the strap motion feasible there?
  stage3_labels: data/stage3_labels.csv   # pybullet labels kept from earlier stage-3 runs (`datagen --keep-stage3`); stage 3 starts from them
  people: [cooperative, noisy]        # whose recordings build the response model (two users, as in the paper)
  per_request: 50
  labelled: 96                        # the 2 x 23 demonstrations (both postures) and 50 random start poses
  demos: 23                           # per posture (arm raised, arm hanging)
users: users
default_user: cooperative
scene: scene.yaml                     # the sim world: robot, stand, camera (robot: iiwa runs it on the KUKA)
