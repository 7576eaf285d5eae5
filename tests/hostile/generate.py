"""Writes the hostile corpus: ``python tests/hostile/generate.py`` (re-run after changing a template).

Every case is one file under ``corpus/`` derived from a shipped file of ``domains/`` by a named
mutation, and one entry of ``corpus.json``: the domain it is dropped into, the place (relative to
the domain folder), the command run on the copy, the expected exit code and a regular expression
the output must match. The expectations were written with the templates, before running them.
"""

from __future__ import annotations

import io
import json
import re
import sys
import zipfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
DOMAINS = ROOT / "domains"
CORPUS = HERE / "corpus"

BOMB = "".join(f"b{i}: &b{i} [" + ", ".join([f"*b{i - 1}"] * 9) + "]\n" if i else "b0: &b0 [x, x, x, x, x, x, x, x, x]\n"
               for i in range(9))
DEEP = "[" * 200 + "]" * 200
# YAML-level attacks: appended as an extra top-level key, they fire before any field check
YAML_ATTACKS = {
    "alias_bomb": (BOMB, r"expands to more than"),
    "deep_nesting": ("zz_deep: " + DEEP + "\n", r"nested too deeply"),
    "python_tag": ("zz_obj: !!python/object/apply:os.system [echo pwned]\n", r"not allowed|python/object"),
    "bad_int_tag": ("zz_int: !!int abc\n", r"'abc' is not a valid int"),
    "bad_float_tag": ("zz_float: !!float x\n", r"'x' is not a valid float"),
    "bad_bool_tag": ("zz_bool: !!bool maybe\n", r"'maybe' is not a valid bool"),
    "bad_timestamp_tag": ("zz_ts: !!timestamp nope\n", r"'nope' is not a valid timestamp"),
    "huge_integer": ("zz_big: " + "7" * 5000 + "\n", r"integer of 5000 digits"),
    "duplicate_key_bomb": (None, r"duplicate key"),
}
# (domain, file in the domain, command) for every YAML file kind
YAML_TARGETS = {
    "symbolic_domain": ("shoe_fitting", "domain.yaml", "validate"),
    "symbolic_user": ("shoe_fitting", "users/default.yaml", "validate"),
    "symbolic_scenario": ("shoe_fitting", "scenarios/exp1_shoe_pulled_off.yaml", "validate"),
    "symbolic_scene": ("shoe_fitting", "scene.yaml", "validate"),
    "demo_manifest": ("shoe_fitting", "demos/grasp_shoe/manifest.yaml", "learn"),
    "sweep": ("shoe_fitting", "sweeps/penalty.yaml", "validate-file"),
    "backpack_domain": ("backpack", "domain.yaml", "validate"),
    "backpack_user": ("backpack", "users/cooperative.yaml", "validate"),
    "backpack_scenario": ("backpack", "scenarios/cooperative_succeeds.yaml", "validate"),
    "tidying_domain": ("tidying", "domain.yaml", "validate"),
    "tidying_user": ("tidying", "users/top_right.yaml", "validate"),
    "tidying_scenario": ("tidying", "scenarios/top_right_tidy.yaml", "validate"),
    "handover_domain": ("handover", "domain.yaml", "validate"),
    "handover_user": ("handover", "users/subject1.yaml", "validate"),
    "workbench_domain": ("workbench", "domain.yaml", "validate"),
    "workbench_user": ("workbench", "users/ana.yaml", "validate"),
    "workbench_simulation": ("workbench", "simulation.yaml", "validate"),
    "cup_scene": ("cup_handover", "scene.yaml", "validate"),
}
# whole-file attacks on text files: (content bytes, expected)
FILE_ATTACKS = {
    "empty": (b"", r"empty|must be a (YAML )?mapping"),
    "nul_bytes": (b"domain: x\x00\x00\nkind: symbolic\n", r"NUL bytes"),
    "latin1": ("domain: caf\u00e9\n".encode("latin-1"), r"not UTF-8|not readable text|cannot read"),
    "list_root": (b"- a\n- b\n", r"mapping"),
    "tab_indent": (b"domain: x\nobjects:\n\tshoe: [shoe]\n", r"tab|YAML"),
    "unclosed_quote": (b'domain: "x\nkind: symbolic\n', r"YAML|quote|scanning"),
}
FILE_ATTACK_TARGETS = ("symbolic_domain", "symbolic_user", "symbolic_scenario", "symbolic_scene", "backpack_domain",
                       "tidying_user", "handover_domain", "workbench_domain")

