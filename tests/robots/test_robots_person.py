import math

import numpy as np
import pytest

from robots.person import FOOT, SHANK, THIGH, Posture, person_geometry


def test_segment_lengths_do_not_depend_on_posture():
    for posture in (Posture(), Posture(right_knee=1.5, right_hip_pitch=-0.3, right_hip_yaw=0.4)):
        segs = {s.name: s for s in person_geometry(posture, (1.0, 0.0, 0.0), math.pi)[0]}
        assert np.linalg.norm(segs["right_thigh"].b - segs["right_thigh"].a) == pytest.approx(THIGH)
        assert np.linalg.norm(segs["right_shank"].b - segs["right_shank"].a) == pytest.approx(SHANK)
        assert np.linalg.norm(segs["right_foot"].b - segs["right_foot"].a) == pytest.approx(FOOT)


def test_body_point_frames_are_rigid_transforms():
    _, frames = person_geometry(Posture(), (1.5, 0.0, 0.0), math.pi)
    for name in ("right_shoulder", "right_elbow", "right_hand", "right_foot", "left_foot"):
        r = frames[name][:3, :3]
        assert np.allclose(r.T @ r, np.eye(3), atol=1e-9) and np.linalg.det(r) == pytest.approx(1.0)


def test_retracting_the_leg_pulls_the_foot_toward_the_person_and_down():
    base = (1.5, 0.0, 0.0)
    _, raised = person_geometry(Posture(), base, math.pi)
    _, tucked = person_geometry(Posture(right_hip_pitch=0.0, right_knee=1.9), base, math.pi)
    d_raised = np.linalg.norm(raised["right_foot"][:2, 3] - np.array(base[:2]))
    d_tucked = np.linalg.norm(tucked["right_foot"][:2, 3] - np.array(base[:2]))
    assert d_tucked < d_raised - 0.2
    assert tucked["right_foot"][2, 3] < raised["right_foot"][2, 3]


def test_blend_interpolates_joint_angles():
    a, b = Posture(right_knee=0.0), Posture(right_knee=1.0)
    assert a.blend(b, 0.25).right_knee == pytest.approx(0.25)
    assert a.distance(b) == pytest.approx(1.0)
