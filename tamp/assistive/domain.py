"""The workbench assistant behind the kind SDK: domain, planner, policy, the layer-learning adapter,
scripted events and the person's profile (``Personal``)."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

from ..errors import InputError
from ..sdk import (Budget, DataChecked, Domain, DomainInfo, Expected, Learnable, Limits, Personal, Planner, PlanResult, PlanStats,
                   PlanStatus, Policy, PolicyRow, Progress, SceneChecked, Step, StepResult, Tabulated, UserAdapter, UserInfo,
                   WorldSpec)
from ..yamlsource import YList, YMap, inside_domain
from .layers import LABELS, Layers
from .learner import Learner
from .model import WAIT, AssistiveModel
from .state import BenchState
from .workers import Worker, load_worker

log = logging.getLogger(__name__)


def _symbolic_world(domain: "AssistiveDomain", config):
    from .world_symbolic import SymbolicBench

    return SymbolicBench(domain.model, config)


def _sim_world(domain: "AssistiveDomain", config):
    from .world_sim import SimBench

    return SimBench(domain.model, config)


SYMBOLIC_WORLD = WorldSpec("symbolic", "simulated workers' durations sampled in numpy; fast", _symbolic_world)
SIM_WORLD = WorldSpec("sim", "pybullet: the arm and a standing worker at the bench, reactions from YAML", _sim_world, motion=True)


@dataclass(frozen=True)
class LeaderSwitch:
    """A scripted event: after the worker's ``after``-th subtask of the episode another worker leads."""

    after: int
    worker: Worker


class AssistPolicy(Policy, Tabulated):
    def __init__(self, domain: "AssistiveDomain", learner: Learner, stats: PlanStats, leader: str = ""):
        self.domain, self.learner, self.stats, self.leader = domain, learner, stats, leader
        self.last_choice = None

    def table(self) -> list[PolicyRow]:
        """A_pi: the first choice in each task state (the state where that skill is next in an ordering,
        its cues showing), for the leader the policy was solved for."""
        task, rows, seen = self.domain.model.task, [], set()
        for order in task.orderings:
            for k, label in enumerate(order):
                if label in seen:
                    continue
                seen.add(label)
                skill = task.skill(label)
                from .simulation import WorkerSim

                cues = WorkerSim._cues_of(None, skill)  # the cue atoms the skill shows
                state = BenchState(task.work_atoms(task.state_after(order, k)), frozenset(cues), self.leader, (), order[:k])
                choice, _ = self.learner.choose(state)
                step = Step(choice.behaviour, (choice.instantiation, choice.target), motion=choice.behaviour != WAIT)
                rows.append(PolicyRow((label,), step, choice.value, 1.0, False, float(len(order) - k)))
        return rows

    def decide(self, state: BenchState) -> Step | None:
        if self.domain.is_goal(state):
            return None
        choice, _ = self.learner.choose(state)
        self.last_choice = choice
        ahead = self.learner.anticipate(state, choice)  # what to prepare while the arm is free (the world may)
        return Step(choice.behaviour, (choice.instantiation, choice.target, *(ahead or ())), motion=choice.behaviour != WAIT)

    def expected(self, state: BenchState, step: Step) -> Sequence[Expected]:
        choice, belief = self.learner.choose(state)
        task = self.domain.model.task
        out = []
        p_rej = 0.0
        for skill, p in belief:
            accept = 1.0 if step.action == WAIT else self.learner.layers.accept_probability(state.leader, skill.label, step.action)
            if step.action != WAIT and (skill.name not in self.domain.model.behaviour(step.action).skills
                                        or (len(step.args) > 1 and step.args[1] != skill.label)):
                accept = 0.0
            after = task.work_atoms(task.apply(task.mask(state.atoms), skill))
            nxt = BenchState(after, leader=state.leader)
            out.append(Expected(p * accept, f"{skill.label} done; {choice.why}", nxt, "waited" if step.action == WAIT else "helped"))
            p_rej += p * (1.0 - accept)
        if p_rej > 0:
            out.append(Expected(p_rej, f"{step.action} rejected (stalled progress)",
                                BenchState(state.atoms, leader=state.leader, rejected=state.rejected + (step.action,)), "rejected"))
        return out


