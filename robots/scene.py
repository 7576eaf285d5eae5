"""Scene descriptions (scene.yaml): which robot, where it stands, the person, objects, workspaces.

``robot: panda`` is the one line to change to run a domain on another robot
(``robot: iiwa``). Angles in the file are degrees; the model stores radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from .description import ROBOTS_DIR, RobotDescription, available_robots, confined_asset, load_robot, robot_path
from .errors import DescriptionError
from .fields import Fields
from .person import POSTURE_JOINTS, BodyPoint, Posture, person_geometry
from .reactions import Vocabulary, angle_unit, check_points, default_vocabulary, load_vocabulary, parse_reactions
from .yamlnodes import PMap, load_yaml

SHAPES = ("box", "cylinder", "sphere")


@dataclass(frozen=True)
class Pose2:
    """A position and a heading (rotation about the vertical), enough for things standing on the floor."""

    xyz: tuple[float, float, float]
    yaw: float = 0.0  # radians


@dataclass(frozen=True)
class ObjectSpec:
    name: str
    pose: Pose2
    shape: str | None = None  # box | cylinder | sphere, or None with a URDF
    size: tuple[float, ...] = ()  # box: full extents; cylinder: (radius, height); sphere: (radius,)
    urdf: Path | None = None
    scale: float = 1.0
    color: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0)
    movable: bool = False  # can be grasped and carried


@dataclass(frozen=True)
class Workspace:
    name: str
    center: tuple[float, float, float]
    size: tuple[float, float, float]

    def contains(self, point: tuple[float, float, float] | list[float]) -> bool:
        return all(abs(point[i] - self.center[i]) <= self.size[i] / 2 for i in range(3))


@dataclass(frozen=True)
class CameraSpec:
    target: tuple[float, float, float] = (0.4, 0.0, 0.3)
    distance: float = 1.9
    yaw: float = 50.0  # degrees, pybullet convention
    pitch: float = -30.0
    width: int = 480
    height: int = 360


@dataclass(frozen=True)
class PersonSpec:
    pose: Pose2
    posture: Posture
    seat_height: float = 0.45
    points: tuple[BodyPoint, ...] = ()  # named targets relative to body frames
    reactions: Vocabulary = field(default_factory=default_vocabulary)


@dataclass(frozen=True)
class SceneSpec:
    source: Path
    robot: RobotDescription
    robot_base: Pose2
    person: PersonSpec | None
    objects: tuple[ObjectSpec, ...]
    workspaces: tuple[Workspace, ...] = ()
    camera: CameraSpec = field(default_factory=CameraSpec)
    person_margin: float = 0.05  # minimum robot-person distance outside declared contacts (m)
    scene_margin: float = 0.01  # clearance kept from objects during transit (m)

    def object(self, name: str) -> ObjectSpec:
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise KeyError(name)

    def workspace(self, name: str) -> Workspace:
        for ws in self.workspaces:
            if ws.name == name:
                return ws
        raise KeyError(name)


def _pose(f: Fields, key: str, default: Pose2 | None = None) -> Pose2:
    if key not in f.node and default is not None:
        return default
    sub = f.mapping(key, "{xyz: [0.8, 0, 0], yaw: 180}")
    assert sub is not None
    sub.unknown_keys(("xyz", "yaw"))
    return Pose2(sub.vector("xyz", 3, "[0.8, 0.0, 0.0]"), math.radians(sub.number("yaw", "180", default=0.0)))


def _posture(f: Fields) -> Posture:
    sub = f.mapping("posture", "{right_knee: 40}", required=False)
    if sub is None:
        return Posture()
    sub.unknown_keys(POSTURE_JOINTS)
    return Posture(**{k: math.radians(sub.number(k, "30")) for k in sub.node})


BODY_FRAMES = tuple(person_geometry(Posture(), (0.0, 0.0, 0.0), 0.0)[1])
PERSON_KEYS = ("pose", "posture", "seat_height", "points", "reactions", "reactions_file")


def _points(f: Fields) -> tuple[BodyPoint, ...]:
    sub = f.mapping("points", "{cup_grip: {frame: right_hand, offset: [0.0, 0.0, 0.05]}}", required=False)
    if sub is None:
        return ()
    out: list[BodyPoint] = []
    for key, node in sub.node.items():
        if not isinstance(node, PMap):
            raise sub.fail(key, f"expected a mapping for point '{key}'", "write `{frame: right_hand, offset: [0.0, 0.0, 0.05]}`")
        g = Fields(sub.file, node, f"{sub.where}.{key}")
        g.unknown_keys(("frame", "offset"))
        frame = g.string("frame", "right_hand")
        known = BODY_FRAMES + tuple(pt.name for pt in out)
        if frame not in known:
            raise g.fail("frame", f"unknown body frame '{frame}'", f"use one of: {', '.join(known)}")
        if key in BODY_FRAMES:
            raise sub.fail(key, f"'{key}' is already a body frame", "give the point another name")
        out.append(BodyPoint(str(key), frame, g.vector("offset", 3, "[0.0, 0.0, 0.05]", default=(0.0, 0.0, 0.0))))
    return tuple(out)


def _vocabulary(f: Fields, scene_path: Path, points: tuple[BodyPoint, ...], allow: bool) -> Vocabulary:
    """The default (or ``reactions_file:``) vocabulary, extended and overridden by ``reactions:`` (degrees)."""
    vocab = default_vocabulary()
    if "reactions_file" in f.node:
        path = confined_asset(f, "reactions_file", "people/reactions.yaml", scene_path, allow)
        if not path.is_file():
            raise f.fail("reactions_file", f"reactions file not found: {path}", "give a path relative to scene.yaml")
        vocab = load_vocabulary(path)
    if "reactions" in f.node:
        vocab = vocab.merged(parse_reactions(f.file, f, "reactions", angle_unit(f)))
    check_points(vocab, BODY_FRAMES + tuple(pt.name for pt in points))
    return vocab


def _object(file: str, name: str, node: object, scene_path: Path, parent: Fields, allow: bool) -> ObjectSpec:
    if not isinstance(node, PMap):
        raise parent.fail(name, f"expected a mapping for object '{name}'", "write `{shape: box, size: [0.1, 0.1, 0.1], pose: {xyz: [0, 0, 0]}}`")
    f = Fields(file, node, f"objects.{name}")
    f.unknown_keys(("shape", "size", "urdf", "scale", "pose", "color", "movable"))
    pose = _pose(f, "pose")
    color = f.vector("color", 4, "[0.8, 0.2, 0.2, 1]", default=(0.6, 0.6, 0.6, 1.0))
    movable = bool(node.get("movable", False))
    if ("shape" in node) == ("urdf" in node):
        raise f.fail(None, "give exactly one of `shape` (box, cylinder, sphere) or `urdf`",
                     "add `shape: box` with `size: [x, y, z]`, or `urdf: pybullet_data/table/table.urdf`")
    if "urdf" in node:
        path = confined_asset(f, "urdf", "pybullet_data/table/table.urdf", scene_path, allow)
        if not path.exists():
            raise f.fail("urdf", f"URDF not found: {path}", "give a path relative to scene.yaml or pybullet_data/<file>")
        return ObjectSpec(name, pose, urdf=path, scale=f.number("scale", "1.0", default=1.0, positive=True),
                          color=color, movable=movable)
    shape = f.string("shape", "box")
    if shape not in SHAPES:
        raise f.fail("shape", f"unknown shape '{shape}'", f"use one of: {', '.join(SHAPES)}")
    n = {"box": 3, "cylinder": 2, "sphere": 1}[shape]
    example = {"box": "[0.2, 0.1, 0.05]", "cylinder": "[0.03, 0.1]  # radius, height", "sphere": "[0.05]"}[shape]
    size = f.vector("size", n, example, positive=True)
    return ObjectSpec(name, pose, shape=shape, size=size, color=color, movable=movable)


MAX_PIXELS = 4096  # a snapshot's width or height
def load_scene(path: str | Path, robot_override: str | None = None) -> SceneSpec:
    """Load and check a scene file; ``robot_override`` replaces its ``robot:`` line (e.g. for a benchmark)."""
    path = Path(path)
    file = str(path)
    f = Fields(file, load_yaml(path, "scene file"))
    f.unknown_keys(("robot", "robot_base", "person", "objects", "workspaces", "camera", "person_margin", "scene_margin",
                    "allow_outside_paths"))
    allow = f.node.get("allow_outside_paths") is True
    robot_name = robot_override or f.string("robot", "panda")
    if robot_override is None and robot_path(robot_name) != ROBOTS_DIR / f"{robot_name}.yaml":  # a path, not a name
        robot_name = str(confined_asset(f, "robot", "panda", path, allow))
    try:
        robot = load_robot(robot_name)
    except DescriptionError as exc:
        if robot_override is None and exc.line is None and "no robot description" in exc.message:
            raise f.fail("robot", f"unknown robot '{robot_name}'", f"use one of: {', '.join(available_robots())}") from None
        raise
    base = _pose(f, "robot_base", Pose2((0.0, 0.0, 0.0)))
    person = None
    pf = f.mapping("person", "{pose: {xyz: [0.8, 0, 0], yaw: 180}}", required=False)
    if pf is not None:
        pf.unknown_keys(PERSON_KEYS)
        points = _points(pf)
        person = PersonSpec(_pose(pf, "pose"), _posture(pf), pf.number("seat_height", "0.45", default=0.45, positive=True),
                            points, _vocabulary(pf, path, points, allow))
    objs = f.mapping("objects", "{shoe: {shape: box, size: [0.24, 0.09, 0.08], pose: {xyz: [0.3, 0.4, 0.35]}}}", required=False)
    objects = tuple(_object(file, str(k), v, path, objs, allow) for k, v in objs.node.items()) if objs else ()
    spaces = []
    wf = f.mapping("workspaces", "{fitting: {center: [0.5, 0, 0.3], size: [0.4, 0.4, 0.4]}}", required=False)
    if wf is not None:
        for key, val in wf.node.items():
            if not isinstance(val, PMap):
                raise wf.fail(key, "expected {center: [x, y, z], size: [dx, dy, dz]}", "write the workspace as a box")
            w = Fields(file, val, f"workspaces.{key}")
            w.unknown_keys(("center", "size"))
            spaces.append(Workspace(str(key), w.vector("center", 3, "[0.5, 0, 0.3]"), w.vector("size", 3, "[0.4, 0.4, 0.4]", positive=True)))
    camera = CameraSpec()
    cf = f.mapping("camera", "{target: [0.4, 0, 0.3], distance: 1.9, yaw: 50, pitch: -30}", required=False)
    if cf is not None:
        cf.unknown_keys(("target", "distance", "yaw", "pitch", "width", "height"))
        camera = CameraSpec(cf.vector("target", 3, "[0.4, 0, 0.3]", default=camera.target),
                            cf.number("distance", "1.9", default=camera.distance, positive=True),
                            cf.number("yaw", "50", default=camera.yaw), cf.number("pitch", "-30", default=camera.pitch),
                            int(cf.number("width", "480", default=camera.width, positive=True, maximum=MAX_PIXELS)),
                            int(cf.number("height", "360", default=camera.height, positive=True, maximum=MAX_PIXELS)))
    names = [o.name for o in objects]
    if len(set(names)) != len(names):
        raise f.fail("objects", "object names must be unique", "rename the duplicate object")
    return SceneSpec(path, robot, base, person, objects, tuple(spaces), camera,
                     f.number("person_margin", "0.05", default=0.05, positive=True),
                     f.number("scene_margin", "0.01", default=0.01, positive=True))


def load_person_vocabulary(path: str | Path) -> Vocabulary:
    """Only the reaction vocabulary of a scene (its ``person:`` section), without loading the robot."""
    path = Path(path)
    f = Fields(str(path), load_yaml(path, "scene file"))
    pf = f.mapping("person", "{pose: {xyz: [0.8, 0, 0], yaw: 180}}", required=False)
    if pf is None:
        return default_vocabulary()
    return _vocabulary(pf, path, _points(pf), f.node.get("allow_outside_paths") is True)
