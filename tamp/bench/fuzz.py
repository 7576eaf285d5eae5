"""Mutation fuzzing of every file kind tamp reads: ``tamp bench fuzz --json``.

Each case takes one shipped file (domain, user, scenario, scene, manifest, sweep, simulation file,
dataset, CSV recordings, NPZ demonstrations), applies one mutation drawn from a seeded
``numpy.random.Generator`` (replace a value by a hostile token, flip bytes, cut, duplicate or
delete a span, insert a line), writes it into a private copy of the domains and runs a ``tamp``
command on it in this process: ``validate`` for most cases, ``plan``, ``run --world symbolic`` or
``learn`` for a sample. A case is fine when the command exits 0 or 1, or exits 2 with a message
naming the file. Reported: counts by command and exit code, uncaught exceptions (an exception out
of ``main`` or exit 3) with their first lines, hangs (a case stopped after 5 s of CPU, or 60 s of wall-clock time), exit-2 messages
that do not name the file, and the peak memory of the process. The baseline, run in the same
process first, is the same commands on the unmutated files (their time per case).
"""

from __future__ import annotations

import contextlib
import io
import logging
import resource
import shutil
import signal
import tempfile
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

DOMAINS = Path(__file__).resolve().parents[2] / "domains"
HANG_SECONDS = 5.0  # of CPU time (the machine may be shared); a case blocked without using CPU stops after
WALL_SECONDS = 60.0  # of wall-clock time
# (domain, file, weight): cheap files are drawn more often, so 10,000 cases fit in a few minutes
TARGETS = (
    ("shoe_fitting", "domain.yaml", 4), ("shoe_fitting", "users/default.yaml", 3),
    ("shoe_fitting", "scenarios/exp1_shoe_pulled_off.yaml", 3), ("shoe_fitting", "scene.yaml", 2),
    ("shoe_fitting", "demos/grasp_shoe/manifest.yaml", 2), ("shoe_fitting", "demos/grasp_shoe/demos.npz", 2),
    ("shoe_fitting", "sweeps/penalty.yaml", 1),
    ("backpack", "domain.yaml", 3), ("backpack", "users/cooperative.yaml", 3),
    ("backpack", "scenarios/cooperative_succeeds.yaml", 2), ("backpack", "data/poses.csv", 2),
    ("backpack", "data/responses.csv", 1), ("backpack", "data/demos.npz", 2),
    ("tidying", "domain.yaml", 3), ("tidying", "users/top_right.yaml", 3), ("tidying", "data/top_right.json", 2),
    ("tidying", "scenarios/top_right_tidy.yaml", 2),
    ("handover", "domain.yaml", 3), ("handover", "users/subject1.yaml", 3), ("handover", "demos/handover.npz", 2),
    ("workbench", "domain.yaml", 1), ("workbench", "users/ana.yaml", 2), ("workbench", "simulation.yaml", 1),
)
TOKENS = ("!!int abc", "!!float x", "!!bool maybe", "!!timestamp nope", "!!python/object:os.system", ".inf", "-.inf",
          ".nan", "-1", "0", "1.0e+400", "9" * 40, "9" * 5000, "[[[[[[[[", "]]", "{", "*nope", "&a [*a]", "\x00", "~",
          "null", "[]", "{}", "true", "''", "'\xe9'", "../../../../etc/passwd", "/dev/zero", "/etc/hostname",
          "a" * 300, "- - - -", ": :", "\t", "%YAML 9.9", "---\n---", "NaN", "1e999", "\"\\ud800\"", "-999999999999")
OPS = ("value", "value", "value", "insert_line", "flip", "cut", "duplicate", "delete")
SAMPLED = {"plan": 0.02, "run": 0.02, "learn": 0.01}  # share of cases run by a heavier command
# the files a heavier command is tried on: changing them costs no long retraining (the backpack policy,
# tidying profiles); a changed demonstration refits one primitive in well under a second
HEAVY = {"plan": ("domain.yaml", "users/", "scenarios/"), "run": ("domain.yaml", "users/", "scenarios/"),
         "learn": ("demos/grasp_shoe/",)}
