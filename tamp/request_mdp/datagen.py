"""Record the data the backpack domain learns from, with the simulated people and the pybullet check.

    python -m tamp.request_mdp.datagen domains/backpack [--seed 0]
    python -m tamp.request_mdp.datagen domains/backpack --relabel   # poses.csv (and stage3_labels.csv) judged again by the current check
    python -m tamp.request_mdp.datagen domains/backpack --keep-stage3 CACHE...   # keep stage 3's pybullet labels

writes into the domain's data/ folder:
- responses.csv: for every simulated person and request, ``per_request`` recorded responses
  (pose before, request, pose after), each from a fresh random start pose (for the raise request,
  one with the arm down);
- demos.npz: ``demos`` strap demonstrations per posture (the person's pose, the joint path the
  teacher, an IK search along the strap path, found, and the posture: 0 = right arm raised to the
  side, 1 = arm hanging), at different positions in front of the robot (paper, Fig. 3). Each posture
  is one motion family and gets its own cooperative ProMP when loaded; EXECUTE runs the one whose
  demonstrated poses are nearest (see promp.py). (One ProMP over both postures reproduced only 16 of
  23 demonstrations; raised-arm demonstrations alone left a person who cannot raise the arm with no
  feasible strap motion anywhere.);
- poses.csv: ``labelled`` poses with a feasibility label: the demonstrations' poses and random start
  poses, all labelled by running the strap motion as executed in the sim check (IK-feasible,
  collision-free, reaches the shoulder; the ProMP-seeded path, else the teacher's search);
- stage3_labels.csv (``--keep-stage3``): the pybullet labels stage 3 of `tamp learn` gathered where the
  classifier was unsure, kept so later runs start from them instead of labelling the same places again;
- manifest.yaml: how and when the files were made.
"""

from __future__ import annotations

import argparse
import csv
import logging
from dataclasses import replace
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import yaml

from ..artifacts import atomic_path, write_text_atomic
from .person import RAISE, Person
from .promp import StrapPrimitive
from .spec import Spec
from .users import load_people

log = logging.getLogger(__name__)
POSE_COLUMNS = [f"{j}_{a}" for j in ("shoulder", "elbow", "hand") for a in "xyz"]


def record_responses(people: dict[str, Person], requests: tuple[str, ...], per_request: int,
                     rng: np.random.Generator) -> list[dict]:
    rows = []
    for name, person in people.items():
        # a person is asked to raise the arm when it is down: recording the request at a start pose with
        # the arm already raised would put "nothing happened" into the response model as often as the
        # arm starts raised, and the model would then ask to raise about twice as often as it must
        lowered = replace(person, start=replace(person.start, raised=0.0))
        for req in requests:
            for _ in range(per_request):
                body = (lowered if req == RAISE else person).random_body(rng)
                after, _what = person.respond(body, req, rng)
                rows.append({"person": name, "request": req, "before": body.pose(), "after": after.pose()})
    return rows