# field-level number attacks: (target, key as written in the file, hostile value, expected)
NUMBER_ATTACKS = [
    ("shoe_fitting", "domain.yaml", "penalty: 3", "penalty: .inf", r"penalty|finite"),
    ("shoe_fitting", "domain.yaml", "penalty: 3", "penalty: .nan", r"penalty|finite"),
    ("shoe_fitting", "domain.yaml", "penalty: 3", "penalty: " + "9" * 401, r"integer of 401 digits"),
    ("shoe_fitting", "domain.yaml", "penalty: 3", "penalty: 1.0e+400", r"penalty|finite"),
    ("shoe_fitting", "domain.yaml", "penalty: 3", "penalty: -5", r"penalty"),
    ("shoe_fitting", "scenarios/exp1_shoe_pulled_off.yaml", "seed: 3", "seed: -4", r"seed"),
    ("shoe_fitting", "scenarios/exp1_shoe_pulled_off.yaml", "seed: 3", "seed: .nan", r"seed|finite"),
    ("shoe_fitting", "scenarios/exp1_shoe_pulled_off.yaml", "seed: 3", "seed: 1.0e+300", r"seed"),
    ("shoe_fitting", "scene.yaml", "width: 480", "width: 100000000", r"width"),
    ("shoe_fitting", "scene.yaml", "width: 480", "width: .inf", r"width"),
    ("shoe_fitting", "scene.yaml", "seat_height: 0.45", "seat_height: .nan", r"seat_height"),
    ("shoe_fitting", "scene.yaml", "xyz: [1.50, 0.0, 0.0]", "xyz: [.inf, 0.0, 0.0]", r"xyz"),
    ("shoe_fitting", "scene.yaml", "xyz: [1.50, 0.0, 0.0]", "xyz: [1.0e+300, 0.0, 0.0]", r"xyz"),
    ("shoe_fitting", "scene.yaml", "distance: 1.9", "distance: -1", r"distance"),
    ("backpack", "domain.yaml", "discount: 0.9", "discount: .nan", r"discount|finite"),
    ("backpack", "domain.yaml", "discount: 0.9", "discount: 7", r"discount"),
    ("backpack", "domain.yaml", "iterations: 30000", "iterations: 100000000000000", r"iterations"),
    ("backpack", "domain.yaml", "p: 150", "p: .inf", r"\bp\b|finite"),
    ("backpack", "domain.yaml", "p: 150", "p: 10000000000", r"\bp\b"),
    ("backpack", "domain.yaml", "sim_refinement: 500", "sim_refinement: -3", r"sim_refinement"),
    ("backpack", "users/cooperative.yaml", "compliance: 0.95", "compliance: .nan", r"compliance|finite"),
    ("backpack", "users/cooperative.yaml", "compliance: 0.95", "compliance: 4.5", r"compliance"),
    ("backpack", "users/cooperative.yaml", "sway: 0.01", "sway: .inf", r"sway|finite"),
    ("backpack", "users/cooperative.yaml", "raised: 0.3", "raised: -2", r"raised"),
    ("tidying", "users/top_right.yaml", "interactions: 13", "interactions: -13", r"interactions"),
    ("tidying", "users/top_right.yaml", "interactions: 13", "interactions: 100000000000", r"interactions"),
    ("tidying", "users/top_right.yaml", "target_fraction: 0.9", "target_fraction: .nan", r"target_fraction|finite"),
    ("tidying", "users/top_right.yaml", "seed: 1", "seed: -1", r"seed"),
    ("tidying", "users/top_right.yaml", "within: 2", "within: 1.0e+400", r"within|finite"),
    ("handover", "users/subject1.yaml", "arm_length: 0.66", "arm_length: .inf", r"arm_length|finite"),
    ("handover", "users/subject1.yaml", "arm_length: 0.66", "arm_length: -1", r"arm_length"),
    ("handover", "users/subject1.yaml", "reaction_delay: 0.4", "reaction_delay: .nan", r"reaction_delay|finite"),
    ("handover", "users/subject1.yaml", "speed: 0.8", "speed: 1.0e+400", r"speed|finite"),
    ("workbench", "users/ana.yaml", "speed: 0.9", "speed: .nan", r"speed|finite"),
    ("workbench", "users/ana.yaml", "speed: 0.9", "speed: -1", r"speed"),
    ("workbench", "users/ana.yaml", "noise: 0.05", "noise: .inf", r"noise|finite"),
    ("workbench", "users/ana.yaml", "ordering_noise: 0.1", "ordering_noise: 12", r"ordering_noise"),
]

