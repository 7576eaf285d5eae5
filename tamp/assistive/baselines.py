"""Fixed assistive policies for comparison: no assistance, the best non-personalised mapping, and an
oracle that knows the worker's durations. They run in the same worlds as the learner."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..sdk import Step, WorldConfig
from .layers import Layers
from .learner import Learner
from .model import WAIT, AssistiveModel
from .simulation import SimSettings, oracle_duration
from .workers import Worker

Mapping_ = dict[str, tuple[str, str]]  # skill label -> (behaviour, instantiation)


def options(model: AssistiveModel, skill_name: str) -> list[tuple[str, str]]:
    out = [(WAIT, WAIT)]
    for b in model.behaviours_for(skill_name):
        out.extend((b.name, i.name) for i in b.instantiations)
    return out


def oracle_mapping(model: AssistiveModel, worker: Worker, settings: SimSettings) -> Mapping_:
    return {s.label: min(options(model, s.name), key=lambda o: oracle_duration(model, worker, settings, s, *o))
            for s in model.task.skills}


def best_fixed_mapping(model: AssistiveModel, workers: Sequence[Worker], settings: SimSettings) -> Mapping_:
    """The one mapping for everybody with the least mean expected time over the workers."""
    return {s.label: min(options(model, s.name),
                         key=lambda o: float(np.mean([oracle_duration(model, w, settings, s, *o) for w in workers])))
            for s in model.task.skills}


def no_assistance(model: AssistiveModel) -> Mapping_:
    return {s.label: (WAIT, WAIT) for s in model.task.skills}


def run_fixed(domain, worker: Worker, mapping: Mapping_, world: str, seed: int, events: tuple = (),
              violations: list | None = None, results: list | None = None) -> float:
    """Task time of one episode in which the robot applies ``mapping`` to its most likely task state
    (the belief with uniform orderings), and waits after a rejection. Like the learner it tells the world the
    retrieval it expects next (the mapping's choice in the next state when that has even odds or better), so
    the sim world's arm can prepare the tool: the comparison is of the policies, not of that anticipation."""
    from ..worlds import open_world

    model = domain.model
    belief = Learner(model, Layers(model.layers))
    w = open_world(domain, WorldConfig(world, worker, np.random.default_rng(seed), events))
    try:
        state = w.observe().state
        for _ in range(model.max_steps):
            if domain.is_goal(state):
                break
            if state.rejected:
                step = Step(WAIT, (WAIT,))
            else:
                top = belief.belief(state)[0][0]
                b, i = mapping[top.label]
                after = belief.likely_next(state, top.label)
                nb = mapping[belief.belief(after)[0][0].label][0] if after is not None else WAIT
                ahead = (nb, belief.belief(after)[0][0].label) if nb != WAIT and model.behaviour(nb).cls == "retrieval" else ()
                step = Step(b, (i, top.label, *ahead), motion=b != WAIT)
            result = w.execute(step)
            if results is not None:
                results.append(result)
            if violations is not None:
                violations.extend(result.motion.get("violations", []))
                if result.status.value in ("stopped", "failed"):
                    violations.append(f"step {result.status.value}: {result.reason}")
            state = w.observe().state
        return float(state.clock)
    finally:
        w.close()


def expected_time(model: AssistiveModel, worker: Worker, settings: SimSettings, mapping: Mapping_) -> float:
    """Expected task time of ``mapping`` along the worker's preferred ordering (no noise)."""
    return float(sum(oracle_duration(model, worker, settings, s, *mapping[s.label]) for s in model.task.skills))