def generate(spec: Spec, seed: int = 0, command: str | None = None) -> dict:
    from .strap import rig_for

    rng = np.random.default_rng(seed)
    data_dir = spec.data.responses.parent
    data_dir.mkdir(parents=True, exist_ok=True)
    people = load_people(spec)
    requests = tuple(r.name for r in spec.requests)
    rows = record_responses(people, requests, spec.data.per_request, rng)
    with atomic_path(spec.data.responses) as tmp, tmp.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["person", "request"] + [f"before_{c}" for c in POSE_COLUMNS] + [f"after_{c}" for c in POSE_COLUMNS])
        for r in rows:
            w.writerow([r["person"], r["request"]] + [f"{v:.5f}" for v in r["before"] + r["after"]])
    teacher = people[spec.data.people[0]]
    scene = rig_for(spec)
    try:
        demo_poses, demo_paths, postures, tried = [], [], [], {}
        for posture, raised in enumerate((1.0, 0.0)):  # the demonstration postures: arm raised, arm hanging
            posed = replace(teacher, start=replace(teacher.start, raised=raised))
            found = tried[posture] = 0
            while found < spec.data.demos:
                tried[posture] += 1
                pose = np.array(posed.random_body(rng).pose())
                verdict = scene.check(pose)  # the teacher's search, standing in for kinesthetic teaching
                if verdict.feasible:
                    demo_poses.append(pose)
                    demo_paths.append(np.array(verdict.joints))
                    postures.append(posture)
                    found += 1
        promp = StrapPrimitive.fit(np.array(demo_poses), np.array(demo_paths), groups=np.array(postures))
        with atomic_path(spec.execute.demos) as tmp:
            np.savez(tmp, poses=np.array(demo_poses), trajectories=np.array(demo_paths), posture=np.array(postures))
        # every label comes from the motion the robot really executes (the ProMP-conditioned strap motion),
        # also at the demonstrations' poses: a demonstrated pose the primitive cannot reproduce is a failure
        labelled = []
        for pose in demo_poses:
            v = scene.primitive_check(promp, pose)
            labelled.append((pose, v.feasible, "demonstration", v.reason))
        while len(labelled) < spec.data.labelled:  # random start poses, as the paper's users chose them
            pose = np.array(teacher.random_body(rng).pose())
            v = scene.primitive_check(promp, pose)
            labelled.append((pose, v.feasible, "random", v.reason))
    finally:
        scene.close()
    _write_poses(spec.data.poses, labelled)
    positives = sum(1 for x in labelled if x[1])
    manifest = {
        "generated_by": command or f"python -m tamp.request_mdp.datagen domains/{spec.root.name} --seed {seed}",
        "seed": seed,
        "generated_at": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "responses": {"file": spec.data.responses.name, "people": sorted(people), "per_request": spec.data.per_request,
                      "rows": len(rows), "protocol": "fresh random start pose (arm down for raise_right_arm), one request, the response recorded"},
        "demos": {"file": spec.execute.demos.name, "count": len(demo_poses), "poses_tried": {"raised": tried[0], "hanging": tried[1]},
                  "teacher": "IK search along the strap path from a few fixed starts (stands in for kinesthetic teaching)",
                  "posture": f"{spec.data.demos} with the right arm raised to the side, {spec.data.demos} with it hanging; "
                              "positions from the teacher's start area; one ProMP per posture"},
        "poses": {"file": spec.data.poses.name, "count": len(labelled), "positive": positives,
                  "negative": len(labelled) - positives,
                  "label": "ProMP-conditioned strap motion is IK-feasible, collision-free and reaches the shoulder"},
    }
    write_text_atomic(data_dir / "manifest.yaml", yaml.safe_dump(manifest, sort_keys=False))
    log.info("wrote %d responses, %d demos, %d labelled poses (%d feasible)", len(rows), len(demo_poses),
             len(labelled), positives)
    return manifest


def _write_poses(path: Path, labelled: list[tuple]) -> None:
    with atomic_path(path) as tmp, tmp.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(POSE_COLUMNS + ["feasible", "source", "reason"])
        for pose, ok, src, why in labelled:
            w.writerow([f"{v:.5f}" for v in pose] + [int(ok), src, why])


