"""The workbench in pybullet: retrieval picks, tools returned to the rack and prepared ahead, stabilisation
under a measured contact force, every atom sensed from the scene, reused pybullet sessions (same seed, same
trace), effect file errors."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from tamp.cli import main
from tamp.errors import InputError
from tamp.kinds import load_domain
from tamp.sdk import WorldConfig
from tamp.worlds import open_world

ROOT = Path(__file__).resolve().parents[2]
DOMAIN = ROOT / "domains" / "workbench" / "domain.yaml"

# one behaviour of each kind the robot executes with contact or a grasp, spread over the task
MAPPING = {"place_base()": ("place_tool", "place_tool_ana"), "drill(left)": ("hand_tool", "hand_tool_ana"),
           "drill(right)": ("hold_part", "hold_part_ana"), "fasten(left)": ("place_tool", "place_tool_ben"),
           "fasten(right)": ("hold_part", "hold_part_ben"), "wire()": ("hand_tool", "hand_tool_ben"),
           "close_cover()": ("hold_part", "hold_part_ana")}


@pytest.fixture(scope="module")
def domain():
    return load_domain(DOMAIN)


def _ana(domain):
    return domain.load_user(DOMAIN.parent / "users" / "ana.yaml")


def _place_base(w) -> None:
    """Close the worker's first subtask (the base in the jig) as done unhelped."""
    from tamp.assistive.model import WAIT
    from tamp.assistive.state import Attempt

    w._close_subtask(Attempt(WAIT, WAIT, 5.0, "waited", 0.0, "place_base()"), [])


def _at_drill(w) -> None:
    """The base placed and the worker settled: drill(left) is the active subtask."""
    _place_base(w)
    while w.person.moving:
        w._tick()
    assert w.sim.skill.label == "drill(left)"


def _episode(domain, seed: int, fresh: bool = False):
    from tamp.assistive import world_sim
    from tamp.assistive.baselines import run_fixed

    if fresh:
        for s in world_sim._IDLE.values():
            s.close()
        world_sim._IDLE.clear()
    results, violations = [], []
    t = run_fixed(domain, _ana(domain), MAPPING, "sim", seed, violations=violations, results=results)
    return t, results, violations


@pytest.mark.slow
@pytest.mark.sim
def test_picks_holds_under_contact_and_senses_progress(domain):
    t, results, violations = _episode(domain, 3)
    assert violations == [] and all(r.status.value == "succeeded" for r in results)
    assert len(results) == 7  # one subtask per step: nothing rejected, nothing failed
    events = [e for r in results for e in r.events]
    # four retrievals: three picked at the step's start, one prepared while the arm was free (the drill ana needs
    # next, by the fixed policy's anticipation); the tools ana laid down went back to the rack by pick and place
    assert sum(e.startswith("picked the ") for e in events) == 3 and "prepared the drill" in events
    assert "the drill was ready in the gripper" in events
    assert sum(e.startswith("returned the ") and e.endswith(" to the rack") for e in events) == 2
    assert "ana takes the drill" in events and "ana takes the driver" in events  # handed over
    assert sum(e.startswith("placed the ") and e.endswith("on the tray") for e in events) == 2
    pick = next(r.motion["motions"] for r in results if r.motion.get("motions") and r.motion["motions"][0]["motion"].startswith("pick"))
    assert [m["motion"].split(" (")[-1] for m in pick[:3]] == ["transit)", "descent)", "lift)"]
    holds = [r.motion["contact"] for r in results if r.motion.get("contact")]
    assert len(holds) == 3
    for h in holds:  # pybullet's normal forces on the part, held at the target
        assert h["settle_seconds"] is not None and h["settle_seconds"] < 1.0
        assert abs(h["mean_force"] - h["target_force"]) < 0.15 * h["target_force"]
        assert h["in_contact_seconds"] > 0.9 * h["hold_seconds"] and h["person_contact_force"] == 0.0
    assert all(r.motion["sensing_match"] for r in results)  # the scene showed the worker's real progress each time
    assert 30.0 < t < 90.0


@pytest.mark.slow
@pytest.mark.sim
def test_atoms_come_from_the_scene(domain):
    w = open_world(domain, WorldConfig("sim", _ana(domain), np.random.default_rng(0), ()))
    try:
        assert w.observe().state.atoms == frozenset()
        s = w.session
        jig = s.object_pose("base")
        jig[:3, 3] = (0.66, 0.0, 0.895)
        s.set_object_pose("base", jig)
        screw = s.object_pose("screw_left")
        screw[:3, 3] = s.object_pose("left")[:3, 3] + (0.0, 0.0, 0.025)  # the plate need not sit on the base for the test
        s.set_object_pose("screw_left", screw)
        s.carried_by_person["driver"] = ("right_hand", np.eye(4))
        s.sync()
        obs = w.observe().state
        assert obs.atoms == frozenset({"placed(base)", "drilled(left)"})
        assert "holding_driver" in obs.cues and "holding_drill" not in obs.cues
        assert w.sensing_mismatches  # the worker has done nothing: the scene was moved by hand
    finally:
        w.close()