class AssistPlanner(Planner):
    def __init__(self, domain: "AssistiveDomain", learner: Learner):
        self.domain, self.learner = domain, learner

    def solve(self, state: BenchState, budget: Budget | None = None) -> PlanResult:
        t0 = time.perf_counter()
        belief = self.learner.belief(state) if not self.domain.is_goal(state) else []
        n_states = 0
        value = 0.0
        if belief:
            choice, _ = self.learner.choose(state)
            value = choice.value
            n_states = len(belief)
        stats = PlanStats(time.perf_counter() - t0, n_states, value, 1.0 if self.domain.model.task.orderings else 0.0,
                          float(len(self.domain.model.task.orderings[0]) - len(state.done)) if self.domain.model.task.orderings else 0.0,
                          "assistive SMDP per task state, policy iteration")
        return PlanResult(PlanStatus.SOLVED, stats, AssistPolicy(self.domain, self.learner, stats, state.leader))


class LayerAdapter(UserAdapter):
    """Learns the reward layers from every finished subtask the world reports (durations, rejections)."""

    def __init__(self, learner: Learner):
        self.learner = learner

    def update(self, state: BenchState, step: Step, expected, observed: BenchState, result: StepResult):
        if len(observed.history) < len(state.history):
            return None
        for sub in observed.history[len(state.history):]:
            self.learner.note_cues(state, sub.skill)  # the cues seen before the subtask's last step
            for note in self.learner.absorb(sub):
                log.info("%s", note)
        self.learner.finish_episode(observed)
        return None


