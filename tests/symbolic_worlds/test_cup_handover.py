"""The cup handover, a domain written in YAML alone, in the sim world: the person takes the cup."""

import shutil
from pathlib import Path

import pytest

from tamp.cli import main
from tamp.executive import run_seeded
from tamp.kinds import load_domain
from tamp.sdk import StepStatus

DOMAINS = Path(__file__).resolve().parents[2] / "domains"
pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def learned_cache(tmp_path_factory):
    """The cup handover's primitives learned once (states: auto) for both robots: the cache is keyed by the
    demonstrations and the specs, not by the robot."""
    dom = tmp_path_factory.mktemp("cup") / "cup_handover"
    shutil.copytree(DOMAINS / "cup_handover", dom)
    assert main(["learn", str(dom / "domain.yaml")]) == 0
    return dom / "cache"


@pytest.mark.parametrize("robot", ["panda", "iiwa"])
def test_the_person_takes_the_cup_in_the_sim_world(domain_on_robot, learned_cache, robot):
    folder = domain_on_robot("cup_handover", robot)
    shutil.copytree(learned_cache, folder / "cache", dirs_exist_ok=True)
    domain = load_domain(folder)
    episode = run_seeded(domain, domain.default_user(), "sim", 1)
    assert episode.succeeded, episode.reason
    took = [line for line in episode.lines if line.outcome == "took"]
    assert took and "person takes cup with right_hand" in took[0].result.events
    assert all(not line.result.motion.get("violations") for line in episode.lines)  # 0 safety violations
    assert episode.count(StepStatus.FAILED) == 0 and episode.count(StepStatus.STOPPED) == 0
