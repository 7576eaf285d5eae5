"""`tamp teach`: demonstrations without Python, from a YAML spec or a recording (docs/teaching.md).

    tamp teach SPEC.yaml --out demos/NAME [--force]
    tamp teach --csv RECORDING.csv --out demos/NAME [--force]

The spec is checked like every YAML file (file:line:column, the fix); the output folder is never
overwritten without ``--force``, and it is written whole or not at all (a temporary folder renamed
into place).
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Any

from primitives import save_demos
from primitives.teach import START, WORLD, Placement, TeachSpec, Variability, Waypoint, teach

from .errors import Collector, InputError
from .yamlsource import YMap, load_file, position_of

TOP_KEYS = ("primitive", "demos", "seed", "dt", "duration", "steps", "orientation", "objects", "start", "target",
            "waypoints", "variability")
PLACE_KEYS = ("frame", "position", "rpy", "spread", "rpy_spread")
WAYPOINT_KEYS = PLACE_KEYS + ("at", "length")
VARIABILITY_KEYS = ("path", "timing", "orientation", "duration")
EXAMPLE = "see docs/teaching.md, or domains/cup_handover/teach/offer_cup.yaml"


class _Reader:
    """Typed access to the spec's nodes, collecting every problem with its position."""

    def __init__(self, path: Path):
        self.c = Collector(path)

    def number(self, node: YMap, key: str, default: float, minimum: float | None = None, above: bool = False) -> float:
        if key not in node:
            return default
        v = node[key]
        ok = isinstance(v, (int, float)) and not isinstance(v, bool)
        if ok and minimum is not None:
            ok = v > minimum if above else v >= minimum
        if not ok:
            bound = "" if minimum is None else f" {'>' if above else '>='} {minimum:g}"
            self.c.error(node.where(key), f"{key}: must be a number{bound}, found {v!r}", f"write e.g. {key}: {default}")
            return default
        return float(v)

    def integer(self, node: YMap, key: str, default: int | None, minimum: int) -> int | None:
        if key not in node:
            return default
        v = node[key]
        if not isinstance(v, int) or isinstance(v, bool) or v < minimum:
            self.c.error(node.where(key), f"{key}: must be a whole number >= {minimum}, found {v!r}",
                         f"write e.g. {key}: {max(minimum, default or minimum)}")
            return default
        return int(v)

    def triple(self, node: YMap, key: str, default: tuple | None) -> tuple | None:
        if key not in node:
            return default
        v = node[key]
        if (not isinstance(v, list) or len(v) != 3
                or not all(isinstance(a, (int, float)) and not isinstance(a, bool) for a in v)):
            self.c.error(position_of(v) or node.where(key), f"{key}: must be three numbers [x, y, z], found {v!r}",
                         f"write e.g. {key}: [0.0, 0.0, 0.1]")
            return default
        return tuple(float(a) for a in v)

    def mapping(self, node: Any, pos, what: str, keys: tuple[str, ...] | None) -> YMap | None:
        """``node`` when it is a mapping (with only ``keys``, unless None), else None and an error."""
        if not isinstance(node, dict):
            self.c.error(position_of(node) or pos, f"{what} must be a mapping, found {node!r}", EXAMPLE)
            return None
        if keys is not None:
            self.c.unknown_keys(node, keys, what)
        return node

    def placement(self, node: YMap, what: str, frames: list[str]) -> Placement:
        frame = node.get("frame", WORLD)
        if frame not in frames:
            self.c.error(node.where("frame"), f"{what}: frame '{frame}' is not defined here",
                         f"use one of: {', '.join(frames)} (objects are defined in order)")
            frame = WORLD
        spread = self.triple(node, "spread", (0.0, 0.0, 0.0))
        rpy_spread = self.triple(node, "rpy_spread", (0.0, 0.0, 0.0))
        for key, vals in (("spread", spread), ("rpy_spread", rpy_spread)):
            if any(v < 0 for v in vals):
                self.c.error(node.where(key), f"{what}: {key} must be >= 0 (half-widths of a uniform spread)",
                             "drop the minus signs")
        return Placement(str(frame), self.triple(node, "position", (0.0, 0.0, 0.0)), self.triple(node, "rpy", None),
                         spread, rpy_spread)


