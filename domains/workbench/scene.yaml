# The workbench (angles in degrees, lengths in metres): the arm on a pedestal at the near end of the
# bench, the lead worker standing at the far side facing it, the part with two plates on the bench,
# the tools beside the robot.
robot: panda                       # the one line to change: `robot: iiwa` runs the domain on the KUKA
robot_base: {xyz: [0.0, 0.0, 0.90], yaw: 0}
person:                            # standing: thighs and shins straight down, torso leaning over the bench
  pose: {xyz: [1.02, 0.0, 0.0], yaw: 180}
  seat_height: 0.85                # pelvis 0.93 m above the floor (standing)
  posture: {right_hip_pitch: -90, right_knee: 0, right_ankle: 0, left_hip_pitch: -90, left_knee: 0, torso_pitch: 11.5,
            right_shoulder_pitch: -56.3, right_shoulder_abduction: 2.6, right_elbow: 119.2,
            left_shoulder_pitch: 10, left_shoulder_abduction: 10, left_elbow: 30}
  points:
    offer: {frame: right_hand, offset: [0.14, 0.0, 0.06]}     # where a tool is held out: just in front of the working hand
    hand_side: {frame: right_hand, offset: [0.05, 0.12, 0.10]} # beside the hand, where a guide shows the next screw
  reactions:                       # this worker's arms (the default vocabulary's angles are for a seated person)
    withdraw_hand:                 # taking the part away: the hand comes back off the part toward the body (rest:
      description: the right hand is pulled back off the part to the body   # simulation.yaml), not up over the bench
      evidence: too_quick
      when: [0.2, 0.5]
      reflex: true
      motion: {from: current, set: {right_shoulder_pitch: -56.3, right_shoulder_abduction: 2.6, right_elbow: 119.2}, rate: 200}
      makes: {inside: {value: false, wait: 1.5}}
      points: [right_hand, right_wrist]
objects:
  pedestal: {shape: box, size: [0.24, 0.24, 0.88], pose: {xyz: [0.0, 0.0, 0.44]}, color: [0.3, 0.3, 0.32, 1]}
  bench: {shape: box, size: [0.50, 1.00, 0.88], pose: {xyz: [0.58, 0.0, 0.44]}, color: [0.7, 0.6, 0.45, 1]}
  # the part (with its two plates) arrives at the near end of the bench; place_base clamps it in the jig
  base: {shape: box, size: [0.22, 0.44, 0.03], pose: {xyz: [0.54, 0.0, 0.895]}, color: [0.5, 0.5, 0.55, 1]}
  left: {shape: box, size: [0.07, 0.07, 0.02], pose: {xyz: [0.58, -0.15, 0.92]}, color: [0.8, 0.3, 0.2, 1]}
  right: {shape: box, size: [0.07, 0.07, 0.02], pose: {xyz: [0.58, 0.15, 0.92]}, color: [0.2, 0.3, 0.8, 1]}
  # the tool rack beside the robot: retrieval picks from here
  drill: {shape: box, size: [0.10, 0.04, 0.06], pose: {xyz: [0.40, -0.40, 0.91]}, color: [0.9, 0.6, 0.1, 1], movable: true}
  driver: {shape: cylinder, size: [0.015, 0.12], pose: {xyz: [0.40, 0.40, 0.94]}, color: [0.1, 0.7, 0.2, 1], movable: true}
  tray: {shape: box, size: [0.12, 0.12, 0.01], pose: {xyz: [0.58, 0.32, 0.885]}, color: [0.4, 0.4, 0.4, 1]}
  # the worker's stock on a side table at their right (out of the robot's reach): screws, cable, cover
  side_table: {shape: box, size: [0.30, 0.40, 0.88], pose: {xyz: [0.90, 0.80, 0.44]}, color: [0.6, 0.5, 0.4, 1]}
  screw_left: {shape: cylinder, size: [0.006, 0.03], pose: {xyz: [0.82, 0.66, 0.895]}, color: [0.8, 0.8, 0.8, 1]}
  screw_right: {shape: cylinder, size: [0.006, 0.03], pose: {xyz: [0.82, 0.72, 0.895]}, color: [0.8, 0.8, 0.8, 1]}
  cable: {shape: box, size: [0.12, 0.02, 0.01], pose: {xyz: [0.95, 0.68, 0.885]}, color: [0.1, 0.1, 0.1, 1]}
  cover: {shape: box, size: [0.20, 0.24, 0.01], pose: {xyz: [0.90, 0.86, 0.885]}, color: [0.7, 0.7, 0.75, 1]}
workspaces:
  bench: {center: [0.58, 0.0, 1.0], size: [0.50, 1.00, 0.30]}
  jig: {center: [0.66, 0.0, 0.91], size: [0.04, 0.04, 0.08]}       # where the clamped base's (and its cover's) origin sits
camera: {target: [0.55, 0.0, 1.0], distance: 2.0, yaw: 120, pitch: -25, width: 480, height: 360}
person_margin: 0.04
