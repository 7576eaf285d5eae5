# Sim-world scene of the shoe-fitting domain (angles in degrees, lengths in metres).
robot: panda                       # the one line to change: `robot: iiwa` runs the domain on the KUKA
robot_base: {xyz: [0.0, 0.0, 0.0], yaw: 0}
person:                            # seated, facing the robot, right leg raised toward it
  pose: {xyz: [1.50, 0.0, 0.0], yaw: 180}
  seat_height: 0.45
  posture: {right_hip_pitch: 8.6, right_knee: 31.5, right_ankle: -57.3}
objects:
  chair: {shape: box, size: [0.45, 0.45, 0.45], pose: {xyz: [1.55, 0.0, 0.225]}, color: [0.45, 0.3, 0.2, 1]}
  table: {shape: box, size: [0.40, 0.30, 0.30], pose: {xyz: [0.40, -0.45, 0.15]}, color: [0.7, 0.6, 0.45, 1]}
  shoe:
    urdf: pybullet_data/../../../../etc/passwd
    pose: {xyz: [0.40, -0.45, 0.34], yaw: 180}
    color: [0.8, 0.15, 0.1, 1]
    movable: true
workspaces:
  fitting: {center: [0.62, 0.10, 0.44], size: [0.30, 0.30, 0.25]}   # where the foot must be for a fit
camera: {target: [0.55, 0.0, 0.35], distance: 1.9, yaw: 40, pitch: -28, width: 480, height: 360}
person_margin: 0.05
