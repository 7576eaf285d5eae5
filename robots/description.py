"""Robot descriptions (robots/<name>.yaml): URDF, end effector, home, limits, gripper.

A description is checked against its URDF when loaded (joint and link names,
home inside the position limits), so a typo is reported at its line, not as a
pybullet crash later. ``robot: panda`` in a scene resolves to ``robots/panda.yaml``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import logging

from safeio import LIMITS, InputProblem, confined, read_bytes

from .errors import DescriptionError
from .fields import Fields
from .yamlnodes import load_yaml

log = logging.getLogger(__name__)
ROBOTS_DIR = Path(__file__).resolve().parent
PYBULLET_DATA_PREFIX = "pybullet_data/"


@dataclass(frozen=True)
class Gripper:
    kind: str  # "fingers" (prismatic finger joints) or "virtual" (attachment at the flange)
    joints: tuple[str, ...] = ()
    open: float = 0.04
    closed: float = 0.0


@dataclass(frozen=True)
class Limits:
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity: tuple[float, ...]
    acceleration: tuple[float, ...]
    jerk: tuple[float, ...]


@dataclass(frozen=True)
class Rail:
    """A 1-D prismatic joint under the base (a mobile base on a rail along the base's x axis), added to the
    URDF when the robot is loaded (robots/rail.py); it is not an arm joint (IK keeps it where it is)."""

    lower: float = 0.0
    upper: float = 0.8
    velocity: float = 0.5


@dataclass(frozen=True)
class RobotDescription:
    name: str
    source: Path
    urdf: Path
    base_link: str
    end_effector: str
    tool_offset: tuple[float, float, float]  # tool centre point in the end-effector link frame
    joints: tuple[str, ...]
    home: tuple[float, ...]
    limits: Limits
    gripper: Gripper
    allowed_collisions: tuple[tuple[str, str], ...]
    rail: Rail | None = None  # a prismatic base joint along x (robots/panda_rail.yaml)

    @property
    def dof(self) -> int:
        return len(self.joints)


@dataclass(frozen=True)
class _Urdf:
    links: tuple[str, ...]
    joints: dict[str, tuple[str, float, float]]  # name -> (type, lower, upper)


def resolve_asset(text: str, relative_to: Path) -> Path:
    """``pybullet_data/...`` names a file shipped with pybullet; anything else is relative to the YAML."""
    if text.startswith(PYBULLET_DATA_PREFIX):
        import pybullet_data

        return Path(pybullet_data.getDataPath()) / text[len(PYBULLET_DATA_PREFIX):]
    path = Path(text)
    return path if path.is_absolute() else (relative_to.parent / path).resolve()


def confined_asset(f: Fields, key: str, example: str, relative_to: Path, allow_outside: bool = False) -> Path:
    """The asset ``f[key]`` names: a ``pybullet_data/`` model, or a file inside the folder of ``relative_to``
    (symlinks followed); anything else is an error unless ``allow_outside`` (then a logged warning)."""
    text = f.string(key, example)
    base = relative_to.parent
    if text.startswith(PYBULLET_DATA_PREFIX):
        import pybullet_data

        text, base, allow_outside = text[len(PYBULLET_DATA_PREFIX):], Path(pybullet_data.getDataPath()), False
    try:
        path, warning = confined(text, base, f.file, f.node.where(key), f"{f.where}.{key}" if f.where else key, allow_outside)
    except InputProblem as exc:
        raise DescriptionError(exc.file, exc.line, exc.column, exc.message, exc.fix) from None
    if warning:
        log.warning("%s: %s (allowed by allow_outside_paths)", f.file, warning)
    return path


def _read_urdf(path: Path) -> _Urdf:
    try:
        root = ET.fromstring(read_bytes(path, "URDF file", LIMITS.max_text_bytes))
    except InputProblem as exc:
        raise DescriptionError(exc.file, exc.line, exc.column, exc.message, exc.fix) from None
    except ET.ParseError as exc:
        raise DescriptionError(str(path), *exc.position, f"the URDF is not valid XML ({exc})", "give a URDF file") from None
    links = tuple(link.get("name", "") for link in root.findall("link"))
    joints: dict[str, tuple[str, float, float]] = {}
    for joint in root.findall("joint"):
        limit = joint.find("limit")
        lo = float(limit.get("lower", "0")) if limit is not None else 0.0
        hi = float(limit.get("upper", "0")) if limit is not None else 0.0
        joints[joint.get("name", "")] = (joint.get("type", ""), lo, hi)
    return _Urdf(links, joints)


def robot_path(name_or_path: str | Path) -> Path:
    """``panda`` -> robots/panda.yaml; a path is used as given."""
    text = str(name_or_path)
    if text.endswith((".yaml", ".yml")) or "/" in text:
        return Path(text)
    return ROBOTS_DIR / f"{text}.yaml"


def available_robots() -> tuple[str, ...]:
    return tuple(sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml")))


def load_robot(name_or_path: str | Path) -> RobotDescription:
    """Load and check a robot description; raise :class:`DescriptionError` with the place and fix."""
    path = robot_path(name_or_path)
    if not path.exists():
        raise DescriptionError(str(path), None, None, f"no robot description '{name_or_path}'",
                               f"use one of: {', '.join(available_robots())}, or give the path of a robot YAML")
    file = str(path)
    f = Fields(file, load_yaml(path, "robot description"))
    f.unknown_keys(("robot", "urdf", "base_link", "end_effector", "tool_offset", "joints", "home", "limits",
                    "gripper", "allowed_collisions", "description", "rail"))
    name = f.string("robot", "panda")
    urdf = confined_asset(f, "urdf", "pybullet_data/franka_panda/panda.urdf", path)
    if not urdf.exists():
        raise f.fail("urdf", f"URDF file not found: {urdf}",
                     "give a path relative to this YAML, or pybullet_data/<file> for a model shipped with pybullet")
    try:
        model = _read_urdf(urdf)
    except ET.ParseError as exc:
        raise f.fail("urdf", f"the URDF is not valid XML ({exc})", "point at a valid URDF file") from None

    def link(key: str, example: str) -> str:
        value = f.string(key, example)
        if value not in model.links:
            raise f.fail(key, f"link '{value}' is not in {urdf.name}", f"use one of: {', '.join(model.links)}")
        return value

    base_link = link("base_link", model.links[0] if model.links else "base")
    end_effector = link("end_effector", "panda_grasptarget")
    tool_offset = f.vector("tool_offset", 3, "[0, 0, 0.1]", default=(0.0, 0.0, 0.0))
    joints = f.names("joints", "[panda_joint1, panda_joint2, ...]")
    movable = [j for j, (t, _, _) in model.joints.items() if t in ("revolute", "prismatic", "continuous")]
    for i, joint in enumerate(joints):
        if joint not in movable:
            raise f.item_error("joints", i, f"'{joint}' is not a movable joint of {urdf.name}",
                               f"use joints from: {', '.join(movable)}")
    if not joints:
        raise f.fail("joints", "the robot needs at least one joint", "list the arm joints in order from the base")
    n = len(joints)
    home = f.vector("home", n, "[0, -0.785, 0, -2.356, 0, 1.571, 0.785]")
    lim = f.mapping("limits", "{velocity: [...], acceleration: [...], jerk: [...]}")
    assert lim is not None
    lim.unknown_keys(("lower", "upper", "velocity", "acceleration", "jerk"))
    lower = lim.vector("lower", n, "[-2.9, ...]", default=[model.joints[j][1] for j in joints])
    upper = lim.vector("upper", n, "[2.9, ...]", default=[model.joints[j][2] for j in joints])
    for i in range(n):
        if lower[i] >= upper[i]:
            raise lim.fail("lower", f"joint {joints[i]}: lower limit {lower[i]} is not below upper {upper[i]}",
                           "give position limits with lower < upper (or omit them to use the URDF's)")
        if not lower[i] <= home[i] <= upper[i]:
            raise f.fail("home", f"home value {home[i]} of {joints[i]} is outside its limits [{lower[i]}, {upper[i]}]",
                         "move the home configuration inside the joint limits")
    limits = Limits(lower, upper,
                    lim.vector("velocity", n, "[2.1, ...]", positive=True),
                    lim.vector("acceleration", n, "[10, ...]", positive=True),
                    lim.vector("jerk", n, "[5000, ...]", positive=True))
    grip = f.mapping("gripper", "{kind: fingers, joints: [...], open: 0.04, closed: 0.0}")
    assert grip is not None
    grip.unknown_keys(("kind", "joints", "open", "closed"))
    kind = grip.string("kind", "fingers")
    if kind not in ("fingers", "virtual"):
        raise grip.fail("kind", f"unknown gripper kind '{kind}'",
                        "use `fingers` (finger joints in the URDF) or `virtual` (objects attach at the tool point)")
    gjoints = grip.names("joints", "[panda_finger_joint1, panda_finger_joint2]", default=())
    if kind == "fingers" and not gjoints:
        raise grip.fail("joints", "a `fingers` gripper needs its finger joints", "list them, or use `kind: virtual`")
    for i, joint in enumerate(gjoints):
        if joint not in movable:
            raise grip.item_error("joints", i, f"'{joint}' is not a movable joint of {urdf.name}", f"use joints from: {', '.join(movable)}")
    gripper = Gripper(kind, gjoints, grip.number("open", "0.04", default=0.04), grip.number("closed", "0.0", default=0.0))
    pairs = []
    raw_pairs = f.node.get("allowed_collisions", [])
    if not isinstance(raw_pairs, list):
        raise f.fail("allowed_collisions", "expected a list of [link, link] pairs", "write `allowed_collisions: [[panda_link6, panda_hand]]`")
    for i, pair in enumerate(raw_pairs):
        if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(x, str) for x in pair)):
            raise f.item_error("allowed_collisions", i, f"expected a pair of link names, got {pair!r}", "write it as `[link_a, link_b]`")
        for x in pair:
            if x not in model.links:
                raise f.item_error("allowed_collisions", i, f"link '{x}' is not in {urdf.name}", f"use links from: {', '.join(model.links)}")
        pairs.append((pair[0], pair[1]))
    rail = None
    if "rail" in f.node:
        r = f.mapping("rail", "{lower: 0.0, upper: 0.8, velocity: 0.5}")
        assert r is not None
        r.unknown_keys(("lower", "upper", "velocity"))
        rail = Rail(r.number("lower", "0.0", default=0.0), r.number("upper", "0.8", default=0.8),
                    r.number("velocity", "0.5", default=0.5))
        if rail.upper <= rail.lower:
            raise r.fail("upper", f"rail upper {rail.upper} is not above lower {rail.lower}", "write upper: 0.8")
    return RobotDescription(name, path, urdf, base_link, end_effector, tool_offset, joints, home, limits, gripper,
                            tuple(pairs), rail)
