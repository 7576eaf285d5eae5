"""The handover policy-search domain as immutable data, parsed and checked from YAML (all problems at once)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import Collector, did_you_mean
from ..yamlsource import YList, YMap, inside_domain

TOP_KEYS = ("domain", "kind", "description", "scene", "frame", "hand", "groups", "basis", "latent_dim", "costs",
            "learning", "demos", "tracking_noise", "robot", "users", "default_user")
FRAMES = ("person", "pelvis", "neck")  # body frames with the person frame's axes
HANDS = ("left_hand",)
GROUP_AXES = {"arm": ("x", "y", "z"), "base": ("x",)}  # the base is a 1-D prismatic joint along its rail
METHODS = ("slsps", "full-dimensional", "cma-es")


@dataclass(frozen=True)
class Basis:
    count: int = 10
    duration: float = 2.5
    steps: int = 100
    width: float = 1.0


@dataclass(frozen=True)
class Costs:
    jerk_weight: float = 0.0
    end_rate: float = 1.0
    jerk_unit: float = 10.0
    correlation_weight: float = 0.0  # of R, the reconstructed correlation cost (primitives/handover/costs.py)


@dataclass(frozen=True)
class Learning:
    method: str = "slsps"
    iterations: int = 8
    rollouts: int = 10
    first_rollouts: int = 20
    initial_std: float = 0.05
    min_std: float = 0.004
    beta: float = 8.0
    keep: int = 10
    vb_iterations: int = 30
    correlation: float = 0.25
    condition: bool = True  # condition each rollout on the person's observed hand and position
    patience: int = 10  # rollouts without the hand ever moving before the person counts as not reaching
    seed: int = 0
    smoothing: float = 0.0  # jerk prior on the mean update (primitives/handover/slsps.py: smoothed_step)


@dataclass(frozen=True)
class RobotSpec:
    reach: float = 0.80  # m from the arm's shoulder
    min_reach: float = 0.25
    shoulder_height: float = 0.63
    base_range: tuple[float, float] = (0.0, 0.8)
    start: tuple[float, float, float] = (0.42, 0.0, 0.90)  # the tool's start, world frame (robot base at 0)
    mobile_robot: str = "panda_rail"  # the sim world's robot description with a mobile base (a rail joint)
    reach_map: Path | None = None  # where the arm can offer the object (tamp/policy_search/reach_map.py); None: the ball only


@dataclass(frozen=True)
class Spec:
    name: str
    source: Path
    description: str
    scene: Path | None
    frame: str
    hand: str
    groups: tuple[tuple[str, tuple[str, ...]], ...]
    basis: Basis
    latent_dim: int
    costs: Costs
    learning: Learning
    demos: Path
    tracking_noise: float
    robot: RobotSpec
    users: Path
    default_user: str

    def dofs(self, mobile: bool) -> tuple[tuple[str, tuple[int, ...]], ...]:
        """The parameter groups in use as (name, rows of Theta): the base group only with a mobile base."""
        out, row = [], 0
        for name, axes in self.groups:
            if name == "base" and not mobile:
                continue
            out.append((name, tuple(range(row, row + len(axes)))))
            row += len(axes)
        return tuple(out)

    def arm_axes(self) -> tuple[int, ...]:
        axes = dict(self.groups).get("arm", ())
        return tuple("xyz".index(a) for a in axes)


def _number(c: Collector, node: YMap, key: str, default: float, *, minimum: float | None = None,
            positive: bool = False, integer: bool = False, example: str = "") -> Any:
    if key not in node:
        return default
    v = node[key]
    ok = not isinstance(v, bool) and isinstance(v, int if integer else (int, float))
    if ok and positive and v <= 0:
        ok = False
    if ok and minimum is not None and v < minimum:
        ok = False
    if not ok:
        what = "a whole number" if integer else "a number"
        bound = " > 0" if positive else (f" >= {minimum:g}" if minimum is not None else "")
        c.error(node.where(key), f"{key}: must be {what}{bound} (got {v!r})", f"write e.g. '{key}: {example or default}'")
        return default
    return int(v) if integer else float(v)


def _section(c: Collector, node: YMap, key: str, known: tuple[str, ...]) -> YMap:
    sub = node.get(key)
    if sub is None:
        return YMap()
    if not isinstance(sub, YMap):
        c.error(node.where(key), f"{key}: must be a mapping", f"keys: {', '.join(known)}")
        return YMap()
    c.unknown_keys(sub, known, f"{key}:")
    return sub


def parse_spec(node: YMap, source: Path, c: Collector) -> Spec:
    c.unknown_keys(node, TOP_KEYS, "a policy-search domain")
    base = source.parent
    frame = str(node.get("frame", "person"))
    if frame not in FRAMES:
        c.error(node.where("frame"), f"unknown frame '{frame}'{did_you_mean(frame, FRAMES)}",
                f"the trajectory is expressed in one of the person's frames: {', '.join(FRAMES)}")
    hand = str(node.get("hand", "left_hand"))
    if hand not in HANDS:
        c.error(node.where("hand"), f"unknown hand frame '{hand}'{did_you_mean(hand, HANDS)}",
                f"the simulated person reaches with: {', '.join(HANDS)}")
    groups = _groups(c, node)
    b = _section(c, node, "basis", ("count", "duration", "steps", "width"))
    basis = Basis(_number(c, b, "count", 10, minimum=2, integer=True), _number(c, b, "duration", 2.5, positive=True),
                  _number(c, b, "steps", 100, minimum=10, integer=True), _number(c, b, "width", 1.0, positive=True))
    n_params = sum(len(a) for _, a in groups)
    latent = _number(c, node, "latent_dim", 2, minimum=1, integer=True)
    if n_params and latent > n_params:
        c.error(node.where("latent_dim"), f"latent_dim: {latent} is larger than the {n_params} parameters per basis "
                f"function of the groups", f"use latent_dim: 1 to {n_params}")
    k = _section(c, node, "costs", ("jerk_weight", "end_rate", "jerk_unit", "correlation_weight"))
    costs = Costs(_number(c, k, "jerk_weight", 0.0, minimum=0.0), _number(c, k, "end_rate", 1.0, positive=True),
                  _number(c, k, "jerk_unit", 10.0, positive=True), _number(c, k, "correlation_weight", 0.0, minimum=0.0))
    lk = ("method", "iterations", "rollouts", "first_rollouts", "initial_std", "min_std", "beta", "keep",
          "vb_iterations", "correlation", "condition", "patience", "seed", "smoothing")
    lnode = _section(c, node, "learning", lk)
    method = str(lnode.get("method", "slsps"))
    if method not in METHODS:
        c.error(lnode.where("method"), f"unknown method '{method}'{did_you_mean(method, METHODS)}",
                f"use one of: {', '.join(METHODS)}")
    cond = lnode.get("condition", True)
    if not isinstance(cond, bool):
        c.error(lnode.where("condition"), "condition: must be true or false", "write 'condition: true'")
        cond = True
    learning = Learning(method, _number(c, lnode, "iterations", 8, minimum=1, integer=True),
                        _number(c, lnode, "rollouts", 10, minimum=1, integer=True),
                        _number(c, lnode, "first_rollouts", 20, minimum=1, integer=True),
                        _number(c, lnode, "initial_std", 0.05, positive=True),
                        _number(c, lnode, "min_std", 0.004, positive=True),
                        _number(c, lnode, "beta", 8.0, positive=True), _number(c, lnode, "keep", 10, minimum=2, integer=True),
                        _number(c, lnode, "vb_iterations", 30, minimum=1, integer=True),
                        _number(c, lnode, "correlation", 0.25, minimum=0.0), bool(cond),
                        _number(c, lnode, "patience", 10, minimum=1, integer=True),
                        _number(c, lnode, "seed", 0, minimum=0, integer=True),
                        _number(c, lnode, "smoothing", 0.0, minimum=0.0))
    r = _section(c, node, "robot", ("reach", "min_reach", "shoulder_height", "base_range", "start", "mobile_robot",
                                    "reach_map"))
    robot = RobotSpec(_number(c, r, "reach", 0.8, positive=True), _number(c, r, "min_reach", 0.25, minimum=0.0),
                      _number(c, r, "shoulder_height", 0.63, positive=True),
                      _vector(c, r, "base_range", (0.0, 0.8), 2), _vector(c, r, "start", (0.42, 0.0, 0.90), 3),
                      str(r.get("mobile_robot", "panda_rail")), _reach_map(c, r, base))
    if robot.base_range[1] < robot.base_range[0]:
        c.error(r.where("base_range"), "base_range: the upper end is below the lower", "write base_range: [0.0, 0.8]")
    demos = inside_domain(node.get("demos", "demos/handover.npz"), base / "domain.yaml", node.where("demos"), "demos")
    if not demos.exists():
        c.error(node.where("demos"), f"demonstrations not found: {demos}",
                "generate them: python -m primitives.handover.teacher --out " + str(demos))
    users = inside_domain(node.get("users", "users"), base / "domain.yaml", node.where("users"), "users")
    default_user = str(node.get("default_user", "subject1"))
    if not default_user.isidentifier() or len(default_user) > 100:
        c.error(node.where("default_user"), f"default_user: {default_user[:60]!r} is not a user name",
                "name one of the files in users/ (without .yaml)")
    elif not (users / f"{default_user}.yaml").exists():
        c.error(node.where("default_user"), f"default_user: no file {users / (default_user + '.yaml')}",
                "name one of the files in users/ (without .yaml)")
    scene = inside_domain(node["scene"], base / "domain.yaml", node.where("scene"), "scene") if "scene" in node else None
    if scene is not None and not scene.exists():
        c.error(node.where("scene"), f"scene file not found: {scene}", "write scene: scene.yaml")
    noise = _number(c, node, "tracking_noise", 0.02, minimum=0.0)
    return Spec(str(node.get("domain", source.parent.name)), source, str(node.get("description", "")), scene, frame,
                hand, groups, basis, latent, costs, learning, demos, noise, robot, users, default_user)


def _groups(c: Collector, node: YMap) -> tuple[tuple[str, tuple[str, ...]], ...]:
    g = node.get("groups")
    fix = "write groups: {arm: [x, y, z], base: [x]}"
    if not isinstance(g, YMap) or not g:
        c.error(node.where("groups") if "groups" in node else node.where(), "groups: must map parameter groups to axes", fix)
        return ()
    out = []
    for name, axes in g.items():
        if name not in GROUP_AXES:
            c.error(g.where_key(name), f"unknown parameter group '{name}'{did_you_mean(name, GROUP_AXES)}",
                    "groups are: arm (axes x, y, z of the person frame), base (x: the 1-D prismatic base)")
            continue
        allowed = GROUP_AXES[name]
        if not isinstance(axes, YList) or not axes:
            c.error(g.where(name), f"{name}: must list its axes", f"write {name}: [{', '.join(allowed)}]")
            continue
        for i, a in enumerate(axes):
            if a not in allowed:
                c.error(axes.where(i), f"axis '{a}' is not an axis of group {name}{did_you_mean(a, allowed)}",
                        f"{name} has axes: {', '.join(allowed)}")
        if len(set(axes)) != len(axes):
            c.error(g.where(name), f"{name}: lists an axis twice", f"write {name}: [{', '.join(allowed)}]")
        out.append((str(name), tuple(str(a) for a in axes)))
    if "arm" not in dict(out) and out:
        c.error(node.where("groups"), "groups: needs the arm group (the trajectory ends at the hand)", fix)
    return tuple(out)


def _reach_map(c: Collector, r: YMap, base: Path) -> Path | None:
    if "reach_map" not in r:
        return None
    path = inside_domain(r["reach_map"], base / "domain.yaml", r.where("reach_map"), "reach_map")
    if not path.exists():
        c.error(r.where("reach_map"), f"reach map not found: {path}",
                f"build it: python -m tamp.policy_search.reach_map --out {path}")
        return None
    return path


def _vector(c: Collector, node: YMap, key: str, default: tuple, n: int) -> tuple:
    if key not in node:
        return default
    v = node[key]
    if not isinstance(v, YList) or len(v) != n or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v):
        c.error(node.where(key), f"{key}: must be a list of {n} numbers", f"write {key}: {list(default)}")
        return default
    return tuple(float(x) for x in v)
