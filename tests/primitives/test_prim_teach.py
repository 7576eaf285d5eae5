"""tamp teach: demonstrations from a YAML spec or a recording CSV; never overwritten without --force."""

from pathlib import Path

import numpy as np
import pytest

from primitives import TPHSMM, load_demos
from primitives.teach import teach
from tamp.cli import main
from tamp.errors import InputError
from tamp.recording import read_recording
from tamp.teach_command import read_spec

REPO = Path(__file__).resolve().parents[2]
OFFER = REPO / "domains" / "cup_handover" / "teach" / "offer_cup.yaml"


SHIPPED = {"cup_handover/teach/grasp_cup.yaml": "cup_handover/demos/grasp_cup",
           "cup_handover/teach/offer_cup.yaml": "cup_handover/demos/offer_cup",
           "shoe_fitting/teach/approach_foot.yaml": "shoe_fitting/demos_pose/approach_foot",
           "shoe_fitting/teach/insert_shoe.yaml": "shoe_fitting/demos_pose/insert_shoe"}


def test_every_shipped_spec_is_listed():
    assert sorted(str(p.relative_to(REPO / "domains")) for p in REPO.glob("domains/*/teach/*.yaml")) == sorted(SHIPPED)


@pytest.mark.parametrize("spec_path, folder", SHIPPED.items())
def test_the_shipped_specs_give_the_shipped_demos_and_they_end_at_the_target(spec_path, folder):
    spec = read_spec(REPO / "domains" / spec_path)
    demos = teach(spec)
    shipped = load_demos(REPO / "domains" / folder)
    assert spec_path in shipped.meta["generated_by"]
    assert len(demos) == spec.n_demos == len(shipped) and demos.fields == shipped.fields
    assert all(np.allclose(a.x, b.x) and np.allclose(a.A, b.A) for a, b in zip(demos, shipped))
    for d in demos:
        end_local = d.frames[1].to_local(d.x[-1])
        last = spec.waypoints[-1].place
        assert np.linalg.norm(end_local[:3] - last.position) < 0.02  # at the last waypoint, up to the path bump
        assert np.allclose(np.linalg.norm(d.x[:, 6:], axis=1), 1.0)


def test_frames_have_full_rotations_and_the_primitive_generates_orientation():
    spec = read_spec(OFFER)
    demos = teach(spec)
    R = demos[0].A[1, 0, :3, :3]
    assert abs(R[2, 2]) < 1.0 - 1e-6  # tilted: not a rotation about z only
    model = TPHSMM(5).fit(demos.without(0))
    d = demos[0]
    tr = model.generate(d.frames, d.x[0, :3])
    assert tr.q.shape == (tr.x.shape[0], 4) and np.allclose(np.linalg.norm(tr.q, axis=1), 1.0)
    angle = 2 * np.degrees(np.arccos(min(1.0, abs(float(tr.q[-1] @ d.x[-1, 6:])))))
    assert angle < 10.0


def _spec(tmp_path, text):
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return path


GOOD = """primitive: reach
demos: 3
seed: 1
objects:
  box: {position: [0.5, 0.0, 0.4], spread: [0.05, 0.05, 0.0], rpy: [0, 0, 0], rpy_spread: [0.1, 0.1, 0.5]}
start: {position: [0.3, 0.0, 0.6], spread: [0.02, 0.02, 0.02]}
target: box
waypoints:
  - {frame: box, position: [0, 0, 0.1], at: 0.0, length: 0.6}
  - {frame: box, position: [0, 0, 0], at: 0.5, length: 0.5}
"""


def test_teach_writes_then_refuses_to_overwrite_without_force(tmp_path, capsys):
    spec = _spec(tmp_path, GOOD)
    out = tmp_path / "demos" / "reach"
    assert main(["teach", str(spec), "--out", str(out)]) == 0
    before = (out / "demos.npz").read_bytes()
    assert main(["teach", str(spec), "--out", str(out)]) == 2
    assert "never overwrites" in capsys.readouterr().err and (out / "demos.npz").read_bytes() == before
    spec.write_text(GOOD.replace("seed: 1", "seed: 2"))
    assert main(["teach", str(spec), "--out", str(out), "--force"]) == 0
    assert (out / "demos.npz").read_bytes() != before and len(load_demos(out)) == 3
    assert [p.name for p in out.parent.iterdir()] == ["reach"]  # no temporary folder left