@pytest.mark.slow
@pytest.mark.sim
def test_reused_session_gives_the_same_trace(domain):
    def trace(results):
        return [(r.status.value, round(r.duration, 6), r.events, r.motion.get("contact")) for r in results]

    t1, r1, _ = _episode(domain, 5, fresh=True)
    t2, r2, _ = _episode(domain, 5)  # the idle session of the first episode, reset
    assert t1 == t2 and trace(r1) == trace(r2)


@pytest.mark.slow
@pytest.mark.sim
def test_effect_naming_a_missing_object_exit_2_at_its_line(tmp_path):
    folder = tmp_path / "wb"
    shutil.copytree(DOMAIN.parent, folder, ignore=shutil.ignore_patterns("scenarios", "cache"))
    sim = folder / "simulation.yaml"
    sim.write_text(sim.read_text().replace('move: "screw_{p}", to: "{p}", offset: [0.0, 0.0, 0.025]',
                                           'move: "bolt_{p}", to: "{p}", offset: [0.0, 0.0, 0.025]'))
    domain = load_domain(folder / "domain.yaml")
    line = next(i for i, text in enumerate(sim.read_text().splitlines(), 1) if "bolt_" in text)
    with pytest.raises(InputError) as err:
        open_world(domain, WorldConfig("sim", domain.load_user(folder / "users" / "ana.yaml"), np.random.default_rng(0), ()))
    assert f"simulation.yaml:{line}" in str(err.value) and "bolt_{p}" in str(err.value)


def test_effects_of_the_wrong_shape_exit_2_with_file_line(tmp_path, capsys):
    folder = tmp_path / "wb"
    shutil.copytree(DOMAIN.parent, folder, ignore=shutil.ignore_patterns("scenarios", "cache", "demos"))
    sim = folder / "simulation.yaml"
    sim.write_text(sim.read_text().replace("  wire: [{move: cable, to: base, offset: [0.0, 0.0, 0.022]}]",
                                           "  wire: [{move: cable, to: base, offset: [0.0, 0.022]}]"))
    line = next(i for i, text in enumerate(sim.read_text().splitlines(), 1) if "move: cable" in text)
    assert main(["validate", str(folder / "domain.yaml")]) == 2
    err = capsys.readouterr().err
    assert f"simulation.yaml:{line}" in err and "offset" in err and "fix:" in err


def test_sensing_names_formed_from_a_parameter(domain):
    from tamp.symbolic.worlds.sensing import SensedWorld, check_names, parse_sensing, sense

    model = domain.model.task.model
    tests = parse_sensing(model)
    fastened = next(t for t in tests if t.predicate == "fastened")
    assert fastened.args == ("screw_{p}", "p")
    wired = next(t for t in tests if t.predicate == "wired")
    assert wired.params == ()  # a key without parentheses is a predicate without arguments
    known = {"right_hand", "drill", "driver", "cable", "cover", "base", "left", "right", "screw_left", "jig"}
    with pytest.raises(InputError) as err:
        check_names(tests, model, known)
    assert "screw_right" in str(err.value) and "not in the scene" in str(err.value)
    check_names(tests, model, known | {"screw_right"})
    frames = {n: np.eye(4) for n in known | {"screw_right"}}
    for n, xyz in (("left", (0.7, -0.15, 0.92)), ("screw_left", (0.7, -0.15, 0.93)), ("right", (0.7, 0.15, 0.92)),
                   ("screw_right", (0.9, 0.7, 0.9)), ("right_hand", (0.85, 0.22, 1.05))):
        frames[n][:3, 3] = xyz
    from robots.scene import Workspace

    jig = {"jig": Workspace("jig", (0.66, 0.0, 0.91), (0.04, 0.04, 0.08))}
    atoms = {str(a) for a in sense(tests, model, SensedWorld(frames, frames, set(), jig))}
    assert {"drilled(left)", "fastened(left)"} <= atoms and "drilled(right)" not in atoms and "placed(base)" not in atoms


