"""The ``tamp`` command line: validate, plan, run, test, learn, teach, bench.

Exit codes: 0 success, 1 the task failed (goal not reached, a scenario failed),
2 bad input (a message naming file and line, never a traceback), 3 an internal error (a bug:
one line asking for a report; ``-v`` adds the traceback).
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import os
import sys
import traceback
from pathlib import Path
from typing import Sequence

from . import __version__
from .artifacts import write_text_atomic
from .errors import InputError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
MAX_NAME_BYTES = 255  # one component of a path, on common file systems


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own exit code 2 is ours too; keep its message short
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"tamp: error: {message}\n")


def _count(minimum: int):
    """An argparse type: a whole number >= ``minimum``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} is below the minimum {minimum}")
        return value

    return parse


def _output_path(text: str) -> Path:
    """An argparse type for a path tamp writes: no NUL byte, no over-long name (checked before any work)."""
    if "\x00" in text:
        raise argparse.ArgumentTypeError("the path contains a NUL byte")
    long = [part for part in Path(text).parts if len(part.encode()) > MAX_NAME_BYTES]
    if long:
        raise argparse.ArgumentTypeError(f"a name in the path has {len(long[0].encode())} bytes; the limit is {MAX_NAME_BYTES}")
    return Path(text)


def _input_path(text: str) -> Path:
    """An argparse type for a path tamp reads: no NUL byte (a file of that name cannot exist)."""
    if "\x00" in text:
        raise argparse.ArgumentTypeError("the path contains a NUL byte")
    return Path(text)


def _world_help(full: bool) -> str:
    text = "the world to run in (default: the domain's first, the simulator when it has a scene)"
    if not full:  # listing the worlds imports every kind: only worth it when help is shown
        return text
    from .kinds import kind_worlds

    return text + "; by kind: " + "; ".join(f"{k}: {', '.join(w)}" for k, w in kind_worlds().items())


def _budget_options(p: argparse.ArgumentParser) -> None:
    """Overrides of the domain's solve budget (its limits:), for plan and run."""
    p.add_argument("--method", choices=("auto", "vi", "search", "lrtdp"),
                   help="symbolic planner: value iteration, heuristic search (ILAO*), labelled RTDP, "
                        "or auto (VI when small, else ILAO*)")
    p.add_argument("--heuristic", choices=("hmax", "ff"),
                   help="heuristic of search and lrtdp: hmax (admissible, optimal; the default) or ff "
                        "(FF's relaxed plan: better informed, not admissible, so not optimal)")
    p.add_argument("--time", type=_positive, help="wall-clock seconds per solve")
    p.add_argument("--cpu-time", type=_positive, help="CPU seconds per solve (the same on a busy machine)")
    p.add_argument("--max-states", type=_count(1), help="states a solve may enumerate or expand")


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text} must be above 0")
    return value