# paths named in files that leave the domain folder
PATH_ATTACKS = [
    ("shoe_fitting", "scene.yaml", "shape: box\n    size: [0.24, 0.09, 0.08]", "urdf: /etc/passwd", r"outside the domain folder"),
    ("shoe_fitting", "scene.yaml", "shape: box\n    size: [0.24, 0.09, 0.08]", "urdf: ../../../../etc/passwd", r"outside the domain folder"),
    ("shoe_fitting", "scene.yaml", "shape: box\n    size: [0.24, 0.09, 0.08]", "urdf: pybullet_data/../../../../etc/passwd", r"outside the domain folder"),
    ("shoe_fitting", "scene.yaml", "robot: panda", "robot: /etc/passwd.yaml", r"outside the domain folder"),
    ("shoe_fitting", "domain.yaml", "demos: demos/grasp_shoe", "demos: ../../../../etc", r"outside the domain folder"),
    ("shoe_fitting", "domain.yaml", "scene: scene.yaml", "scene: /etc/hostname", r"outside the domain folder"),
    ("shoe_fitting", "domain.yaml", "scene: scene.yaml", "scene: \"scene\\0.yaml\"", r"NUL byte"),
    ("shoe_fitting", "domain.yaml", "scene: scene.yaml", "scene: " + "s" * 300 + ".yaml", r"too long"),
    ("shoe_fitting", "scenarios/exp1_shoe_pulled_off.yaml", "domain: ../domain.yaml", "domain: ../../backpack/domain.yaml", r"outside the domain folder"),
    ("shoe_fitting", "scenarios/exp1_shoe_pulled_off.yaml", "user: ../users/default.yaml", "user: /etc/passwd", r"outside the domain folder"),
    ("backpack", "domain.yaml", "responses: data/responses.csv", "responses: ../../../../etc/passwd", r"outside the domain folder"),
    ("backpack", "domain.yaml", "poses: data/poses.csv", "poses: /etc/passwd", r"outside the domain folder"),
    ("backpack", "domain.yaml", "demos: data/demos.npz", "demos: /etc/passwd", r"outside the domain folder"),
    ("tidying", "users/top_right.yaml", "dataset: ../data/top_right.json", "dataset: ../../../../etc/passwd", r"outside the domain folder"),
    ("tidying", "users/top_right.yaml", "dataset: ../data/top_right.json", "dataset: /etc/passwd", r"outside the domain folder"),
    ("tidying", "domain.yaml", "commands: data/commands.yaml", "commands: /etc/passwd", r"outside the domain folder"),
    ("tidying", "domain.yaml", "scene: scene.yaml", "scene: ../shoe_fitting/scene.yaml", r"outside the domain folder"),
    ("handover", "domain.yaml", "demos: demos/handover.npz", "demos: /etc/passwd", r"outside the domain folder"),
    ("workbench", "domain.yaml", "scene: scene.yaml", "scene: ../../../etc/passwd", r"outside the domain folder"),
]

