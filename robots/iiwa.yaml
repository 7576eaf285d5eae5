# KUKA LBR iiwa 7 R800 (pybullet_data/kuka_iiwa/model.urdf). The URDF has no gripper:
# objects attach at a virtual tool point 10 cm beyond the flange.
# Velocities: KUKA datasheet. KUKA publishes no acceleration/jerk limits: the values below
# are conservative choices, not vendor figures.
robot: iiwa
description: KUKA LBR iiwa 7 R800 with a virtual flange gripper
urdf: pybullet_data/kuka_iiwa/model.urdf
base_link: lbr_iiwa_link_0
end_effector: lbr_iiwa_link_7
tool_offset: [0.0, 0.0, 0.10]
joints: [lbr_iiwa_joint_1, lbr_iiwa_joint_2, lbr_iiwa_joint_3, lbr_iiwa_joint_4, lbr_iiwa_joint_5, lbr_iiwa_joint_6, lbr_iiwa_joint_7]
home: [0.0, -0.37, 0.0, -1.86, 0.0, 1.65, 0.0]
limits:
  velocity: [1.71, 1.71, 1.75, 2.27, 2.44, 3.14, 3.14]
  acceleration: [8.0, 8.0, 8.0, 10.0, 12.0, 15.0, 15.0]
  jerk: [4000, 4000, 4000, 5000, 6000, 7500, 7500]
gripper:
  kind: virtual
allowed_collisions: []
