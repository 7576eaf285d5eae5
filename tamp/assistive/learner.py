"""The assistant's online learning and decisions: belief over task states, one assistive SMDP per
task state solved by policy iteration, instantiations chosen per leader, layer updates."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Sequence

from .layers import LABELS, Layers
from .model import WAIT, AssistiveModel, Behaviour
from .smdp import assistive_smdp, policy_iteration, q_values
from .state import BenchState, Subtask
from .task import Skill

log = logging.getLogger(__name__)

SIBLING_BONUS = 0.03  # an untried instantiation of a behaviour this leader knows: its best sibling + this x nominal
AFTER = "@after"  # the helping transition from a state after a rejection is a transition of its own


def duration_key(inst: str, after_rejection: bool) -> str:
    return inst + AFTER if after_rejection else inst


@dataclass(frozen=True)
class Choice:
    behaviour: str
    instantiation: str
    target: str  # the ground skill it helps with
    value: float  # expected reward of the behaviour from here (-seconds, plus incentives)
    layers: tuple[tuple[str, float], ...]  # the chosen instantiation's (label, value) on its helping transition
    why: str


class Learner:
    """Mutable: the reward layers of every leader the robot has worked with."""

    def __init__(self, model: AssistiveModel, layers: Layers, labels: Sequence[str] = LABELS):
        self.model, self.layers, self.labels = model, layers, tuple(labels)
        self.absorbed: list[Subtask] = []
        self.drops: list[tuple[str, str, str]] = []  # (leader, skill, behaviour) dropped

    # ------------------------------------------------------------------ belief over task states
    def belief(self, state: BenchState) -> list[tuple[Skill, float]]:
        task = self.model.task
        mask = task.mask(state.atoms)
        applicable = {s.label: s for s in task.applicable(mask)}
        if not applicable:
            return []
        k = len(state.done)
        weights = self.layers.ordering_weights(state.leader, task.orderings)
        prior = {label: 0.0 for label in applicable}
        for order, w in zip(task.orderings, weights):
            if order[:k] == state.done and k < len(order) and order[k] in prior:
                prior[order[k]] += w
        if sum(prior.values()) <= 0:
            prior = {label: 1.0 for label in applicable}
        shown = {label: task.cue_holds(s, state.cues) for label, s in applicable.items() if s.cue is not None}
        post = dict(prior)
        if any(shown.values()):  # naive Bayes over every cued skill: hit for the one next, false alarm for the others
            hit, false = self.layers.cue_rates(state.leader)
            for label in post:
                for other, cue in shown.items():
                    rate = hit if other == label else false
                    post[label] *= rate if cue else 1.0 - rate
        total = sum(post.values())
        return sorted(((applicable[label], p / total) for label, p in post.items() if p > 0), key=lambda x: -x[1])

    # ------------------------------------------------------------------ layers of one transition
    def instantiation_layers(self, skill: Skill, beh: Behaviour, inst_name: str, leader: str,
                             after: bool = False) -> dict[str, float]:
        L = self.layers
        out = {}
        value, src = L.duration_value(leader, skill.label, duration_key(inst_name, after), skill.nominal)
        if src != "own" and after:  # never helped after a rejection here: as from the start of the subtask
            return {**self.instantiation_layers(skill, beh, inst_name, leader, False)}
        if src != "own":
            sibs = [L.duration_value(leader, skill.label, i.name, skill.nominal) for i in beh.instantiations if i.name != inst_name]
            own_sibs = [v for v, s in sibs if s == "own"]
            if own_sibs:
                value = max(own_sibs) + SIBLING_BONUS * skill.nominal
        out["duration"] = value
        inst = beh.instantiation(inst_name)
        n = L.examples_of(skill.label, beh.name, sum(i.examples for i in beh.instantiations))
        out["trainer"] = L.trainer_value(leader, inst.taught_by, n)
        out["rejection"] = L.rejection_value(leader, skill.label, beh.name)
        return out

    def wait_layers(self, skill: Skill, leader: str, after: bool = False) -> dict[str, float]:
        value, src = self.layers.duration_value(leader, skill.label, duration_key(WAIT, after), skill.nominal)
        if src != "own" and after:
            value, _ = self.layers.duration_value(leader, skill.label, WAIT, skill.nominal)
        return {"duration": value}

    def total(self, layers: dict[str, float]) -> float:
        return sum(v for k, v in layers.items() if k in self.labels)

    def best_instantiation(self, skill: Skill, beh: Behaviour, leader: str) -> tuple[str, dict[str, float]]:
        scored = [(self.total(self.instantiation_layers(skill, beh, i.name, leader)), i.name) for i in beh.instantiations]
        best = max(scored)[1]
        return best, self.instantiation_layers(skill, beh, best, leader)

    # ------------------------------------------------------------------ one assistive SMDP
    def solve_state(self, skill: Skill, leader: str, tried: frozenset[str]) -> tuple[dict[str, float], dict[str, tuple[str, dict]]]:
        """Q(start, a) of the assistive SMDP of ``skill`` for ``leader`` (policy iteration), and the
        instantiation each behaviour would use."""
        L = self.layers
        behs = [b for b in self.model.behaviours_for(skill.name) if not L.is_dropped(leader, skill.label, b.name)]
        chosen, accept, done, rej, done_after = {}, {}, {}, {}, {}
        for b in behs:
            inst, layers = self.best_instantiation(skill, b, leader)
            chosen[b.name] = (inst, layers)
            accept[b.name] = L.accept_probability(leader, skill.label, b.name)
            done[b.name] = self.total(layers)
            done_after[b.name] = self.total(self.instantiation_layers(skill, b, inst, leader, True))
            bound = self.model.rejection.detection_time(b.phases[b.worker_phase]) + sum(p.mean for p in b.phases[:b.worker_phase])
            rej[b.name] = L.lost_value(leader, skill.label, b.name, bound) + \
                (layers["rejection"] if "rejection" in self.labels else 0.0)
        wl = self.wait_layers(skill, leader)
        chosen[WAIT] = (WAIT, wl)
        done[WAIT] = self.total(wl)
        done_after[WAIT] = self.total(self.wait_layers(skill, leader, True))
        m = assistive_smdp([b.name for b in behs], WAIT, accept, done, rej, tried=tried & set(chosen), depth=self.model.depth,
                           reward_done_after=done_after)
        _, values, _ = policy_iteration(m)
        return q_values(m, values, tried & set(chosen)), chosen

    def choose(self, state: BenchState) -> tuple[Choice, list[tuple[Skill, float]]]:
        """The (behaviour, target skill) maximising the expected reward over the belief (the seed's
        objective): help meant for one skill does nothing for another, so elsewhere it is worth waiting."""
        belief = self.belief(state)
        tried = frozenset(state.rejected)
        per_skill = [(s, p, *self.solve_state(s, state.leader, tried)) for s, p in belief]
        wait_all = sum(p * q[WAIT] for _, p, q, _ in per_skill)
        best = (wait_all, WAIT, per_skill[0][0], per_skill[0][3])
        for s, p, q, chosen in per_skill:
            for a, qa in sorted(q.items()):
                if a == WAIT:
                    continue
                score = wait_all + p * (qa - q[WAIT])
                if score > best[0] + 1e-9:
                    best = (score, a, s, chosen)
        score, behaviour, skill, chosen = best
        inst, layers = chosen[behaviour]
        parts = ", ".join(f"{k} {v:+.2f}" for k, v in layers.items())
        extra = ""
        if behaviour != WAIT:
            b = self.model.behaviour(behaviour)
            n = self.layers.examples_of(skill.label, b.name, sum(i.examples for i in b.instantiations))
            extra = f"; taught by {b.instantiation(inst).taught_by}, {n} examples, decay {self.layers.settings.decay_of(n):.2f}"
        why = f"{inst} for {skill.label} (belief {dict((s.label, round(p, 2)) for s, p in belief)}): {parts}{extra}"
        return Choice(behaviour, inst, skill.label, score, tuple(layers.items()), why), belief

    def anticipate(self, state: BenchState, choice: Choice) -> tuple[str, str] | None:
        """The retrieval the robot expects to give next, (behaviour, skill), so that it can prepare it while
        its arm is free: the skill most likely to follow ``choice.target`` under the leader's learned orderings
        P(T_pi) (at least even odds) and A_pi's choice there. None when that is not a retrieval."""
        after = self.likely_next(state, choice.target)
        if after is None:
            return None
        nxt, _ = self.choose(after)
        if nxt.behaviour == WAIT or self.model.behaviour(nxt.behaviour).cls != "retrieval":
            return None
        return nxt.behaviour, nxt.target

    def likely_next(self, state: BenchState, target: str) -> BenchState | None:
        """The task state once ``target`` is done, when one next skill has at least even odds there."""
        task = self.model.task
        if target not in {s.label for s in task.skills}:
            return None
        after = BenchState(task.work_atoms(task.apply(task.mask(state.atoms), task.skill(target))), leader=state.leader,
                           done=state.done + (target,))
        belief = self.belief(after)
        return after if belief and belief[0][1] >= 0.5 else None

    # ------------------------------------------------------------------ learning from a finished subtask
    def note_cues(self, state: BenchState, done: str) -> None:
        """The cues shown in ``state`` while the worker went on to do ``done``: evidence of their reliability."""
        task = self.model.task
        cued = [s for s in task.applicable(task.mask(state.atoms)) if s.cue is not None]
        if len(cued) < 2 or done not in {s.label for s in cued}:
            return  # nothing to tell apart
        self.layers.record_cues(state.leader, any(task.cue_holds(s, state.cues) for s in cued if s.label == done),
                                [task.cue_holds(s, state.cues) for s in cued if s.label != done])

    def absorb(self, sub: Subtask) -> list[str]:
        """Update the layers from one finished subtask; returns what changed, in words."""
        self.absorbed.append(sub)
        L, notes = self.layers, []
        skill_name = sub.skill.split("(")[0]
        after = False  # whether a rejection came before in this subtask
        for att, seconds in zip(sub.attempts, sub.transition_seconds()):  # d(s), the lead-in on the first transition
            if att.behaviour == WAIT:
                v = L.update_duration(sub.leader, sub.skill, duration_key(WAIT, after), seconds)
                notes.append(f"R_duration({sub.skill}, wait) = {v:.2f}")
                continue
            beh = self.model.behaviour(att.behaviour)
            if skill_name not in beh.skills or (att.target and att.target != sub.skill):
                continue  # it was meant for another skill (the belief was wrong): says nothing about this one
            if att.outcome in ("rejected", "failed"):  # a failed motion is evidence against it here, as a rejection is
                after = True
                if L.record_attempt(sub.leader, sub.skill, att.behaviour, True, seconds):
                    self.drops.append((sub.leader, sub.skill, att.behaviour))
                    notes.append(f"{att.behaviour} dropped for {sub.skill} ({L.settings.drop_after} rejections in a row)")
                continue
            L.record_attempt(sub.leader, sub.skill, att.behaviour, False, seconds)
            v = L.update_duration(sub.leader, sub.skill, duration_key(att.instantiation, after), seconds)
            notes.append(f"R_duration({sub.skill}, {att.instantiation}) = {v:.2f}")
        return notes

    def finish_episode(self, state: BenchState) -> None:
        if self.model.task.is_goal(self.model.task.mask(state.atoms)) and state.done:
            self.layers.record_ordering(state.leader, state.done)