class AssistiveDomain(Domain, Learnable, Personal, SceneChecked, DataChecked):
    def __init__(self, model: AssistiveModel, labels: Sequence[str] = LABELS):
        self.model = model
        self.labels = tuple(labels)
        t = model.task
        self._info = DomainInfo(
            name=model.name, kind="assistive-smdp", source=model.source,
            summary=(f"{len(t.skills)} worker skills, {len(t.edges)} dual edges, {len(t.orderings)} orderings, "
                     f"{len(model.behaviours)} behaviours, "
                     f"{sum(len(b.instantiations) for b in model.behaviours)} instantiations"),
            actions=tuple(b.name for b in model.behaviours) + (WAIT,),
            outcomes=("helped", "rejected", "waited"),
            limits=Limits(max_steps=model.max_steps, max_replans=model.max_replans))
        self._learners: dict[int, tuple[Worker, Learner]] = {}

    @property
    def info(self) -> DomainInfo:
        return self._info

    # -- learning state per user object
    def learner(self, user: Worker) -> Learner:
        entry = self._learners.get(id(user))
        if entry is None or entry[0] is not user:
            layers = Layers.from_json(self.model.layers, user.remembered())
            entry = (user, Learner(self.model, layers, self.labels))
            self._learners[id(user)] = entry
        return entry[1]

    def planner(self, user: Worker) -> AssistPlanner:
        return AssistPlanner(self, self.learner(user))

    def adapter(self, user: Worker) -> LayerAdapter:
        return LayerAdapter(self.learner(user))

    def initial_state(self, user: Worker) -> BenchState:
        return BenchState(self.model.task.work_atoms(self.model.task.init), leader=user.name)

    def is_goal(self, state: BenchState) -> bool:
        return self.model.task.is_goal(self.model.task.mask(state.atoms))

    def same_state(self, a: BenchState, b: BenchState) -> bool:
        return a.atoms == b.atoms and a.rejected == b.rejected and a.leader == b.leader

    def describe_state(self, state: BenchState) -> Any:
        return state.to_json()

    # -- users
    def load_user(self, path: Path) -> Worker:
        return load_worker(Path(path), tuple(b.name for b in self.model.behaviours),
                           tuple(sorted({s.name for s in self.model.task.skills})))

    def default_user(self) -> Worker:
        users = self.source.parent / "users"
        for name in ("default.yaml", "ana.yaml"):
            if (users / name).exists():
                return self.load_user(users / name)
        return Worker("worker")

    def user_info(self, user: Worker) -> UserInfo:
        return UserInfo(user.name, {})

    def load_events(self, node, source: Path) -> tuple[LeaderSwitch, ...]:
        if not node:
            return ()
        if not isinstance(node, YList):
            raise InputError.at(source, *(getattr(node, "pos", None) or (None, None)), "events: must be a list",
                                "write events: [{after_subtask: 2, leader: ../users/ben.yaml}]")
        out = []
        for i, ev in enumerate(node):
            pos = node.where(i) or (None, None)
            if not isinstance(ev, YMap) or set(ev) != {"after_subtask", "leader"}:
                raise InputError.at(source, *pos, "an event of a workbench scenario is {after_subtask: N, leader: WORKER_FILE}",
                                    "write e.g. - {after_subtask: 2, leader: ../users/ben.yaml}")
            n = ev["after_subtask"]
            if not isinstance(n, int) or isinstance(n, bool) or n < 1:
                raise InputError.at(source, *(ev.where("after_subtask") or pos), "after_subtask: must be a whole number >= 1",
                                    "write after_subtask: 2")
            path = inside_domain(ev["leader"], source, ev.where("leader"), "leader")
            if not path.exists():
                raise InputError.at(source, *(ev.where("leader") or pos), f"no worker file {ev['leader']}",
                                    "give the path of a worker file relative to the scenario")
            out.append(LeaderSwitch(n, self.load_user(path)))
        return tuple(out)

    # -- profiles (Personal)
    def remember(self, user: Worker, policy: Policy | None) -> dict[str, Any]:
        learner = policy.learner if isinstance(policy, AssistPolicy) else self.learner(user)
        return {"format": 1, "leader": user.name, "layers": learner.layers.to_json()}

    def recall(self, user: Worker, profile: Mapping[str, Any]) -> Worker:
        if profile.get("format") != 1 or not isinstance(profile.get("layers"), Mapping):
            raise ValueError("not a workbench profile (expected format 1 with layers)")
        try:
            Layers.from_json(self.model.layers, profile["layers"])
        except (ValueError, TypeError, IndexError, KeyError) as exc:
            raise ValueError(f"the stored reward layers cannot be read: {exc}") from None
        return user.with_memory(profile["layers"])

    # -- learning (primitives of the behaviours)
    def learn(self, progress: Progress, force: bool = False, plot: bool = False) -> list[str]:
        from ..learning import learn_domain

        results = learn_domain(self.source.parent, dict(self.model.primitives), plot=plot, force=force, progress=progress)
        return [str(r) for r in results]

    def check_data(self) -> None:
        from ..learning import check_demos
        from .simulation import read_sim_settings

        read_sim_settings(self.model)  # both worlds read simulation.yaml
        check_demos(self.source.parent, dict(self.model.primitives))

    def stale_artifacts(self, world: str) -> list[str]:
        if world == SYMBOLIC_WORLD.name or not self.model.primitives:
            return []
        from ..learning import stale_primitives

        return stale_primitives(self.source.parent, dict(self.model.primitives))

    def check_scene(self) -> None:
        """Every behaviour's target is a frame of the scene (an object, a body point or a scene point)."""
        if self.model.scene is None:
            return
        from robots.person import person_geometry
        from robots.scene import load_scene

        from ..symbolic.worlds.sensing import _line_of

        scene = load_scene(self.model.scene)
        names = {o.name for o in scene.objects}
        if scene.person is not None:
            names |= {p.name for p in scene.person.points} | set(person_geometry(scene.person.posture, (0, 0, 0), 0.0)[1])
        for b in self.model.behaviours:
            if b.target is not None and b.target not in names:
                raise InputError.at(self.source, _line_of(self.source, f"target: {{frame: {b.target}"), None,
                                    f"behaviour '{b.name}' goes to the frame '{b.target}', which the scene does not have",
                                    f"use one of: {', '.join(sorted(names))} (or add it to {self.model.scene.name})")

    def worlds(self) -> tuple[WorldSpec, ...]:
        return (SYMBOLIC_WORLD, SIM_WORLD) if self.model.scene is not None else (SYMBOLIC_WORLD,)
