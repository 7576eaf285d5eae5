import textwrap

import pytest

from robots.description import load_robot
from robots.errors import DescriptionError

BASE = """\
robot: test
urdf: pybullet_data/franka_panda/panda.urdf
base_link: panda_link0
end_effector: panda_grasptarget
joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
limits:
  velocity: [2, 2, 2, 2, 2, 2, 2]
  acceleration: [10, 10, 10, 10, 10, 10, 10]
  jerk: [5000, 5000, 5000, 5000, 5000, 5000, 5000]
gripper: {kind: fingers, joints: [panda_finger_joint1, panda_finger_joint2]}
"""


def write(tmp_path, text):
    path = tmp_path / "robot.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def test_shipped_robots_load_with_seven_joints_and_urdf_limits():
    panda, iiwa = load_robot("panda"), load_robot("iiwa")
    assert panda.dof == iiwa.dof == 7
    assert panda.limits.upper[3] == pytest.approx(0.0)  # from the URDF
    assert panda.gripper.kind == "fingers" and iiwa.gripper.kind == "virtual"
    assert iiwa.tool_offset[2] == pytest.approx(0.10)


def test_a_valid_file_loads(tmp_path):
    assert load_robot(write(tmp_path, BASE)).name == "test"


@pytest.mark.parametrize("old,new,line,words", [
    ("panda_joint3,", "panda_joint33,", 5, "not a movable joint"),
    ("end_effector: panda_grasptarget", "end_effector: panda_hnd", 4, "not in panda.urdf"),
    ("home: [0.0, -0.785", "home: [0.0, -2.5", 6, "outside its limits"),
    ("velocity: [2, 2, 2, 2, 2, 2, 2]", "velocity: [2, 2, 2]", 8, "expected 7 numbers"),
    ("jerk: [5000,", "jerk: [-1,", 10, "positive"),
    ("kind: fingers", "kind: suction", 11, "unknown gripper kind"),
    ("robot: test", "robot: test\nspeed: 3", 2, "unknown key 'speed'"),
])
def test_mistakes_are_reported_at_their_line_with_a_fix(tmp_path, old, new, line, words):
    with pytest.raises(DescriptionError) as err:
        load_robot(write(tmp_path, BASE.replace(old, new)))
    assert err.value.line == line, err.value.format()
    assert words in err.value.message
    assert err.value.fix


def test_missing_urdf_and_unknown_robot_name_say_what_to_do(tmp_path):
    with pytest.raises(DescriptionError, match="URDF file not found"):
        load_robot(write(tmp_path, BASE.replace("pybullet_data/franka_panda/panda.urdf", "nothere.urdf")))
    with pytest.raises(DescriptionError) as err:
        load_robot("ur5")
    assert "panda" in err.value.fix and "iiwa" in err.value.fix


def test_yaml_syntax_error_has_a_position(tmp_path):
    with pytest.raises(DescriptionError) as err:
        load_robot(write(tmp_path, BASE.replace("joints: [panda_joint1,", "joints: [panda_joint1,,]\nx: [")))
    assert err.value.line is not None
    assert "YAML" in err.value.message