HEAVY_DOMAINS = ("shoe_fitting", "handover")


class Hang(BaseException):
    """Raised by the alarm in a case that runs longer than HANG_SECONDS (not an Exception: nothing catches it)."""


@dataclass(frozen=True)
class Mutation:
    op: str
    at: float  # where in the file, as a fraction of its length
    span: float  # how much (cut, duplicate, delete), as a fraction
    token: str


def mutate(data: bytes, m: Mutation) -> bytes:
    """``data`` with the mutation ``m`` applied (deterministic)."""
    n = len(data)
    i = min(int(m.at * n), max(n - 1, 0))
    k = max(1, int(m.span * n))
    token = m.token.encode("utf-8", "surrogatepass")
    if m.op == "value":  # replace the value after the next ': ' (or the next word) by the token
        colon = data.find(b": ", i)
        if colon < 0:
            colon = data.find(b",", i)
        if colon < 0:
            return data[:i] + token + data[i:]
        end = colon + 2
        while end < n and data[end:end + 1] not in (b"\n", b",", b"}", b"]", b"#"):
            end += 1
        return data[:colon + 2] + token + data[end:]
    if m.op == "insert_line":
        nl = data.find(b"\n", i)
        nl = n if nl < 0 else nl + 1
        return data[:nl] + b"zz_fuzz: " + token + b"\n" + data[nl:]
    if m.op == "flip":
        out = bytearray(data)
        for j in range(i, min(n, i + max(1, k // 16))):
            out[j] ^= 0xFF
        return bytes(out)
    if m.op == "cut":
        return data[:i]
    if m.op == "duplicate":
        return data[:i + k] + data[i:i + k] * 8 + data[i + k:]
    return data[:i] + data[i + k:]  # delete


def draw(rng: np.random.Generator) -> tuple[str, str, str, Mutation]:
    """One case: (domain, file, command, mutation)."""
    weights = np.array([w for _, _, w in TARGETS], float)
    domain, file, _ = TARGETS[int(rng.choice(len(TARGETS), p=weights / weights.sum()))]
    m = Mutation(OPS[int(rng.integers(len(OPS)))], float(rng.random()), float(rng.random()) * 0.2,
                 TOKENS[int(rng.integers(len(TOKENS)))])
    u, command = float(rng.random()), "validate"
    for name, share in SAMPLED.items():
        if u < share:
            if domain in HEAVY_DOMAINS and file.startswith(HEAVY[name]):
                command = name
            break
        u -= share
    return domain, file, command, m


class Sandbox:
    """A private copy of the shipped domains (caches included); a case mutates one file and puts it back."""

    def __init__(self, folder: Path):
        self.root = folder / "domains"
        shutil.copytree(DOMAINS, self.root, symlinks=True, ignore=shutil.ignore_patterns("*.tmp", "out"))

    def argv(self, domain: str, file: str, command: str) -> list[str]:
        folder, path = self.root / domain, self.root / domain / file
        if command == "plan":
            return ["plan", str(folder)]
        if command == "run":
            return ["run", str(folder), "--world", "symbolic", "--max-steps", "6"]
        if command == "learn":
            return ["learn", str(folder)]
        if path.parent.name in ("users", "scenarios", "sweeps") or path.name == "domain.yaml":
            return ["validate", str(path)]
        if domain == "tidying" and path.suffix == ".json":  # a dataset is read with its user
            return ["validate", str(folder / "users" / f"{path.stem}.yaml")]
        return ["validate", str(folder / "domain.yaml")]  # the domain file's check reads scene, manifests, data

    @contextlib.contextmanager
    def mutated(self, domain: str, file: str, content: bytes):
        path = self.root / domain / file
        original = path.read_bytes()
        path.write_bytes(content)
        try:
            yield path
        finally:
            path.write_bytes(original)


def run_case(argv: list[str], hang_seconds: float = HANG_SECONDS) -> tuple[str, int | None, str]:
    """(outcome, exit code, output) of ``tamp ARGV`` in this process; outcome is ok, uncaught or hang."""
    from tamp.cli import main

    out = io.StringIO()

    def alarm(signum, frame):
        raise Hang()

    previous = signal.signal(signal.SIGPROF, alarm), signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_PROF, hang_seconds)
    signal.setitimer(signal.ITIMER_REAL, WALL_SECONDS)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            code = main(argv)
        outcome = "uncaught" if code == 3 else "ok"
    except Hang:
        return "hang", None, out.getvalue()
    except SystemExit as exc:  # argparse
        code, outcome = (exc.code if isinstance(exc.code, int) else 2), "ok"
    except BaseException as exc:  # noqa: BLE001 - counting escapes is the point
        return "uncaught", None, out.getvalue() + f"\n{type(exc).__name__}: {exc}"
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGPROF, previous[0])
        signal.signal(signal.SIGALRM, previous[1])
    return outcome, code, out.getvalue()


def fuzz(cases: int, seed: int = 0) -> dict:
    """Run ``cases`` mutation cases (and the unmutated baseline) and count what happened."""
    rng = np.random.default_rng(seed)
    counts: Counter = Counter()
    problems: dict[str, list[str]] = {"uncaught": [], "hang": [], "unnamed": [], "kind_crash": []}
    logging.disable(logging.WARNING)  # the allowed-outside-paths warnings of cup_handover, thousands of times
    try:
        with tempfile.TemporaryDirectory(prefix="tamp-fuzz-") as tmp:
            box = Sandbox(Path(tmp))
            base_times = []
            run_case(box.argv(*TARGETS[0][:2], "validate"), WALL_SECONDS)  # imports, outside the measurement
            for domain, file, _ in TARGETS:
                started = time.process_time()
                outcome, code, text = run_case(box.argv(domain, file, "validate"))
                base_times.append(time.process_time() - started)
                if outcome != "ok" or code != 0:
                    raise RuntimeError(f"the unmutated {domain}/{file} does not validate ({outcome}, exit {code}): "
                                       f"{text[-400:]}")
            started_all, times = time.process_time(), []
            for _ in range(cases):
                domain, file, command, m = draw(rng)
                original = (box.root / domain / file).read_bytes()
                with box.mutated(domain, file, mutate(original, m)) as path:
                    started = time.process_time()
                    outcome, code, text = run_case(box.argv(domain, file, command))
                    times.append(time.process_time() - started)
                counts[f"{command} exit {code if outcome != 'hang' else 'hang'}"] += 1
                label = f"{domain}/{file} {m.op} at {m.at:.3f} span {m.span:.3f} token {m.token[:30]!r} {command}"
                first = " ".join(text.strip().splitlines()[-1:])[:300]
                if outcome in ("uncaught", "hang"):
                    problems[outcome].append(f"{label}: {first}")
                elif code == 2 and path.name not in text and domain not in text:
                    problems["unnamed"].append(f"{label}: {first}")
                elif code == 2 and "failed to read this file" in text:
                    problems["kind_crash"].append(f"{label}: {first}")
            cpu = time.process_time() - started_all
    finally:
        logging.disable(logging.NOTSET)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {"cases": cases, "seed": seed, "by_command_and_exit": dict(sorted(counts.items())),
            "uncaught_exceptions": len(problems["uncaught"]), "hangs_over_5s": len(problems["hang"]),
            "exit2_without_file_name": len(problems["unnamed"]),
            "kind_crashes_reported_as_bad_input": len(problems["kind_crash"]),
            "peak_memory_mb": round(peak_mb, 1), "cpu_seconds": round(cpu, 1),
            "median_case_ms": round(1000 * float(np.median(times)), 2) if times else None,
            "baseline_unmutated_median_case_ms": round(1000 * float(np.median(base_times)), 2),
            "examples": {k: v[:5] for k, v in problems.items() if v}}


def run(quick: bool = False, cases: int | None = None, seed: int = 0) -> dict:
    """``tamp bench fuzz``: 10,000 cases (``--quick``: 300)."""
    return fuzz(cases if cases is not None else (300 if quick else 10_000), seed)