def read_spec(path: Path) -> TeachSpec:
    """A TeachSpec from YAML; every problem found is raised at once as an InputError."""
    node = load_file(path, "teaching spec")
    r = _Reader(path)
    c = r.c
    if not isinstance(node, dict):
        raise InputError.at(path, 1, 1, "a teaching spec must be a mapping (key: value lines)", EXAMPLE)
    c.unknown_keys(node, TOP_KEYS, "the teaching spec")
    for key in ("primitive", "start", "target", "waypoints"):
        if key not in node:
            c.error(node.where(), f"the spec has no {key}:", EXAMPLE)
    primitive = node.get("primitive", "")
    if "primitive" in node and (not isinstance(primitive, str) or not primitive.strip()):
        c.error(node.where("primitive"), f"primitive: must be a name, found {primitive!r}", "write primitive: offer_cup")
    frames = [WORLD]
    objects = {}
    raw_objects = r.mapping(node["objects"], node.where("objects"), "objects:", None) if "objects" in node else {}
    for name, spec in (raw_objects or {}).items():
        if name in (WORLD, START):
            c.error(raw_objects.where_key(name), f"objects: '{name}' is a reserved frame name", "rename the object")
            continue
        place = r.mapping(spec, raw_objects.where(name), f"object '{name}'", PLACE_KEYS)
        if place is not None:
            objects[str(name)] = r.placement(place, f"object '{name}'", frames)
            frames.append(str(name))
    target = node.get("target")
    if "target" in node and target not in objects:
        c.error(node.where("target"), f"target: '{target}' is not one of the objects",
                f"use one of: {', '.join(objects) or '(define objects: first)'}")
    start = Placement()
    raw_start = r.mapping(node["start"], node.where("start"), "start:", PLACE_KEYS) if "start" in node else None
    if raw_start is not None:
        start = r.placement(raw_start, "start", frames)
    frames.append(START)
    waypoints = []
    raw_wps = node.get("waypoints", [])
    if "waypoints" in node and (not isinstance(raw_wps, list) or not raw_wps):
        c.error(node.where("waypoints"), "waypoints: must be a non-empty list", EXAMPLE)
        raw_wps = []
    for i, wp in enumerate(raw_wps):
        what = f"waypoint {i + 1}"
        wnode = r.mapping(wp, raw_wps.where(i) if hasattr(raw_wps, "where") else None, what, WAYPOINT_KEYS)
        if wnode is None:
            continue
        for key in ("at", "length"):
            if key not in wnode:
                c.error(wnode.where(), f"{what} has no {key}: (fraction of the motion time)", "write e.g. at: 0.0, length: 0.5")
        at = r.number(wnode, "at", 0.0, 0.0)
        length = r.number(wnode, "length", 0.5, 0.0, above=True)
        if at + length > 1.0 + 1e-9:
            c.error(wnode.where("length"), f"{what} ends at {at + length:g}, after the motion (at + length <= 1)",
                    "shorten it or start it earlier")
        waypoints.append(Waypoint(r.placement(wnode, what, frames), at, length))
    var = Variability()
    if "variability" in node:
        vnode = r.mapping(node["variability"], node.where("variability"), "variability:", VARIABILITY_KEYS)
        if vnode is not None:
            var = Variability(*(r.number(vnode, k, getattr(var, k), 0.0) for k in VARIABILITY_KEYS))
    orientation = node.get("orientation", True)
    if not isinstance(orientation, bool):
        c.error(node.where("orientation"), f"orientation: must be true or false, found {orientation!r}", "write orientation: true")
        orientation = True
    spec = dict(primitive=str(primitive), objects=objects, start=start, target=str(target), waypoints=tuple(waypoints),
                n_demos=r.integer(node, "demos", 10, 2), seed=r.integer(node, "seed", 0, 0),
                dt=r.number(node, "dt", 0.01, 0.0, above=True), duration=r.number(node, "duration", 1.83, 0.0, above=True),
                steps=r.integer(node, "steps", None, 2), orientation=orientation, variability=var)
    if c.errors:
        raise InputError(c.errors)
    return TeachSpec(**spec)


def _write(demos, out: Path, force: bool, extra: dict) -> Path:
    """Write the demo set into ``out`` whole: into a temporary sibling folder, then renamed."""
    if out.exists() and not force:
        raise InputError.at(out, None, None, "the output folder exists; teaching never overwrites a demonstration set",
                            "choose another --out, or pass --force to replace it")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    tmp.chmod(0o755)  # mkdtemp's folder is private; a demonstration set is not
    try:
        save_demos(demos, tmp, extra)
        if out.exists():
            shutil.rmtree(out)
        tmp.rename(out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    return out


def cmd_teach(args) -> int:
    if (args.spec is None) == (args.csv is None):
        raise InputError.at("<command line>", None, None, "give a spec file or --csv RECORDING, not both",
                            "tamp teach SPEC.yaml --out DIR, or tamp teach --csv REC.csv --out DIR")
    if args.csv is not None:
        from .recording import read_recording

        demos = read_recording(args.csv)
        cmd = f"tamp teach --csv {args.csv.as_posix()} --out {args.out.as_posix()}"
    else:
        spec = read_spec(args.spec)
        demos = teach(spec)
        cmd = f"tamp teach {args.spec.as_posix()} --out {args.out.as_posix()}"
    out = _write(demos, args.out, args.force, {"generated_by": cmd})
    print(f"{len(demos)} demonstrations of {demos.dim}-D states ({', '.join(k for k, _ in demos.fields)}) -> {out}")
    return 0