def relabel(spec: Spec, command: str | None = None) -> dict:
    """Judge the poses of poses.csv (and of the kept stage-3 labels, ``data.stage3_labels``) again with the
    current strap check (the motion the robot executes now), keeping the poses and their sources; the
    manifest says how many labels changed. Labels made by an older check are noise for the classifier
    (14 of the 96 shipped ones changed)."""
    from .strap import rig_for

    files = [("poses", spec.data.poses)] + ([("stage3_labels", spec.data.stage3)]
                                           if spec.data.stage3 is not None and spec.data.stage3.exists() else [])
    promp = StrapPrimitive.load(spec.execute.demos)
    scene = rig_for(spec)
    manifest_path = spec.data.poses.parent / "manifest.yaml"
    manifest = yaml.safe_load(manifest_path.read_text())
    try:
        for entry, path in files:
            with path.open(newline="") as f:
                rows = list(csv.DictReader(f))
            labelled = []
            for row in rows:
                pose = np.array([float(row[c]) for c in POSE_COLUMNS])
                v = scene.primitive_check(promp, pose)
                labelled.append((pose, v.feasible, row["source"], v.reason))
            changed = sum(int(row["feasible"]) != int(ok) for row, (_p, ok, _s, _w) in zip(rows, labelled))
            _write_poses(path, labelled)
            positives = sum(1 for x in labelled if x[1])
            manifest.setdefault(entry, {"file": path.name, "count": len(labelled)})
            manifest[entry].update({"positive": positives, "negative": len(labelled) - positives, "relabelled": {
                "by": command or f"python -m tamp.request_mdp.datagen domains/{spec.root.name} --relabel",
                "at": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"), "changed": changed}})
            log.info("relabelled %d poses of %s: %d changed, %d feasible", len(labelled), path.name, changed, positives)
    finally:
        scene.close()
    manifest["poses"]["label"] = ("the strap motion as executed is IK-feasible, collision-free and reaches the shoulder "
                                  "(ProMP-seeded IK, else the teacher's search)")
    write_text_atomic(manifest_path, yaml.safe_dump(manifest, sort_keys=False))
    return manifest


def keep_stage3(spec: Spec, caches: list[Path], command: str) -> dict:
    """Write ``data.stage3_labels``: the stage-3 pybullet labels of the given policy caches (those beyond
    the poses of poses.csv and of the kept file itself, so keeping again adds only new ones), once each."""
    from .learn import load_stage1
    from .models import read_poses

    if spec.data.stage3 is None:
        raise ValueError(f"{spec.source}: no data.stage3_labels file declared (add stage3_labels: data/stage3_labels.csv)")
    rows: dict[tuple, tuple] = {}  # keyed by the pose as written (5 decimals): each pose once
    for pose, ok in zip(*read_poses(spec.data.poses)):
        rows[tuple(np.round(pose, 5))] = (pose, bool(ok))
    base = len(rows)  # the stage-1 labels are not kept again
    labelled = [read_poses(spec.data.stage3)] if spec.data.stage3.exists() else []
    for cache in caches:
        s1 = load_stage1(Path(cache))
        if s1.labelled is None:
            raise ValueError(f"{cache}: the cache keeps no labels (retrain it with `tamp learn`)")
        labelled.append(s1.labelled)
    for poses, labels in labelled:
        for pose, ok in zip(poses, labels):
            rows.setdefault(tuple(np.round(pose, 5)), (np.asarray(pose), bool(ok)))
    kept = [(pose, ok, "stage 3", "") for pose, ok in list(rows.values())[base:]]
    _write_poses(spec.data.stage3, kept)
    manifest_path = spec.data.poses.parent / "manifest.yaml"
    manifest = yaml.safe_load(manifest_path.read_text())
    positives = sum(1 for x in kept if x[1])
    manifest["stage3_labels"] = {"file": spec.data.stage3.name, "count": len(kept), "positive": positives,
                                 "negative": len(kept) - positives, "kept_by": command,
                                 "at": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
                                 "label": "as poses.csv: the strap check at poses stage 3 chose where the classifier was unsure"}
    write_text_atomic(manifest_path, yaml.safe_dump(manifest, sort_keys=False))
    log.info("kept %d stage-3 labels (%d feasible) in %s", len(kept), positives, spec.data.stage3)
    return manifest


def main(argv: list[str] | None = None) -> int:
    from ..kinds import load_domain

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("domain", type=Path)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--relabel", action="store_true", help="only judge poses.csv again with the current strap check")
    ap.add_argument("--keep-stage3", nargs="+", type=Path, metavar="CACHE",
                    help="keep the stage-3 pybullet labels of these policy caches in data.stage3_labels")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    domain = load_domain(args.domain)
    if args.keep_stage3:
        keep_stage3(domain.spec, args.keep_stage3, f"python -m tamp.request_mdp.datagen {args.domain} --keep-stage3 "
                    + " ".join(str(c) for c in args.keep_stage3))
        return 0
    if args.relabel:
        relabel(domain.spec, f"python -m tamp.request_mdp.datagen {args.domain} --relabel")
        return 0
    generate(domain.spec, args.seed, f"python -m tamp.request_mdp.datagen {args.domain} --seed {args.seed}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
