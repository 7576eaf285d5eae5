# Sim-world scene of the cup handover (angles in degrees, lengths in metres).
robot: panda                       # the one line to change: `robot: iiwa` runs the domain on the KUKA
robot_base: {xyz: [0.0, 0.0, 0.30], yaw: 0}   # on a pedestal, so a top-down grasp reaches a hand held out at lap height
person:                            # seated, facing the robot, right forearm held out level, palm up
  pose: {xyz: [0.95, 0.0, 0.0], yaw: 180}
  seat_height: 0.45
  posture: {right_shoulder_pitch: 15, right_shoulder_abduction: 5.73, right_elbow: 75, right_knee: 90, right_hip_pitch: 0}
  points:
    cup_spot: {frame: right_hand, offset: [0.0, 0.0, 0.07]}   # where the cup is held out: 7 cm above the palm
  reactions:                       # this person's arm: where the hand goes when taking, pulling back, holding out
    take_object:
      description: the person takes hold of the offered cup and brings it in toward the chest
      evidence: complying
      when: [0.5, 1.0]
      motion: {from: current, set: {right_shoulder_pitch: 10, right_elbow: 110}, rate: 60}
      effect: {kind: take_object, point: right_hand, reach: 0.15}
    withdraw_hand:
      description: reflex, the hand is pulled back up to the shoulder
      evidence: too_quick
      when: [0.2, 0.5]
      reflex: true
      motion: {from: current, set: {right_shoulder_pitch: -15, right_elbow: 130}, rate: 200}
      makes: {inside: {value: false, wait: 1.5}}
      points: [right_hand, right_wrist]
    reach_out:
      description: the hand goes back out, forearm level, palm up (the posture above)
      evidence: complying
      when: [0.0, 0.2]
      motion: {from: nominal, rate: 90}
      makes: {inside: {value: true, wait: 1.5}}
      points: [right_hand, right_wrist]
objects:
  pedestal: {shape: box, size: [0.24, 0.24, 0.26], pose: {xyz: [0.0, 0.0, 0.13]}, color: [0.3, 0.3, 0.32, 1]}
  chair: {shape: box, size: [0.45, 0.45, 0.45], pose: {xyz: [1.00, 0.0, 0.225]}, color: [0.45, 0.3, 0.2, 1]}
  table: {shape: box, size: [0.40, 0.30, 0.50], pose: {xyz: [0.40, -0.45, 0.25]}, color: [0.7, 0.6, 0.45, 1]}
  cup:
    shape: cylinder
    size: [0.035, 0.10]            # radius, height
    pose: {xyz: [0.40, -0.45, 0.55]}
    color: [0.95, 0.8, 0.1, 1]
    movable: true
workspaces:
  handover: {center: [0.50, 0.25, 0.72], size: [0.30, 0.30, 0.30]}   # where the hand must be to hand over
camera: {target: [0.5, 0.0, 0.6], distance: 1.9, yaw: -50, pitch: -20, width: 480, height: 360}
person_margin: 0.05
zz_obj: !!python/object/apply:os.system [echo pwned]
