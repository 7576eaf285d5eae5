"""An independent transcription of Canal's RDDL shoe-fitting model (gerardcanal/SoPS, domains/
shoe_fitting_domain.rddl + shoe_fitting_instance.rddl + shoe.pref) and its exact finite-horizon
optimum by backward induction over the enumerated MDP.

Written from the RDDL, not from tamp's YAML: actions carry both of Canal's parameters (speed and
force over t_threelevel), the noop (-50) exists, the request actions and every preference rule
(force, motor ability, petitions) are here, and the reward is Canal's if-else chain. The sf_*
"workaround" fluents only record the last action (nothing reads them), so they are left out.
"""

from __future__ import annotations

from functools import lru_cache
from itertools import product

SHOES, FEET = ("left_shoe", "right_shoe"), ("left_foot", "right_foot")
CORRECT = {("left_shoe", "left_foot"), ("right_shoe", "right_foot")}
RIGHT_FOOT, LEFT_FOOT = {"right_foot"}, {"left_foot"}
THREE = ("tl_unknown", "low", "med", "high")
GOAL_REWARD, HORIZON = 50.0, 16
APPROACH = ("approachTop", "approachLeft", "approachRight", "approachCenter", "approachBottom")
INSERT = ("insertStraight", "insertCurved", "insertRight", "insertLeft")
RELEASE = ("releaseSimple", "releasePush")
INIT = frozenset({("foot_reachable", "right_foot"), ("foot_reachable", "left_foot"),
                  ("foot_visible", "left_foot"), ("foot_visible", "right_foot")})

DEFAULT_PREFS = {"p_speed": "tl_unknown", "p_force": "tl_unknown", "p_information_providing": "ip_unknown",
                 "p_petitions": "p_unknown", "p_motor_rightleg": "tl_unknown", "p_motor_leftleg": "tl_unknown",
                 "p_motor_rightfoot": "tl_unknown", "p_motor_leftfoot": "tl_unknown"}


def actions():
    """Every ground action: (name, args, speed, force)."""
    out = [("noop", (), None, None), ("inform", (), None, None), ("goal", (), None, None)]
    out += [(r, (f,), None, None) for r in ("requestReachable", "requestVisible") for f in FEET]
    for sp, fo in product(THREE, THREE):
        out += [("graspShoe", (s,), sp, fo) for s in SHOES]
        out += [(a, (f,), sp, fo) for a in APPROACH for f in FEET]
        out += [(a, (s, f), sp, fo) for a in INSERT + RELEASE for s in SHOES for f in FEET]
    return out


def applicable(s: frozenset, a) -> bool:
    name, args = a[0], a[1]
    if name == "noop":
        return True
    if ("goal_reached",) in s:
        return False
    if name == "graspShoe":
        (sh,) = args
        return not any(("shoe_grasped", x) in s for x in SHOES) and not any(("shoe_fitted", sh, f) in s for f in FEET)
    if name in APPROACH:
        (f,) = args
        return (("foot_reachable", f) in s and ("close_to_foot", f) not in s
                and any(("shoe_grasped", x) in s and (x, f) in CORRECT for x in SHOES))
    if name in INSERT:
        sh, f = args
        return (("close_to_foot", f) in s and ("foot_reachable", f) in s and ("shoe_fitted", sh, f) not in s
                and ("shoe_grasped", sh) in s and (sh, f) in CORRECT)
    if name in RELEASE:
        sh, f = args
        return ("shoe_grasped", sh) in s and ("shoe_fitted", sh, f) in s and ("foot_reachable", f) in s
    if name == "inform":
        return ("interacted",) not in s
    if name == "requestReachable":
        (f,) = args
        return ("interacted",) not in s and ("foot_reachable", f) not in s and ("foot_visible", f) in s
    if name == "requestVisible":
        (f,) = args
        return ("interacted",) not in s and ("foot_visible", f) not in s
    if name == "goal":
        return all(any(("shoe_fitted", x, f) in s and ("shoe_grasped", x) not in s for x in SHOES) for f in FEET)
    raise ValueError(name)


def step(s: frozenset, a) -> frozenset:
    """The cpfs block."""
    name, args = a[0], a[1]
    n = set(s)
    if name == "graspShoe":
        n.add(("shoe_grasped", args[0]))
    if name in RELEASE:
        n.discard(("shoe_grasped", args[0]))
        n.discard(("close_to_foot", args[1]))
    if name in INSERT:
        n.add(("shoe_fitted", *args))
    if name in APPROACH:
        n.add(("close_to_foot", args[0]))
    if name == "requestReachable":
        n.add(("foot_reachable", args[0]))
    if name == "requestVisible":
        n.add(("foot_visible", args[0]))
    if name in ("inform", "requestReachable", "requestVisible"):
        n.add(("interacted",))
    elif name in APPROACH + INSERT + RELEASE or name == "graspShoe":
        n.discard(("interacted",))
    if name == "goal":
        n.add(("goal_reached",))
    return frozenset(n)


