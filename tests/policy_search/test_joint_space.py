"""The joint-space setting of the handover benchmark (tamp/policy_search/joint_space.py)."""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tamp.errors import InputError
from tamp.kinds import load_domain
from tamp.policy_search import joint_space as J
from tamp.policy_search.learner import read_demos
from tamp.policy_search.model import safe_path, to_person
from tamp.policy_search.reach_map import load_reach_map
from tamp.policy_search.users import condition_of

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "handover"


def test_the_joint_space_imitation_ends_where_the_demonstrations_do():
    spec = load_domain(DOMAIN).spec
    demos = read_demos(spec)["arm"]
    for mobile, distance in ((False, 0.88), (True, 1.30)):
        theta = J.imitation_mean(spec, mobile, distance)
        assert theta.shape == (8 if mobile else 7, spec.basis.count)
        plan = J.plan_joint_rollout(spec, theta, mobile, distance)
        end = to_person(plan.tool[-1], distance)
        assert np.linalg.norm(end - demos[:, -1].mean(axis=0)) < 0.01


def test_slsps_in_joint_space_brings_a_sitting_person_the_object():
    """The demonstrations were made for a standing person: for a sitting one the imitation ends 0.4 m from
    the hand, and the 70-parameter joint-space search closes most of that within the schedule."""
    domain = load_domain(DOMAIN)
    user = replace(domain.default_user(), condition=condition_of(False, False, False))
    run = J.learn_joint_space(domain.spec, user, "slsps", 0)
    assert run.evaluation[0].final_distance > 0.3
    assert min(e.final_distance for e in run.evaluation[1:5]) < 0.15
    assert len(run.records) == 90 and sum(r.violations for r in run.records) == 0


def test_the_kinematic_world_does_not_enter_where_the_panda_cannot_offer(tmp_path):
    """The reach map (pybullet's IK for the offer orientations): a commanded point outside it is held at the
    previous one, and a domain naming a missing map is bad input with the command that builds it."""
    spec = load_domain(DOMAIN).spec
    assert spec.robot.reach_map == DOMAIN / "reach" / "panda_offer.npz"  # on in the shipped domain
    rmap = load_reach_map(spec.robot.reach_map)
    assert rmap.contains(np.array([[0.42, 0.0, 0.90]]))[0]  # the start
    low = np.array([0.45, -0.2, 0.45])  # low and close in front of the robot: in the ball, not in the map
    assert np.linalg.norm(low - [0, 0, spec.robot.shoulder_height]) < spec.robot.reach and not rmap.contains(low[None])[0]
    cmd = np.array([[0.42, 0.0, 0.90], [0.45, -0.1, 0.95], low])
    tool, _ = safe_path(cmd, np.zeros(3), spec, 0.88)
    assert np.allclose(tool[2], tool[1]) and not np.allclose(tool[1], tool[0])
    dst = tmp_path / "handover"
    shutil.copytree(DOMAIN, dst, ignore=shutil.ignore_patterns("scenarios"))
    text = (dst / "domain.yaml").read_text().replace("reach_map: reach/panda_offer.npz}", "reach_map: reach/missing.npz}")
    (dst / "domain.yaml").write_text(text)
    with pytest.raises(InputError, match="python -m tamp.policy_search.reach_map"):
        load_domain(dst)