@pytest.mark.parametrize("old, new, line, match", [
    ("target: box", "target: bax", 7, "target: 'bax' is not one of the objects"),
    ("{frame: box, position: [0, 0, 0.1]", "{frame: cup, position: [0, 0, 0.1]", 9, "frame 'cup' is not defined"),
    ("at: 0.5, length: 0.5", "at: 0.7, length: 0.5", 10, "ends at 1.2, after the motion"),
    ("spread: [0.02, 0.02, 0.02]", "spread: [0.02, 0.02]", 6, "spread: must be three numbers"),
    ("demos: 3", "demos: 1", 2, "demos: must be a whole number >= 2"),
    ("seed: 1", "sede: 1", 3, "unknown key 'sede'"),
])
def test_bad_specs_name_file_line_and_fix(tmp_path, old, new, line, match):
    path = _spec(tmp_path, GOOD.replace(old, new))
    with pytest.raises(InputError, match=match) as err:
        read_spec(path)
    p = err.value.problems[0]
    assert p.file == str(path) and p.line == line and p.fix


CSV_HEADER = "demo,t,x,y,z,qw,qx,qy,qz,hand.x,hand.y,hand.z,hand.qw,hand.qx,hand.qy,hand.qz\n"


def _recording(tmp_path, rows):
    path = tmp_path / "rec.csv"
    path.write_text(CSV_HEADER + "".join(",".join(str(v) for v in r) + "\n" for r in rows))
    return path


def _rows(n_demos=2, T=20, moving=False):
    rows = []
    for k in range(n_demos):
        for i in range(T):
            s = i / (T - 1)
            hand = [0.5 + 0.1 * k + (0.01 * s if moving else 0.0), 0.2, 0.7]
            rows.append([k, 0.05 * i, 0.3 + s * (hand[0] - 0.3), 0.0 + s * 0.2, 0.6 + s * 0.1, 1, 0, 0, 0,
                         *hand, np.cos(0.2), 0, 0, np.sin(0.2)])
    return rows


def test_a_recording_converts_into_a_demo_set(tmp_path):
    demos = read_recording(_recording(tmp_path, _rows(moving=True)))
    assert len(demos) == 2 and demos.frame_names == ("start", "hand")
    assert demos.fields == (("position", 3), ("velocity", 3), ("orientation", 4))
    d = demos[1]
    assert np.allclose(d.frames[0].b[:3], d.x[0, :3])  # the start frame sits at the first sample
    assert not d.frames_constant  # the hand moved during the recording: per-step frames
    assert np.allclose(d.frames_at(19)[1].to_local(d.x[19])[:3], 0.0, atol=1e-9)
    out = tmp_path / "demos"
    assert main(["teach", "--csv", str(tmp_path / "rec.csv"), "--out", str(out)]) == 0
    assert len(load_demos(out)) == 2


def test_bad_recordings_name_line_and_column(tmp_path):
    rows = _rows()
    rows[4][3] = "nan"
    with pytest.raises(InputError, match="y is 'nan', not a finite number") as err:
        read_recording(_recording(tmp_path, rows))
    assert (err.value.problems[0].line, err.value.problems[0].column) == (6, 4)
    rows = _rows()
    rows[7][1] = rows[6][1]
    with pytest.raises(InputError, match="t does not increase in demo 0") as err:
        read_recording(_recording(tmp_path, rows))
    assert err.value.problems[0].line == 9
    rows = _rows()
    rows[3][12:16] = [0, 0, 0, 0]
    with pytest.raises(InputError, match="frame 'hand' has a zero quaternion") as err:
        read_recording(_recording(tmp_path, rows))
    assert err.value.problems[0].line == 5