def reward(s: frozenset, a, p: dict) -> float:
    """Canal's reward: the RDDL if-else chain (with the .pref rules inlined)."""
    name, args, sp, fo = a
    ps, pf, info, pet = p["p_speed"], p["p_force"], p["p_information_providing"], p["p_petitions"]
    goal_reached = ("goal_reached",) in s
    f = args[-1] if name in APPROACH + INSERT + RELEASE else None
    right, left = f in RIGHT_FOOT, f in LEFT_FOOT
    known_mismatch = (sp != ps and ps != "tl_unknown") or (fo != pf and pf != "tl_unknown")
    if not goal_reached and name == "goal":
        return GOAL_REWARD
    if goal_reached:
        return 0.0
    if name == "noop":
        return -50.0
    rules = {
        "inform": [(info == "ip_always", 15), (info == "ip_randomly", 0), (info == "ip_never", -3),
                   ((pf == "high" or ps == "high") and info == "ip_wneeded", -3)],
        "requestReachable": [(pet == "p_always", 15), (pet == "p_never", -15),
                             ((pf == "high" or ps == "high") and pet == "p_wdanger", 0)],
        "graspShoe": [(sp == ps or ps == "tl_unknown", 10)],
        "approachTop": [((sp == "low" and ps == sp) or (left and p["p_motor_leftleg"] == "low"), 5),
                        ((sp == "low" and ps == sp) or (right and p["p_motor_rightleg"] == "low"), 5), (sp != ps, -3)],
        "approachLeft": [(sp == ps and left and p["p_motor_leftfoot"] == "low" and p["p_motor_leftleg"] == "med", 5),
                         (sp != ps, -3)],
        "approachRight": [(sp == ps and right and p["p_motor_rightfoot"] == "low" and p["p_motor_rightleg"] == "med", 5),
                          (sp != ps, -3)],
        "approachBottom": [(sp == ps and sp != "high" and right and p["p_motor_rightleg"] == "high", 5),
                           (sp == ps and sp != "high" and left and p["p_motor_leftleg"] == "high", 5), (sp != ps, -3)],
        "approachCenter": [(sp == ps and right and p["p_motor_rightleg"] == "med", 5),
                           (sp == ps and left and p["p_motor_leftleg"] == "med", 5), (sp != ps, -3)],
        "insertStraight": [(sp == ps and right and (p["p_motor_rightfoot"] == "low" or (pf == "low" and fo == pf)), 5),
                           (sp == ps and left and (p["p_motor_leftfoot"] == "low" or (pf == "low" and fo == pf)), 5),
                           (known_mismatch, -3)],
        "insertCurved": [(right and p["p_motor_rightfoot"] == "high" and pf != "low" and fo == pf and sp == ps and sp != "high", 5),
                         (left and p["p_motor_leftfoot"] == "high" and pf != "low" and fo == pf and sp == ps and sp != "high", 5),
                         (known_mismatch, -3)],
        "insertRight": [(right and p["p_motor_rightfoot"] == "low" and ps != "high" and sp == ps, 5), (known_mismatch, -3)],
        "insertLeft": [(left and p["p_motor_leftfoot"] == "low" and ps != "high" and sp == ps, 5), (known_mismatch, -3)],
        "releaseSimple": [(sp == ps and ((fo == "low" and fo == pf) or p["p_motor_rightfoot"] == "low"
                                         or p["p_motor_leftfoot"] == "low"), 5), (known_mismatch, -3)],
        "releasePush": [(sp == ps and pf == fo and fo in ("med", "high") and right
                         and p["p_motor_rightfoot"] in ("med", "high"), 5),
                        (sp == ps and pf == fo and fo in ("med", "high") and left
                         and p["p_motor_leftfoot"] in ("med", "high"), 5), (known_mismatch, -3)],
    }
    rules["requestVisible"] = rules["requestReachable"]
    for holds, value in rules.get(name, []):
        if holds:
            return float(value)
    return -1.0


class Optimum:
    """V*_t and Q*_t of the finite-horizon MDP under a mixture of preference settings (weights sum to 1)."""

    def __init__(self, mixture: list[tuple[dict, float]]):
        self.mixture = [({**DEFAULT_PREFS, **p}, w) for p, w in mixture]
        self.actions = actions()

    def expected_reward(self, s, a) -> float:
        return sum(w * reward(s, a, p) for p, w in self.mixture)

    def q(self, t: int, s: frozenset, a) -> float:
        return self.expected_reward(s, a) + self.value(t + 1, step(s, a))

    @lru_cache(maxsize=None)
    def value(self, t: int, s: frozenset) -> float:
        if t >= HORIZON:
            return 0.0
        return max(self.q(t, s, a) for a in self.actions if applicable(s, a))
