import textwrap

import pytest

from robots.errors import DescriptionError
from robots.scene import load_scene

from pathlib import Path

SHOE_SCENE = Path(__file__).resolve().parents[2] / "domains" / "shoe_fitting" / "scene.yaml"


def test_shoe_scene_loads_with_person_objects_and_workspace():
    sc = load_scene(SHOE_SCENE)
    assert sc.robot.name == "panda"
    assert {o.name for o in sc.objects} >= {"shoe", "table", "chair"}
    assert sc.object("shoe").movable
    assert sc.person is not None and sc.workspace("fitting").size[0] > 0


def test_switching_robot_is_one_line(tmp_path):
    text = SHOE_SCENE.read_text().replace("robot: panda", "robot: iiwa", 1)
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    assert load_scene(path).robot.name == "iiwa"


@pytest.mark.parametrize("text,line,words", [
    ("robot: ur5\n", 1, "unknown robot 'ur5'"),
    ("robot: panda\nobjects:\n  cup: {shape: cone, size: [1], pose: {xyz: [0, 0, 0]}}\n", 3, "unknown shape"),
    ("robot: panda\nobjects:\n  cup: {shape: box, urdf: a.urdf, pose: {xyz: [0, 0, 0]}}\n", 3, "exactly one of"),
    ("robot: panda\nobjects:\n  cup: {shape: box, size: [1, 2], pose: {xyz: [0, 0, 0]}}\n", 3, "expected 3 numbers"),
    ("robot: panda\nperson:\n  pose: {xyz: [1, 0, 0]}\n  posture: {right_kne: 10}\n", 4, "unknown key 'right_kne'"),
])
def test_scene_mistakes_name_line_and_fix(tmp_path, text, line, words):
    path = tmp_path / "scene.yaml"
    path.write_text(textwrap.dedent(text))
    with pytest.raises(DescriptionError) as err:
        load_scene(path)
    assert err.value.line == line, err.value.format()
    assert words in err.value.message
    assert err.value.fix


def test_objects_may_come_from_urdf_files_shipped_with_pybullet(tmp_path):
    from robots.sim import SimSession

    path = tmp_path / "scene.yaml"
    path.write_text("robot: iiwa\nobjects:\n  table: {urdf: pybullet_data/table/table.urdf, scale: 0.5,"
                    " pose: {xyz: [0.8, 0, 0]}}\n  block: {shape: box, size: [0.05, 0.05, 0.05], pose: {xyz: [0.5, 0, 0.4]},"
                    " movable: true}\n")
    sc = load_scene(path)
    assert sc.object("table").urdf.name == "table.urdf" and sc.person is None
    with SimSession(sc) as s:
        assert set(s.objects) == {"table", "block"}
        assert abs(s.object_pose("block")[2, 3] - 0.4) < 1e-9
