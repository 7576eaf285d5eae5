"""Bayesian adaptation against the two-evidence heuristic (a block of ``tamp bench planner``).

Simulated people in the shoe-fitting domain whose preferred speed differs from what the robot
expects, each met for 20 episodes in a row (what one episode taught carries over to the next, as
with the person-profile store). The Bayes arm starts from a prior over the speed levels
(``speed: {prior: ...}``), plans against it and updates it from the person's reactions; the
heuristic arm starts from the prior's most probable level as a stated preference and moves one level
after two adverse reactions in a row. The person reacts as the domain models someone with the true
speed. Per person and arm, over several seeded series: the median number of motions before the first
one at the person's preferred speed (a series that never uses it counts all its motions and is
listed as censored), and the total reward of the 20 episodes as that person experiences it (eq. (1)
for their true preferences, the dead-end penalty for an episode that misses the goal; the median over
series). Development and held-out series are reported apart.
"""

from __future__ import annotations

import statistics
from dataclasses import replace
from pathlib import Path

from ..executive import run_seeded
from ..kinds import load_domain
from ..symbolic.rewards import type_reward

SHOE = Path(__file__).parents[2] / "domains" / "shoe_fitting" / "domain.yaml"
# (the robot's prior over slow / medium / quick, the person's true speed): none matches the prior's mode
CASES = (
    ({"slow": 0.2, "medium": 0.6, "quick": 0.2}, "slow"),
    ({"slow": 0.2, "medium": 0.6, "quick": 0.2}, "quick"),
    ({"slow": 0.6, "medium": 0.3, "quick": 0.1}, "medium"),
    ({"slow": 0.6, "medium": 0.3, "quick": 0.1}, "quick"),
)
EPISODES = 20
DEV_SERIES, HELD_OUT_SERIES = range(10), range(1000, 1010)  # series seeds; episode k of series s: seed 100 s + k


def _users(base, prior: dict[str, float], true: str):
    """(Bayes user, heuristic user) for one case; both simulate a person who prefers ``true``."""
    levels = tuple(prior)
    bayes = replace(base, name=f"prior_{'_'.join(f'{p:g}' for p in prior.values())}_true_{true}",
                    belief_axes=("speed",), belief=tuple(((lv,), p) for lv, p in prior.items()),
                    adaptation="bayes", actual=(("speed", true),))
    bayes = bayes.believing(bayes.belief)
    heuristic = replace(base, name=bayes.name, speed=max(levels, key=prior.get), adaptation="heuristic",
                        actual=(("speed", true),))
    return bayes, heuristic


def _series(domain, user, person, series: int) -> tuple[int, bool, float, int]:
    """(motions before the preferred speed, never used, the person's total reward, goals) over EPISODES episodes."""
    model = domain.model
    motions, first, reward, goals = 0, None, 0.0, 0
    for k in range(EPISODES):
        episode = run_seeded(domain, user, "symbolic", 100 * series + k)
        for line in episode.lines:
            step = line.step
            if step.motion:
                if first is None and step.speed == person.speed:
                    first = motions
                motions += 1
            reward += type_reward(model, person, model.action(step.action), step.speed, step.verbosity)
        goals += episode.succeeded
        reward -= 0.0 if episode.succeeded else model.dead_end_penalty
        user = episode.user  # what this episode taught the robot about the person
    return (motions if first is None else first), first is None, reward, goals


def _arm(domain, user, person, series) -> dict:
    runs = [_series(domain, user, person, s) for s in series]
    return {"median_motions_to_preferred_speed": statistics.median(r[0] for r in runs),
            "series_never_using_it": sum(r[1] for r in runs),
            "median_total_reward": round(statistics.median(r[2] for r in runs), 3),
            "goal_rate": sum(r[3] for r in runs) / (EPISODES * len(runs))}


def _compare(domain, series) -> dict:
    base = domain.default_user()
    out = {}
    for prior, true in CASES:
        bayes, heuristic = _users(base, prior, true)
        person = bayes.simulated()
        row = {"prior": prior, "true_speed": true, "bayes": _arm(domain, bayes, person, series),
               "heuristic": _arm(domain, heuristic, person, series)}
        b, h = row["bayes"], row["heuristic"]
        row["bayes_no_worse"] = (b["median_motions_to_preferred_speed"] <= h["median_motions_to_preferred_speed"]
                                 and b["median_total_reward"] >= h["median_total_reward"])
        out[bayes.name] = row
    return out


def run(quick: bool = False) -> dict:
    domain = load_domain(SHOE)
    dev = _compare(domain, DEV_SERIES[:3] if quick else DEV_SERIES)
    held = _compare(domain, HELD_OUT_SERIES[:3] if quick else HELD_OUT_SERIES)
    return {"domain": "shoe_fitting", "episodes_per_series": EPISODES, "series": len(DEV_SERIES[:3] if quick else DEV_SERIES),
            "development": dev, "held_out": held,
            "targets": {"bayes_no_worse_on_every_user": all(r["bayes_no_worse"] for r in (*dev.values(), *held.values()))}}
