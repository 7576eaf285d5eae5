"""YAML -> validated tidying model parts. Every problem is collected (file, line, column, fix)
and reported at once; nothing is half-built."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tamp.errors import Collector
from tamp.errors import did_you_mean
from tamp.yamlsource import YList, YMap, inside_domain

from .annealing import AnnealConfig
from .model import Grid, ObjectSpec, Scene, TidyState, corner_landmarks
from .profile import ProfileConfig

TOP_KEYS = ("domain", "kind", "grid", "classes", "objects", "robot", "init", "profile", "planner", "learning",
            "commands", "description", "scene")
SHAPES = ("block", "basket")
METHODS = ("unrestricted", "restricted")


@dataclass(frozen=True)
class PlannerConfig:
    method: str = "unrestricted"
    threshold: float = 0.5  # below this best V the profile is reported as not knowing the user yet
    slack: float = 0.02  # is_goal: V >= (1 - slack) * the best V found for the current scene
    annealing: AnnealConfig = AnnealConfig()
    max_states: int = 200_000
    seed: int = 0


@dataclass(frozen=True)
class LearningConfig:
    interactions: int = 13
    test_scenes: int = 15
    seed: int = 0


@dataclass(frozen=True)
class DomainParts:
    name: str
    scene: Scene
    init: TidyState
    profile: ProfileConfig
    planner: PlannerConfig
    learning: LearningConfig
    commands: Path | None
    scene_path: Path | None = None  # scene.yaml of the sim world (robots/scene.py reads it)


def _check_keys(c: Collector, node: YMap, known: tuple[str, ...], what: str) -> None:
    c.unknown_keys(node, known, what)


def _int(c: Collector, node: YMap, key: str, default: int, lo: int = 1, hi: int = 2**32 - 1) -> int:
    v = node.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        c.error(node.where(key), f"'{key}' must be an integer from {lo} to {hi:,}, got {v!r}", f"write e.g. {key}: {default}")
        return default
    return v


MAX_CELLS = 10**6  # grid cells: features and the restricted search grow with them
MAX_ANNEALING_STEPS = 10**8  # restarts x iterations of one unrestricted plan


def _num(c: Collector, node: YMap, key: str, default: float, lo: float = 0.0, hi: float | None = None) -> float:
    v = node.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or v <= lo or (hi is not None and v > hi):
        rng = f"in ({lo}, {hi}]" if hi is not None else f"> {lo}"
        c.error(node.where(key), f"'{key}' must be a number {rng}, got {v!r}", f"write e.g. {key}: {default}")
        return default
    return float(v)


def _nonneg(c: Collector, node: YMap, key: str, default: float) -> float:
    v = node.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0:
        c.error(node.where(key), f"'{key}' must be a number >= 0, got {v!r}", f"write e.g. {key}: {default}")
        return default
    return float(v)


def _map(c: Collector, node: YMap, key: str, required: bool = False) -> YMap:
    v = node.get(key)
    if v is None:
        if required:
            c.error(node.where(), f"missing '{key}:'", f"add a '{key}:' mapping (see the tidying domain)")
        return YMap()
    if not isinstance(v, YMap):
        c.error(node.where(key), f"'{key}' must be a mapping", f"write '{key}:' followed by indented 'name: value' lines")
        return YMap()
    return v


def parse_cell(c: Collector, grid: Grid, value: Any, pos: Any, what: str) -> int | None:
    """A cell from [x, y], 'x3y2' or a landmark name."""
    if isinstance(value, (list, YList)) and len(value) == 2 and all(isinstance(v, int) and not isinstance(v, bool)
                                                                    for v in value):
        x, y = value
        if 0 <= x < grid.width and 0 <= y < grid.height:
            return grid.cell(x, y)
        c.error(pos, f"{what} [{x}, {y}] is outside the {grid.width} x {grid.height} grid",
                f"use 0 <= x < {grid.width} and 0 <= y < {grid.height}")
        return None
    if isinstance(value, str):
        cell = grid.parse(value)
        if cell is not None:
            return cell
        names = [n for n, _ in grid.landmarks]
        c.error(pos, f"{what} '{value}' is not a cell{did_you_mean(value, names)}",
                f"write [x, y], a cell name such as x3y2, or a landmark ({', '.join(names)})")
        return None
    c.error(pos, f"{what} must be [x, y], a cell name or a landmark, got {value!r}", "write e.g. [3, 2]")
    return None


def parse_grid(c: Collector, node: YMap) -> Grid:
    g = _map(c, node, "grid", required=True)
    _check_keys(c, g, ("width", "height", "landmarks", "obstacles"), "grid")
    w, h = _int(c, g, "width", 9), _int(c, g, "height", 5)
    if w * h > MAX_CELLS:
        c.error(g.where(), f"this grid has {w * h:,} cells; the limit is {MAX_CELLS:,}", "use a smaller width and height")
        w, h = 9, 5
    lm = g.get("landmarks", "corners")
    landmarks = corner_landmarks(w, h)
    probe = Grid(w, h, landmarks)
    if isinstance(lm, YMap):
        landmarks = tuple((str(k), cell) for k, v in lm.items()
                          if (cell := parse_cell(c, Grid(w, h), v, lm.where(k), f"landmark '{k}'")) is not None)
        probe = Grid(w, h, landmarks)
    elif lm != "corners":
        c.error(g.where("landmarks"), "landmarks must be 'corners' or a mapping name: [x, y]",
                "write 'landmarks: corners' (the four corners)")
    obstacles: set[int] = set()
    obs = g.get("obstacles", [])
    if not isinstance(obs, list):
        c.error(g.where("obstacles"), "obstacles must be a list of [x, y] cells", "write obstacles: [[4, 2]]")
        obs = []
    for k, v in enumerate(obs):
        cell = parse_cell(c, probe, v, obs.where(k) if isinstance(obs, YList) else g.where("obstacles"), "obstacle")
        if cell is not None:
            obstacles.add(cell)
    return Grid(w, h, landmarks, frozenset(obstacles))


def parse_domain(node: YMap, source: Path) -> DomainParts:
    c = Collector(source)
    _check_keys(c, node, TOP_KEYS, "the domain")
    name = node.get("domain")
    if not isinstance(name, str) or not name:
        c.error(node.where("domain"), "missing or empty 'domain:' name", "start the file with 'domain: tidying'")
        name = "tidying"
    grid = parse_grid(c, node)
    classes_node = node.get("classes")
    classes: tuple[str, ...] = ()
    if not isinstance(classes_node, list) or not classes_node or not all(isinstance(x, str) for x in classes_node):
        c.error(node.where("classes"), "'classes' must be a non-empty list of colour names",
                "write classes: [pink, yellow, blue]")
    else:
        classes = tuple(str(x) for x in classes_node)
        for k, x in enumerate(classes_node):
            if classes.count(x) > 1:
                c.error(classes_node.where(k), f"class '{x}' is listed twice", "list each class once")
    objs = _map(c, node, "objects", required=True)
    objects: list[ObjectSpec] = []
    for oname, spec in objs.items():
        pos = objs.where(oname)
        cls, shape = (spec, "block") if isinstance(spec, str) else (None, "block")
        if isinstance(spec, YMap):
            _check_keys(c, spec, ("class", "shape"), f"object '{oname}'")
            cls, shape = spec.get("class"), spec.get("shape", "block")
        elif not isinstance(spec, str):
            c.error(pos, f"object '{oname}' must be a class name or {{class: ..., shape: ...}}",
                    "write e.g. pink_block: {class: pink, shape: block}")
            continue
        if classes and cls not in classes:
            c.error(getattr(cls, "pos", None) or pos, f"object '{oname}' has unknown class {cls!r}"
                    f"{did_you_mean(cls, classes)}", f"use one of: {', '.join(classes)} (or add it to classes:)")
        if shape not in SHAPES:
            c.error(getattr(shape, "pos", None) or pos, f"object '{oname}' has unknown shape {shape!r}"
                    f"{did_you_mean(shape, SHAPES)}", f"use one of: {', '.join(SHAPES)}")
        objects.append(ObjectSpec(str(oname), str(cls), str(shape)))
    robot = _map(c, node, "robot")
    _check_keys(c, robot, ("start", "capacity"), "robot")
    capacity = _int(c, robot, "capacity", 1)
    start = parse_cell(c, grid, robot.get("start", [0, 0]), robot.where("start"), "robot start")
    if start is not None and start in grid.obstacles:
        c.error(robot.where("start"), "the robot starts on an obstacle", "choose a free cell")
    init = _map(c, node, "init", required=True)
    names = [o.name for o in objects]
    cells: dict[str, int] = {}
    for oname, v in init.items():
        if oname not in names:
            c.error(init.where_key(oname), f"init places unknown object '{oname}'{did_you_mean(oname, names)}",
                    "place only objects listed under objects:")
            continue
        cell = parse_cell(c, grid, v, init.where(oname), f"init of '{oname}'")
        if cell is None:
            continue
        if cell in grid.obstacles:
            c.error(init.where(oname), f"'{oname}' starts on an obstacle", "choose a free cell")
        clash = [k for k, x in cells.items() if x == cell]
        if clash:
            c.error(init.where(oname), f"'{oname}' starts on the same cell as '{clash[0]}'", "one object per cell")
        cells[str(oname)] = cell
    for n in names:
        if n not in cells and n in names and not any(p.message.startswith(f"init of '{n}'") for p in c.problems):
            c.error(init.where() if init else node.where(), f"object '{n}' has no initial cell", f"add '{n}: [x, y]' under init:")
    prof = _map(c, node, "profile")
    _check_keys(c, prof, ("alpha0", "beta0", "bandwidth"), "profile")
    bw = _map(c, prof, "bandwidth")
    _check_keys(c, bw, ("min", "max"), "profile bandwidth")
    pconf = ProfileConfig(alpha0=_num(c, prof, "alpha0", 0.1), beta0=_num(c, prof, "beta0", 0.9),
                          h_min=_num(c, bw, "min", 0.02), h_max=_num(c, bw, "max", 1.0))
    if pconf.h_min >= pconf.h_max:
        c.error(bw.where("min"), "bandwidth min must be below max", "e.g. bandwidth: {min: 0.02, max: 1.0}")
    pl = _map(c, node, "planner")
    _check_keys(c, pl, ("method", "threshold", "slack", "annealing", "max_states", "seed"), "planner")
    method = pl.get("method", "unrestricted")
    if method not in METHODS:
        c.error(pl.where("method"), f"unknown planner method {method!r}{did_you_mean(method, METHODS)}",
                f"use one of: {', '.join(METHODS)}")
        method = "unrestricted"
    an = _map(c, pl, "annealing")
    _check_keys(c, an, ("restarts", "iterations", "t_start", "t_end", "shaping", "tie_tolerance"), "annealing")
    aconf = AnnealConfig(restarts=_int(c, an, "restarts", 24), iterations=_int(c, an, "iterations", 600),
                         t_start=_num(c, an, "t_start", 0.05), t_end=_num(c, an, "t_end", 0.0005),
                         shaping=_nonneg(c, an, "shaping", 0.0),
                         tie_tolerance=_nonneg(c, an, "tie_tolerance", 1e-3))
    if aconf.restarts * aconf.iterations > MAX_ANNEALING_STEPS:
        c.error(an.where(), f"annealing would take {aconf.restarts * aconf.iterations:,} steps (restarts x iterations); "
                f"the limit is {MAX_ANNEALING_STEPS:,}", "lower restarts or iterations")
    plconf = PlannerConfig(method=str(method), threshold=_num(c, pl, "threshold", 0.5, 0.0, 1.0),
                           slack=_num(c, pl, "slack", 0.02, 0.0, 0.5), annealing=aconf,
                           max_states=_int(c, pl, "max_states", 200_000), seed=_int(c, pl, "seed", 0, lo=0))
    le = _map(c, node, "learning")
    _check_keys(c, le, ("interactions", "test_scenes", "seed"), "learning")
    lconf = LearningConfig(_int(c, le, "interactions", 13), _int(c, le, "test_scenes", 15), _int(c, le, "seed", 0, 0))
    commands = None
    if "commands" in node:
        commands = inside_domain(node["commands"], source, node.where("commands"), "commands")
        if not commands.is_file():
            c.error(node.where("commands"), f"commands test set '{node['commands']}' not found",
                    "give a path relative to the domain file, e.g. data/commands.yaml")
    scene_path = None
    if "scene" in node:
        scene_path = inside_domain(node["scene"], source, node.where("scene"), "scene")
        if not isinstance(node["scene"], str) or not scene_path.is_file():
            c.error(node.where("scene"), f"scene file '{node['scene']}' not found",
                    "give a path relative to the domain file, e.g. scene: scene.yaml")
    c.raise_if_errors()
    scene = Scene(grid, tuple(objects), classes, capacity)
    state = TidyState(tuple(cells[n] for n in names), start if start is not None else 0)
    return DomainParts(str(name), scene, state, pconf, plconf, lconf, commands, scene_path)