@pytest.mark.slow
@pytest.mark.sim
def test_a_failed_motion_sends_the_arm_home_and_counts_against_the_behaviour(domain):
    """cai's push-away leaves his left arm raised over the base: the light's motion ends in collision with it.
    The step fails, the arm is home, and the light counts as tried in this task state (the learner then counts
    it as a rejection), so the next decision is something else instead of the same failing motion."""
    from tamp.sdk import Step

    cai = domain.load_user(DOMAIN.parent / "users" / "cai.yaml")
    w = open_world(domain, WorldConfig("sim", cai, np.random.default_rng(2), ()))
    try:
        w.person.perform("push_arm_away")
        for _ in range(200):
            w._tick()
        result = w.execute(Step("light", ("light_cai", "place_base()"), motion=True))
        assert result.status.value == "failed" and "collision" in result.reason
        assert any(e.startswith("light failed after") for e in result.events)
        assert np.max(np.abs(w.session.robot.q() - w.home)) < 1e-3
        state = w.observe().state
        assert state.rejected == ("light",)
        assert [a.outcome for a in w.sim.attempts] == ["failed"]
    finally:
        w.close()


@pytest.mark.slow
@pytest.mark.sim
def test_a_safety_stop_while_returning_a_tool_ends_the_step(domain):
    """The drill lies where ana laid it down; while the arm is free (a wait step) the robot returns it. The
    monitor stops the return's transit (an injected violation): the step ends STOPPED at once, the arm's only
    motion after the stop is the way home (the drill stays in the gripper), nothing else is tidied or prepared."""
    from robots.safety import Violation
    from tamp.assistive.model import WAIT
    from tamp.sdk import Step

    w = open_world(domain, WorldConfig("sim", _ana(domain), np.random.default_rng(4), ()))
    try:
        assert w.sim.skill.label == "place_base()"
        _place_base(w)
        w._set_down("drill", dict(w.settings.set_down))  # as if ana had drilled
        monitor, motions = w.robot.monitor, []
        reset, check = monitor.reset, monitor.check

        def counting_reset(q, tool):
            motions.append(0)
            reset(q, tool)

        def stopping_check(t, q, tool, dist):
            out = check(t, q, tool, dist)
            motions[-1] += 1
            if len(motions) == 4 and motions[-1] == 5:  # pick: transit, descent, lift; then the return's transit
                out = out + [Violation("acceleration", t, 0, 99.0, 15.0)]
                monitor.stats.violations.append(out[-1])
            return out

        monitor.reset, monitor.check = counting_reset, stopping_check
        result = w.execute(Step(WAIT, (WAIT, w.sim.skill.label), motion=True))
        assert result.status.value == "stopped" and result.reason.startswith("return drill (transit): acceleration")
        assert len(motions) == 5  # the way home was the only motion after the stop
        assert np.max(np.abs(w.session.robot.q() - w.home)) < 1e-3 and "drill" in w.session.held
        assert not any(e.startswith(("returned the", "prepared the")) for e in result.events)
    finally:
        w.close()


def _tool_paths(w) -> list[list[np.ndarray]]:
    """The tool positions the safety monitor sees, one list per motion (a fresh list at each monitor reset)."""
    monitor, paths = w.robot.monitor, []
    reset, check = monitor.reset, monitor.check

    def recording_reset(q, tool):
        paths.append([np.asarray(tool, float)])
        reset(q, tool)

    def recording_check(t, q, tool, dist):
        paths[-1].append(np.asarray(tool, float))
        return check(t, q, tool, dist)

    monitor.reset, monitor.check = recording_reset, recording_check
    return paths


@pytest.mark.slow
@pytest.mark.sim
def test_a_rejected_hold_rises_off_the_part_before_the_way_home(domain):
    """ben (sore wrist) takes the part away from the stabilising hold at drill(left): the rejection is recognised,
    the fingers leave the part straight up the way they came down, and only then does the transit home start,
    all of it monitored and clear of his hand (the old way home started beside it and was stopped at once)."""
    from tamp.sdk import Step

    ben = domain.load_user(DOMAIN.parent / "users" / "ben_sore.yaml")
    w = open_world(domain, WorldConfig("sim", ben, np.random.default_rng(21), ()))
    try:
        _at_drill(w)
        paths = _tool_paths(w)
        result = w.execute(Step("hold_part", ("hold_part_ben", "drill(left)"), motion=True))
        assert result.status.value == "succeeded" and result.motion["violations"] == []
        assert any(e.startswith("hold_part rejected") for e in result.events)
        # the motions: the behaviour's own, the descent onto the part, the rise off it, the transit home
        assert len(paths) == 4
        descent, rise, home = (np.array(p) for p in paths[1:])
        assert np.ptp(rise[:, 0]) < 0.005 and np.ptp(rise[:, 1]) < 0.005  # straight up
        assert rise[-1, 2] - rise[0, 2] > 0.04 and abs(rise[-1, 2] - descent[0, 2]) < 0.005  # back where it came down
        assert np.linalg.norm(home[-1] - home[0]) > 0.1 and np.max(np.abs(w.session.robot.q() - w.home)) < 1e-3
        assert result.motion["contact"]["violations"] == [] and result.motion["contact"]["hold_seconds"] > 0.5
    finally:
        w.close()