def build_parser(help_requested: bool = True) -> argparse.ArgumentParser:
    parser = _Parser(prog="tamp", description="Task-and-motion planning for assistive human-robot interaction.")
    parser.add_argument("-v", "--verbose", action="store_true", help="log planner and world details")
    parser.add_argument("--version", action="version", version=f"tamp {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    # -v also after the subcommand (`tamp run -v ...`); SUPPRESS keeps the top-level value otherwise
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    jobs = argparse.ArgumentParser(add_help=False)  # bench and learn: where their repeats run as sweep jobs
    jobs.add_argument("--backend", choices=("serial", "processes", "ray"),
                      help="where the repeats run as sweep jobs, the same results on every backend "
                           "(default: serial; processes with --workers, ray with --address)")
    jobs.add_argument("--workers", type=_count(1), help="worker processes (default: the local cores; ray: the cluster's CPUs)")
    jobs.add_argument("--address", help="ray: a cluster's head address, or 'auto' (default: a local Ray instance)")

    p = sub.add_parser("validate", parents=[common], help="check domain, user and scenario files")
    p.add_argument("paths", nargs="+", type=_input_path)

    p = sub.add_parser("plan", parents=[common], help="solve a domain from its initial state and show the policy")
    p.add_argument("path", type=_input_path)
    p.add_argument("--user", type=_input_path)
    p.add_argument("--json", action="store_true", help="print the policy as JSON (each state once, by id)")
    p.add_argument("--summary", action="store_true", help="only the statistics and counts (for large policies)")
    _budget_options(p)

    p = sub.add_parser("run", parents=[common], help="plan and execute a domain in a world")
    p.add_argument("path", type=_input_path)
    p.add_argument("--user", type=_input_path)
    p.add_argument("--world", help=_world_help(help_requested))
    p.add_argument("--seed", type=_count(0), default=0)
    p.add_argument("--gui", action="store_true", help="open the pybullet window (sim world)")
    p.add_argument("--dynamics", action="store_true",
                   help="drive the arm by pybullet motor control with force limits instead of setting joint states (sim world)")
    p.add_argument("--trace", type=_output_path, help="write one JSON line per step to this file")
    p.add_argument("--snapshots", type=_output_path, help="write PNG scene snapshots here (sim world)")
    p.add_argument("--max-steps", type=_count(1))
    p.add_argument("--max-replans", type=_count(0))
    p.add_argument("--no-adapt", action="store_true", help="never change the user model during the run")
    p.add_argument("--events", type=_input_path,
                   help="a YAML file of what the person does and says during the run (a scenario's events: syntax)")
    _budget_options(p)
    p.add_argument("--anytime", action="store_true",
                   help="when a solve runs out of budget, act on its best policy so far (replanning where it has no step)")
    p.add_argument("--json", action="store_true", help="print the trace lines and summary as JSON")
    p.add_argument("--person", help="who the person is: start from what earlier runs learned about them, and keep what this one learns")
    p.add_argument("--profile-dir", type=_output_path, help="where person profiles live (default $TAMP_PROFILE_DIR or ~/.tamp/profiles)")

    p = sub.add_parser("profile", parents=[common], help="show or forget what the robot learned about a person")
    p.add_argument("action", choices=("show", "reset", "list"))
    p.add_argument("person", nargs="?")
    p.add_argument("--profile-dir", type=_output_path, help="where person profiles live (default $TAMP_PROFILE_DIR or ~/.tamp/profiles)")

    p = sub.add_parser("test", parents=[common], help="run scenario regression tests")
    p.add_argument("paths", nargs="*", type=_input_path)
    p.add_argument("--workers", type=_count(1), default=1, help="run scenarios in N local processes (same lines, same order)")
    p.add_argument("--against-serial", action="store_true",
                   help="run the scenarios serially first, then check the lines are the same and print the speed-up")

    p = sub.add_parser("sweep", parents=[common], help="run a sweep file: users x worlds x parameter grid x seeds")
    p.add_argument("file", type=_input_path)
    p.add_argument("--backend", choices=("serial", "processes", "ray"), default="serial")
    p.add_argument("--workers", type=_count(1), help="worker processes (default: the local cores; ray: the cluster's CPUs)")
    p.add_argument("--address", help="ray: a cluster's head address, or 'auto' (default: a local Ray instance)")
    p.add_argument("--out", type=_output_path, help="JSON-lines records (default out/sweeps/<sweep name>.jsonl)")
    p.add_argument("--resume", action="store_true", help="continue the --out file: run only the jobs not in it")
    p.add_argument("--plot", type=_output_path, help="write the sweep's figure (its plot: y against x) as a PNG")

    p = sub.add_parser("learn", parents=[common, jobs], help="fit (and cache) what a domain learns from its data")
    p.add_argument("path", type=_input_path)
    p.add_argument("--plot", action="store_true", help="write PNGs of demonstrations and models")
    p.add_argument("--force", action="store_true", help="refit even when the cache is up to date")

    p = sub.add_parser("teach", parents=[common], help="write demonstrations from a YAML spec or a recording CSV")
    p.add_argument("spec", type=Path, nargs="?", help="the teaching spec (docs/teaching.md)")
    p.add_argument("--csv", type=Path, help="convert a recording (CSV of end-effector and frame poses) instead")
    p.add_argument("--out", type=Path, required=True, help="the demonstration folder to write, e.g. demos/offer_cup")
    p.add_argument("--force", action="store_true", help="replace an existing demonstration folder")

    p = sub.add_parser("import", parents=[common], help="translate a PPDDL domain and problem into a domain.yaml")
    p.add_argument("format", choices=("ppddl",), help="the file format (ppddl: the IPPC subset of PPDDL)")
    p.add_argument("domain", type=_input_path)
    p.add_argument("problem", type=_input_path)
    p.add_argument("-o", "--out", type=_output_path, required=True, help="the domain.yaml to write")

    p = sub.add_parser("export", parents=[common], help="write a symbolic domain as PPDDL (domain.pddl, problem.pddl)")
    p.add_argument("format", choices=("ppddl",), help="the file format (ppddl: the IPPC subset of PPDDL)")
    p.add_argument("path", type=_input_path)
    p.add_argument("--user", type=_input_path, help="whose preferences price the motions (default: the domain's default user)")
    p.add_argument("-o", "--out", type=_output_path, required=True, help="the folder to write")

    p = sub.add_parser("bench", parents=[common, jobs], help="run benchmarks; prints one JSON object per benchmark")
    p.add_argument("names", nargs="*")
    p.add_argument("--json", action="store_true", help="print only the JSON object")
    p.add_argument("--quick", action="store_true", help="small sizes (a smoke test)")
    p.add_argument("--long", action="store_true",
                   help="planner: also triangle-tireworld beyond p10, the largest size solved in 60 and 600 CPU-s")
    p.add_argument("--plot", action="store_true", help="write the benchmark's figures")
    p.add_argument("--seed", type=_count(0), help="fuzz: the seed of its mutations (default 0; a fresh seed gives fresh cases)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser(help_requested=bool({"-h", "--help"} & set(argv))).parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    from . import commands

    handler = getattr(commands, f"cmd_{args.command}")
    try:
        return handler(args)
    except InputError as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_FAILED
    except BrokenPipeError:  # `tamp plan ... | head`: the reader left; not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except Exception as exc:  # noqa: BLE001 - the last line of defence: bad input of a lower layer, else a bug
        if _is_input_error(exc):
            print(str(exc), file=sys.stderr)
            return EXIT_BAD_INPUT
        if args.verbose:
            traceback.print_exc()
        print(f"tamp: internal error ({type(exc).__name__}: {_one_line(exc)}); this is a bug in tamp: please report it "
              f"with the command line that caused it (-v shows the traceback)", file=sys.stderr)
        return EXIT_INTERNAL


def _is_input_error(exc: BaseException) -> bool:
    """Errors of the lower layers that describe a bad file (robots, primitives and safeio have their own types)."""
    from safeio import InputProblem
    from robots.errors import DescriptionError

    if isinstance(exc, (InputProblem, DescriptionError)):
        return True
    demos = sys.modules.get("primitives.demos")  # only loaded when demonstrations were read
    return demos is not None and isinstance(exc, demos.DemoFileError)


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text if len(text) <= 200 else text[:197] + "..."


def write_atomically(path: Path, text: str) -> None:
    """Write a whole file or nothing (no half-written trace when a run is interrupted)."""
    if path.is_dir():
        raise InputError.at(path, None, None, "is a directory, not a file", "give a file name such as run.jsonl")
    write_text_atomic(path, text)


def _finite(obj):
    """JSON has no NaN or infinity: write them as null."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def dumps(obj, indent: int | None = None) -> str:
    return json.dumps(_finite(obj), sort_keys=False, default=str, allow_nan=False, indent=indent)


if __name__ == "__main__":
    sys.exit(main())