# tidying datasets (JSON) and backpack data (CSV)
def _dataset_attacks(text: str) -> dict[str, tuple[bytes, str]]:
    data = json.loads(text)
    ragged = dict(data, features=[row[:-1] if i == 3 else row for i, row in enumerate(data["features"])])
    rows = [list(r) for r in data["features"]]
    rows[2][1] = "NaN"
    nan_text = json.dumps(dict(data, features=rows)).replace('"NaN"', "NaN")
    return {
        "list_root": (b"[1, 2, 3]", r"dataset"),
        "missing_features": (json.dumps({k: v for k, v in data.items() if k != "features"}).encode(), r"features"),
        "missing_labels": (json.dumps({k: v for k, v in data.items() if k != "labels"}).encode(), r"labels"),
        "ragged_rows": (json.dumps(ragged).encode(), r"features|row"),
        "nan_feature": (nan_text.encode(), r"NaN"),
        "latin1": (text.replace('"top_right"', '"caf\u00e9"').encode("latin-1"), r"not UTF-8"),
        "truncated": (text[: len(text) // 2].encode(), r"not valid JSON"),
        "string_labels": (json.dumps(dict(data, labels=["good"] * len(data["labels"]))).encode(), r"labels"),
        "wrong_feature_names": (json.dumps(dict(data, feature_names=["a", "b"])).encode(), r"features"),
        "deep_nesting": (("[" * 100000 + "]" * 100000).encode(), r"nested too deeply|dataset"),
        "huge_integer": (text.replace('"interactions": 13', '"interactions": ' + "1" * 5000).encode(), r"digits"),
    }


def _csv_attacks(text: str) -> dict[str, tuple[bytes, str]]:
    lines = text.splitlines()
    row = lines[1].split(",")
    text_in_number = ",".join(row[:3] + ["abc"] + row[4:])
    return {
        "text_in_number": ("\n".join([lines[0], text_in_number] + lines[2:]).encode(), r"not a finite number"),
        "short_row": ("\n".join([lines[0], ",".join(row[:4])] + lines[2:]).encode(), r"fields"),
        "nan_value": ("\n".join([lines[0], ",".join(row[:3] + ["nan"] + row[4:])] + lines[2:]).encode(), r"not a finite number"),
        "inf_value": ("\n".join([lines[0], ",".join(row[:3] + ["1e999"] + row[4:])] + lines[2:]).encode(), r"not a finite number"),
        "no_header": ("\n".join(lines[1:]).encode(), r"header"),
        "header_only": (lines[0].encode() + b"\n", r"no data rows"),
        "binary": (b"\x00\x01\x02" * 100, r"NUL bytes"),
    }


def _npz(arrays: dict) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return buf.getvalue()


def _npz_attacks(raw: bytes) -> dict[str, tuple[bytes, str]]:
    with np.load(io.BytesIO(raw), allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    first = sorted(arrays)[0]
    flipped = bytearray(raw)
    for i in range(len(flipped) // 3, len(flipped) // 3 + 64):
        flipped[i] ^= 0xFF
    bomb = io.BytesIO()
    with zipfile.ZipFile(bomb, "w") as zf:  # a header that declares 10^12 floats over 16 bytes of data
        text = "{'descr': '<f8', 'fortran_order': False, 'shape': (1000000, 1000000), }"
        text = text + " " * (118 - len(text)) + "\n"
        zf.writestr(f"{first}.npy", b"\x93NUMPY\x01\x00" + len(text).to_bytes(2, "little") + text.encode() + b"\x00" * 16)
    pickled = io.BytesIO()
    np.savez(pickled, **{**arrays, first: np.array([{"a": 1}, None], dtype=object)})
    return {
        "truncated": (raw[: len(raw) // 2], r"not a readable NPZ|cannot be read|truncated"),
        "bit_flipped": (bytes(flipped), r"not a readable NPZ|cannot be read|corrupt|Bad"),
        "header_bomb": (bomb.getvalue(), r"declares shape|unpacks to"),
        "pickled": (pickled.getvalue(), r"Python objects|pickle"),
        "complex": (_npz({**arrays, first: arrays[first].astype(complex)}), r"not a real number type"),
        "strings": (_npz({**arrays, first: np.array(["a", "b"])}), r"not a real number type"),
        "not_a_zip": (b"this is not an archive\n" * 10, r"not a readable NPZ"),
        "empty": (b"", r"not a readable NPZ"),
        "nan_values": (_npz({**arrays, first: np.full_like(arrays[first], np.nan, dtype=float)}), r"NaN"),
        "missing_arrays": (_npz({}), r"missing|has no array|holds 0|n_demos|no array"),
    }


def cases() -> list[dict]:
    out: list[dict] = []

    def add(name: str, domain: str, at: str, content: bytes, command: str, exit_code: int, expect: str) -> None:
        ext = Path(at).suffix or ".bin"
        rel = f"{name}{ext}"
        out.append({"file": rel, "domain": domain, "at": at, "command": command, "exit": exit_code, "expect": expect,
                    "content": content})

    for tname, (domain, at, command) in YAML_TARGETS.items():
        text = (DOMAINS / domain / at).read_text(encoding="utf-8")
        for aname, (payload, expect) in YAML_ATTACKS.items():
            if payload is None:
                first_key = re.search(r"^(\w+):", text, re.M).group(1)
                payload = f"{first_key}: again\n"
            add(f"yaml/{tname}__{aname}", domain, at, (text.rstrip("\n") + "\n" + payload).encode(), command, 2, expect)
    for tname in FILE_ATTACK_TARGETS:
        domain, at, command = YAML_TARGETS[tname]
        for aname, (content, expect) in FILE_ATTACKS.items():
            add(f"file/{tname}__{aname}", domain, at, content, command, 2, expect)
    for i, (domain, at, old, new, expect) in enumerate(NUMBER_ATTACKS):
        text = (DOMAINS / domain / at).read_text(encoding="utf-8")
        assert old in text, (domain, at, old)
        key = re.sub(r"\W+", "_", new.split(":")[0]).strip("_")
        add(f"numbers/{domain}_{Path(at).stem}_{key}_{i:02d}", domain, at, text.replace(old, new, 1).encode(), "validate", 2, expect)
    for i, (domain, at, old, new, expect) in enumerate(PATH_ATTACKS):
        text = (DOMAINS / domain / at).read_text(encoding="utf-8")
        assert old in text, (domain, at, old)
        add(f"paths/{domain}_{Path(at).stem}_{i:02d}", domain, at, text.replace(old, new, 1).encode(), "validate", 2, expect)
    ds = (DOMAINS / "tidying/data/top_right.json").read_text(encoding="utf-8")
    for aname, (content, expect) in _dataset_attacks(ds).items():
        add(f"datasets/top_right__{aname}", "tidying", "data/top_right.json", content, "validate", 2, expect)
    for csv_name in ("responses", "poses"):
        text = (DOMAINS / f"backpack/data/{csv_name}.csv").read_text(encoding="utf-8")
        for aname, (content, expect) in _csv_attacks(text).items():
            add(f"csv/{csv_name}__{aname}", "backpack", f"data/{csv_name}.csv", content, "validate", 2, expect)
    for domain, at in (("shoe_fitting", "demos/grasp_shoe/demos.npz"), ("backpack", "data/demos.npz"),
                       ("handover", "demos/handover.npz")):
        raw = (DOMAINS / domain / at).read_bytes()
        for aname, (content, expect) in _npz_attacks(raw).items():
            add(f"npz/{domain}_{Path(at).stem}__{aname}", domain, at, content, "validate", 2, expect)
    return out


def main() -> int:
    import shutil

    if CORPUS.exists():
        shutil.rmtree(CORPUS)
    entries = []
    for case in cases():
        path = CORPUS / case["file"]
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(case.pop("content"))
        entries.append(case)
    (HERE / "corpus.json").write_text(json.dumps(entries, indent=1) + "\n", encoding="utf-8")
    print(f"{len(entries)} hostile files in {CORPUS.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