@pytest.mark.slow
@pytest.mark.sim
def test_a_hold_is_monitored_and_stopped_when_the_worker_comes_too_close(domain):
    """During ana's stabilising hold her right hand is raised forward over the bench, into the holding gripper
    (the seated person's pulling-back posture, which sweeps through the arm at this bench). The hold is a monitored
    motion: the stop ends it, the step is STOPPED with the hold's violation, and the arm still rises off the part
    and goes home. The old hold measured nothing and the subtask ended helped."""
    from tamp.sdk import Step

    w = open_world(domain, WorldConfig("sim", _ana(domain), np.random.default_rng(7), ()))
    try:
        _at_drill(w)
        w.start(Step("hold_part", ("hold_part_ana", "drill(left)"), motion=True))
        reached = False
        while not w.update().status.ended:
            if w._hold is not None and not reached:  # pressing: the hand comes up and over
                reached = True
                w.person.target = w.person.nominal.with_(right_shoulder_pitch=0.05, right_shoulder_abduction=0.1, right_elbow=1.5)
                w.person.rate = 3.5
        result = w.result()
        assert reached and result.status.value == "stopped" and result.reason.startswith("hold base: person_distance")
        assert result.motion["contact"]["violations"] and result.motion["contact"]["min_person_distance"] < 0.02
        assert any(v.startswith("hold base: person_distance") for v in result.motion["violations"])
        assert np.max(np.abs(w.session.robot.q() - w.home)) < 1e-3
        assert [a.outcome for a in w.sim.attempts] == ["failed"]  # counted against the hold here, as a failed motion is
    finally:
        w.close()


@pytest.mark.slow
@pytest.mark.sim
def test_the_free_arm_never_holds_the_worker_back(domain):
    """While ana works unhelped (a wait step) the free arm returns the drill she laid down and goes home. Her
    subtask is done while the arm is on its way home: it closes then, after exactly the work it needed, not when
    the arm arrives (the old way home held her at 99.9 % until then)."""
    from tamp.assistive.model import WAIT
    from tamp.sdk import Step

    w = open_world(domain, WorldConfig("sim", _ana(domain), np.random.default_rng(4), ()))
    try:
        _place_base(w)
        w._set_down("drill", dict(w.settings.set_down))  # as if ana had drilled
        while w.person.moving:
            w._tick()
        label, paths = w.sim.skill.label, _tool_paths(w)
        w.sim.work = 6.0  # s: done after the drill's return (pick and put back, about 5 s), before the arm is home
        result = w.execute(Step(WAIT, (WAIT, label), motion=True))
        assert result.status.value == "succeeded" and "returned the drill to the rack" in result.events
        assert len(paths) == 7 and len(paths[-1]) > 20  # pick (3 motions), return (3), and a real way home
        done = next(s for s in w.sim.history if s.skill == label)
        assert abs(done.duration - 6.0) < 0.05  # her own work, not the arm's chores
    finally:
        w.close()


@pytest.mark.slow
@pytest.mark.sim
def test_a_tool_prepared_when_the_worker_moved_on_is_handed_over_from_where_it_is(domain):
    """ana takes the drill; the free arm prepares the driver the policy expects for fasten(left) next. She finishes
    drilling while it is lifted: the arm does not go home and back, it waits there with the driver (watched for
    her clearance) and the next step hands it over from there, without a pick."""
    from tamp.sdk import Step

    w = open_world(domain, WorldConfig("sim", _ana(domain), np.random.default_rng(4), ()))
    try:
        _at_drill(w)
        w.sim.work = 6.5  # s: done during the driver's pick
        first = w.execute(Step("hand_tool", ("hand_tool_ana", "drill(left)", "hand_tool", "fasten(left)"), motion=True))
        assert first.status.value == "succeeded" and "prepared the driver" in first.events
        assert "ana finished drill(left) in" in " ".join(first.events)
        assert "driver" in w.session.held and np.max(np.abs(w.session.robot.q() - w.home)) > 0.1  # not home
        assert first.motion["min_person_distance"] > 0.02 and first.motion["violations"] == []
        assert w.sim.skill.label == "fasten(left)"  # her ordering (this seed's draw)
        paths = _tool_paths(w)
        lifted = w.session.robot.tool_pose()[:3, 3]
        second = w.execute(Step("hand_tool", ("hand_tool_ana", "fasten(left)"), motion=True))
        assert "the driver was ready in the gripper" in second.events and "ana takes the driver" in second.events
        assert np.linalg.norm(paths[0][0] - lifted) < 1e-3  # the handover starts where the arm waited
    finally:
        w.close()
