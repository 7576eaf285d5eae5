"""What each ``tamp`` subcommand does; :mod:`tamp.cli` parses arguments and maps errors to exit codes."""

from __future__ import annotations

import dataclasses
import importlib
import os
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from .cli import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK, dumps, write_atomically
from .errors import InputError
from .executive import TraceLine, run_episode
from .kinds import load_domain
from .profiles import ProfileStore, check_person, recall, remember
from .progress import ConsoleProgress
from .plan_json import policy_json, policy_summary
from .plan_json import summary_lines as policy_summary_lines
from .report import describe_domain, policy_lines, step_line, summary_lines
from .sdk import Budget, DataChecked, Domain, Learnable, Personal, PlanStatus, SceneChecked, Tabulated, WorldConfig
from .worlds import check_world, open_world
from .yamlsource import YMap, load_file
from .sweep_command import cmd_sweep  # noqa: F401
from .interop_command import cmd_export, cmd_import  # noqa: F401


def _err(text: str) -> None:
    print(text, file=sys.stderr)


# ----------------------------------------------------------------------------- validate


def _validate_one(path: Path, broken: set[Path]) -> list[str]:
    """Validate one file; returns the lines to print. Raises InputError on errors.

    ``broken`` holds the domain files that already failed, so their users are not reported again."""
    node = load_file(path, "file")
    if path.parent.name == "sweeps":
        from .sweep_file import load_sweep

        sweep = load_sweep(path)
        return [f"ok   {path}  (sweep: {len(sweep.jobs())} jobs)"]
    if isinstance(node, YMap) and ("expect" in node or path.parent.name == "scenarios"):
        from .scenarios import load_scenario

        scenario = load_scenario(path)
        return [f"ok   {path}  (scenario '{scenario.name}', world {scenario.world}, seed {scenario.seed})"]
    home = _domain_of_user_file(path)
    if home is not None:
        if home.resolve() in broken:
            return [f"skip {path}  (its domain {home} has errors, reported above)"]
        domain = load_domain(home)
        user = domain.load_user(path)
        info = domain.user_info(user)
        return [f"ok   {path}  (user '{info.name}' for {domain.name})"] + [w.format() for w in info.warnings]
    domain = load_domain(path)
    if isinstance(domain, SceneChecked):
        domain.check_scene()
    if isinstance(domain, DataChecked):
        domain.check_data()
    lines = [f"ok   {path}  ({describe_domain(domain)})"]
    lines += [w.format() for w in domain.info.warnings]
    return lines


def _domain_of_user_file(path: Path) -> Path | None:
    """users/x.yaml belongs to ../domain.yaml; scenarios/users/x.yaml to ../../domain.yaml."""
    if path.parent.name != "users":
        return None
    for folder in (path.parent.parent, path.parent.parent.parent):
        if (folder / "domain.yaml").exists():
            return folder / "domain.yaml"
    return None


def _expand(paths: list[Path]) -> list[Path]:
    files: list[Path] = []
    for path in paths:
        if path.is_dir() and not (path / "domain.yaml").exists() and list(path.glob("*/domain.yaml")):
            files += _expand(sorted(p.parent for p in path.glob("*/domain.yaml")))  # a folder of domains
        elif path.is_dir():
            files += [path / "domain.yaml"] if (path / "domain.yaml").is_file() else []
            files += sorted((path / "users").glob("*.yaml")) + sorted((path / "scenarios").glob("*.yaml"))
            files += sorted((path / "scenarios" / "users").glob("*.yaml"))
            if not files:
                raise InputError.at(path, None, None, "no domain.yaml in this folder", "give a domain file or a domain folder")
        else:
            files.append(path)
    return files


def cmd_validate(args) -> int:
    failed = 0
    broken: set[Path] = set()
    for path in _expand(args.paths):
        try:
            for line in _validate_one(path, broken):
                print(line)
        except InputError as exc:
            failed += 1
            if path.name == "domain.yaml":
                broken.add(path.resolve())
            _err(str(exc))
    return EXIT_BAD_INPUT if failed else EXIT_OK


# ----------------------------------------------------------------------------- plan and run


def resolve_domain_path(path: Path) -> Path:
    """A domain file, a domain folder, or a bare domain name found under ./domains."""
    if not path.exists() and len(path.parts) == 1 and (Path("domains") / path).is_dir():
        return Path("domains") / path
    return path


def resolve_user_path(domain, user: Path) -> Path:
    """A user file, or a bare name such as 'cautious' for the domain's users/cautious.yaml."""
    if user.exists() or len(user.parts) > 1:
        return user
    folder = domain.source.parent / "users"
    candidate = folder / (user.name if user.suffix == ".yaml" else f"{user.name}.yaml")
    if candidate.exists():
        return candidate
    known = ", ".join(sorted(p.stem for p in folder.glob("*.yaml"))) or "(none)"
    raise InputError.at(user, None, None, "user file not found", f"give a path, or one of this domain's users: {known}")


def _domain_and_user(args):
    domain = load_domain(resolve_domain_path(args.path))
    user = domain.load_user(resolve_user_path(domain, args.user)) if args.user else domain.default_user()
    return domain, user


def plan_budget(domain: Domain, args) -> Budget:
    """The domain's solve budget with what the command line overrides (--time, --cpu-time, --max-states, --method, --heuristic)."""
    base = domain.info.limits.budget()
    return Budget(args.time if args.time is not None else base.seconds,
                  args.max_states if args.max_states is not None else base.max_states,
                  args.cpu_time if args.cpu_time is not None else base.cpu_seconds, args.method or base.method,
                  heuristic=args.heuristic or base.heuristic)


def cmd_plan(args) -> int:
    domain, user = _domain_and_user(args)
    ensure_learned(domain, domain.worlds()[-1].name, ConsoleProgress())
    result = domain.planner(user).solve(domain.initial_state(user), plan_budget(domain, args))
    who = domain.user_info(user)
    head = {"domain": domain.name, "user": who.name, "status": result.status.value}
    if result.policy is None:  # the budget ran out: a status with its reason, never a traceback
        if args.json:
            print(dumps(head | {"reason": result.reason}))
        else:
            print(f"{domain.name}: {PLAN_ENDINGS.get(result.status, result.status.value)}: {result.reason}")
        return EXIT_FAILED
    policy = result.policy
    table = policy.table() if isinstance(policy, Tabulated) else []
    if args.json:
        body = {"summary": policy_summary(table)} if args.summary else policy_json(table)
        print(dumps(head | {"reason": result.reason, "stats": vars(policy.stats)} | body))
    else:
        if result.status in PLAN_ENDINGS:
            print(f"{domain.name}: {PLAN_ENDINGS[result.status]}: {result.reason}")
        shared = policy_json(table)["static"] if len(table) > 1 else []
        if shared:  # atoms every state shares are printed once, not in every row
            common = set(shared)
            table = [dataclasses.replace(row, state=tuple(a for a in row.state if a not in common)) for row in table]
        lines = policy_lines(domain, who, result, table)
        if shared:
            lines.insert(2, f"in every state: {' & '.join(shared)}")
        print("\n".join(lines[:2] + policy_summary_lines(policy_summary(table)) if args.summary else lines))
        if not isinstance(policy, Tabulated):
            print(f"(the policy of kind {domain.info.kind} does not list its states; 'tamp run' shows what it does)")
    return EXIT_OK if result.status is PlanStatus.SOLVED else EXIT_FAILED


PLAN_ENDINGS = {PlanStatus.TIMEOUT: "planning time budget exhausted", PlanStatus.STATE_LIMIT: "planning state budget exhausted"}


def ensure_learned(domain: Domain, world: str, progress: ConsoleProgress) -> None:
    """Train what a run in ``world`` needs and has no current cache for, saying so first: never silently."""
    if not isinstance(domain, Learnable):
        return
    stale = domain.stale_artifacts(world)
    if not stale:
        return
    progress.say(f"{domain.name}: no current cache for {', '.join(stale)}: training now "
                 f"('tamp learn {domain.source.parent}' does this ahead of time)")
    for line in domain.learn(progress):
        progress.say(line)


def check_writable_folder(flag: str, folder: Path | None) -> None:
    """A folder an output goes to must be a folder we can create or write, checked before the run starts."""
    if folder is None:
        return
    existing = next((p for p in (folder, *folder.parents) if p.exists()), None)
    if existing is not None and not existing.is_dir():
        raise InputError.at("<command line>", None, None, f"{flag}: {existing} is a file, so {folder} cannot be a folder",
                            f"give {flag} a path inside a folder")
    try:  # really try: permission bits say nothing for root or for /proc-like file systems
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise InputError.at("<command line>", None, None, f"{flag}: cannot write in {folder} ({exc.strerror or exc})",
                            f"give {flag} a path in a folder you can write") from None


def load_run_events(domain: Domain, path: Path) -> tuple:
    """``tamp run --events FILE``: what the person does and says during the run, in a scenario's
    ``events:`` syntax (a bare list, or a mapping with ``events:``), checked before the run starts."""
    node = load_file(path, "events file", finite=True)
    if isinstance(node, YMap):
        extra = [k for k in node if k != "events"]
        if extra or "events" not in node:
            where = node.where_key(extra[0]) if extra else node.pos
            raise InputError.at(path, *(where or (None, None)), "an events file holds only 'events:'",
                                "write 'events:' followed by a list, as in a scenario")
        node = node["events"]
    return tuple(domain.load_events(node, path))


def cmd_run(args) -> int:
    domain, user = _domain_and_user(args)
    events = load_run_events(domain, args.events) if args.events else ()
    store = ProfileStore(args.profile_dir) if args.person else None
    continuing = ""
    if store is not None:
        if not isinstance(domain, Personal):
            _err(f"note: kind {domain.info.kind} keeps nothing about a person; --person changes nothing")
            store = None
        else:
            check_person(args.person)
            before = user
            user = recall(store, args.person, domain, user)
            continuing = f", continuing from {args.person}'s profile" if user is not before else f", first visit of {args.person}"
    world_name = args.world or domain.worlds()[0].name
    check_world(domain, world_name)
    if not domain.world(world_name).motion and (args.gui or args.snapshots or args.dynamics):
        motion_worlds = [w.name for w in domain.worlds() if w.motion]
        raise InputError.at("<command line>", None, None,
                            f"--gui, --snapshots and --dynamics need a simulated world, not '{world_name}'",
                            f"add --world {motion_worlds[0]}" if motion_worlds else "drop --gui / --snapshots / --dynamics")
    if args.gui and not os.environ.get("DISPLAY"):
        raise InputError.at("<command line>", None, None, "--gui needs a display, and DISPLAY is not set",
                            "run without --gui (pybullet DIRECT), or start an X server / set DISPLAY")
    config = WorldConfig(world_name, user, np.random.default_rng(args.seed), events, gui=args.gui,
                         snapshot_dir=args.snapshots, dynamics=args.dynamics)
    if args.trace and args.trace.is_dir():
        raise InputError.at(args.trace, None, None, "is a directory, not a file", "give a file name such as run.jsonl")
    for flag, folder in (("--trace", args.trace.parent if args.trace else None), ("--snapshots", args.snapshots),
                         ("--profile-dir", store.folder if store is not None else None)):
        check_writable_folder(flag, folder)
    ensure_learned(domain, world_name, ConsoleProgress())
    lines: list[TraceLine] = []
    who = domain.user_info(user)
    header = {"run": {"domain": domain.name, "kind": domain.info.kind, "source": str(domain.source), "user": who.name,
                      "world": world_name, "seed": args.seed}}

    def show(line: TraceLine) -> None:
        lines.append(line)
        if args.json:
            print(dumps(line.to_json()), flush=True)
        else:
            print(step_line(line), flush=True)

    if args.json:
        print(dumps(header), flush=True)
    else:
        print(f"{domain.name}: user {who.describe()}{continuing}, world {world_name}, seed {args.seed}")
    world = open_world(domain, config)
    started = time.perf_counter()
    try:
        episode = run_episode(domain, user, world, max_steps=args.max_steps, max_replans=args.max_replans,
                              adapt=not args.no_adapt, budget=plan_budget(domain, args), anytime=args.anytime,
                              on_step=show)
    finally:
        world.close()
    wall = time.perf_counter() - started
    kept = remember(store, args.person, domain, episode.user, episode.policy) if store is not None else None
    summary = episode.summary_json() | {"wall_seconds": round(wall, 3),
                                        "simulated_seconds": round(sum(l.result.duration for l in lines), 3)}
    if kept is not None:
        summary["profile"] = str(kept)
    if args.trace:
        text = dumps(header) + "\n" + "".join(dumps(l.to_json()) + "\n" for l in lines) + dumps(summary) + "\n"
        write_atomically(args.trace, text)
    if args.json:
        print(dumps(summary))
    else:
        for line in summary_lines(episode, wall):
            print(line)
        if args.trace:
            print(f"trace written to {args.trace}")
        if kept is not None:
            print(f"what this run learned about {args.person} is kept in {kept}")
    return EXIT_OK if episode.succeeded else EXIT_FAILED


def cmd_profile(args) -> int:
    store = ProfileStore(args.profile_dir)
    if args.action == "list":
        people = store.people()
        for person in people:
            print(person)
        if not people:
            print(f"no profiles in {store.folder}")
        return EXIT_OK
    if not args.person:
        raise InputError.at("<command line>", None, None, f"'tamp profile {args.action}' needs a person id",
                            f"write 'tamp profile {args.action} alice'")
    person = check_person(args.person)
    if args.action == "reset":
        print(f"forgot {person} ({store.path(person)})" if store.reset(person) else f"no profile of {person} in {store.folder}")
        return EXIT_OK
    profile = store.read(person)
    if profile is None:
        print(f"no profile of {person} in {store.folder}")
        return EXIT_OK
    print(dumps(profile, indent=1))
    return EXIT_OK


# ----------------------------------------------------------------------------- test, learn, bench


def cmd_test(args) -> int:
    from .scenarios import find_scenarios

    if args.paths:
        paths = find_scenarios(args.paths)
    elif Path("domain.yaml").is_file():
        print("running the scenarios of the domain in this folder (./scenarios)")
        paths = find_scenarios([Path("domain.yaml")])
    else:
        where = _default_domains()
        print(f"running the scenarios of the shipped domains ({where}/*/scenarios)")
        paths = find_scenarios([where])
    if args.against_serial:
        serial = run_suite(paths, 1, echo=False)
        print(f"serially: {len(paths)} scenarios in {serial.wall:.1f} s (lines not shown; the {args.workers}-worker run follows)")
    suite = run_suite(paths, args.workers, echo=True)
    if args.workers > 1:
        print(f"{len(paths)} scenarios in {suite.wall:.1f} s on {args.workers} workers")
    if args.against_serial:
        same = untimed(serial.lines) == untimed(suite.lines)
        print(f"against serial: {'the same lines in the same order' if same else 'DIFFERENT lines from the serial run'}; "
              f"{serial.wall:.2f} s serially, {suite.wall:.2f} s on {args.workers} workers: "
              f"{serial.wall / max(suite.wall, 1e-9):.2f}x faster")
    if suite.errors:
        print(f"{suite.errors} of the failed scenario files could not be loaded (ERROR above)")
    print(f"{suite.passed} passed, {suite.failed} failed" + (f", {suite.known} known failures" if suite.known else ""))
    if suite.errors:
        return EXIT_BAD_INPUT
    if args.against_serial and not same:
        return EXIT_FAILED
    return EXIT_OK if suite.failed == 0 and suite.passed > 0 else EXIT_FAILED


@dataclasses.dataclass
class SuiteRun:
    lines: list[str]
    passed: int
    failed: int
    errors: int
    wall: float
    known: int = 0  # failing scenarios marked known_failure: reported, not counted as failed


def run_suite(paths: list[Path], workers: int, echo: bool) -> SuiteRun:
    """Run scenario files on ``workers`` processes (1: here), their lines in file order (printed as they
    become due when ``echo``)."""
    from .sweep.ordered import ordered_map

    run, started = SuiteRun([], 0, 0, 0, 0.0), time.perf_counter()
    for outcome in ordered_map(scenario_report, paths, workers):
        status, lines = outcome.value or ("error", [f"ERROR {paths[outcome.index]}\n{outcome.error}"])
        run.passed += status == "pass"
        run.known += status == "known"
        run.failed += status not in ("pass", "known")
        run.errors += status == "error"
        run.lines += lines
        for line in lines if echo else ():
            print(line, flush=True)
    run.wall = time.perf_counter() - started
    return run


def untimed(lines: list[str]) -> list[str]:
    """Scenario lines without their run times (which differ between runs)."""
    return [re.sub(r", \d+ ms\)", ")", line) for line in lines]


def scenario_report(path: Path) -> tuple[str, list[str]]:
    """Run one scenario file: ("pass" | "known" | "fail" | "error", the lines ``tamp test`` prints). Module-level:
    ``tamp test --workers N`` runs it in worker processes."""
    from .scenarios import load_scenario, run_scenario

    started = time.perf_counter()
    try:
        result = run_scenario(load_scenario(path))
    except InputError as exc:
        return "error", [f"ERROR {path}\n{exc}"]
    known = result.scenario.known_failure
    if result.passed and known:  # strict, as in pytest: a known failure that passes needs its mark removed
        return "fail", [f"FIXED {path}  {result.scenario.name}: passes although marked known_failure",
                        "        - remove the known_failure: line from the scenario file"]
    if result.passed:
        return "pass", [f"PASS  {path}  {result.scenario.name}  ({result.episode.steps} steps, "
                        f"{result.episode.replans} replans, {(time.perf_counter() - started) * 1000:.0f} ms)"]
    if known:
        return "known", [f"KNOWN {path}  {result.scenario.name}: fails as known ({known})"]
    return "fail", [f"FAIL  {path}  {result.scenario.name}", *(f"        - {f}" for f in result.failures)]


def _default_domains() -> Path:
    """./domains, else the domains folder shipped beside the package (an editable install)."""
    here = Path("domains")
    return here if here.is_dir() else Path(__file__).resolve().parents[1] / "domains"


def cmd_teach(args) -> int:
    from .teach_command import cmd_teach as teach  # numpy / scipy only when teaching

    return teach(args)


def cmd_learn(args) -> int:
    domain = load_domain(resolve_domain_path(args.path))
    if not isinstance(domain, Learnable):
        raise InputError.at(domain.source, None, None, f"domain {domain.name} (kind {domain.info.kind}) has nothing to learn",
                            "only kinds that learn from data (primitives, policies, profiles) take 'tamp learn'")
    if args.plot and not domain.draws_plots:
        raise InputError.at(domain.source, None, None, f"domain {domain.name} draws no learning plots", "drop --plot")
    with _jobs_backend(args):
        for line in domain.learn(ConsoleProgress(sys.stdout), force=args.force, plot=args.plot):
            print(line)
    return EXIT_OK


# benchmark name -> whether it draws figures (--plot)
BENCHMARKS = {"planner": False, "primitives": False, "motion": False, "shoe-sim": False, "backpack": True, "tidying": False, "workbench": True, "handover": True,
              "sweep": False, "fuzz": False}


LONG_BENCHMARKS = ("planner",)  # benchmarks with searches too long for the default run (--long)
SEEDED_BENCHMARKS = ("fuzz",)  # benchmarks whose cases are drawn from one seed (--seed)


def cmd_bench(args) -> int:
    names = args.names or ["planner"]
    for name in names:
        if name not in BENCHMARKS:
            raise InputError.at("<command line>", None, None, f"unknown benchmark '{name}'", f"use one of {', '.join(BENCHMARKS)}")
    for name in names:
        module = importlib.import_module(f"tamp.bench.{name.replace('-', '_')}")
        kwargs = {"quick": args.quick}
        if args.long:
            if name not in LONG_BENCHMARKS:
                raise InputError.at("<command line>", None, None, f"benchmark '{name}' has no long mode",
                                    f"drop --long (it is for {', '.join(LONG_BENCHMARKS)})")
            kwargs["long"] = True
        if args.seed is not None:
            if name not in SEEDED_BENCHMARKS:
                raise InputError.at("<command line>", None, None, f"benchmark '{name}' takes no seed",
                                    f"drop --seed (it is for {', '.join(SEEDED_BENCHMARKS)})")
            kwargs["seed"] = args.seed
        if args.plot:
            if not BENCHMARKS[name]:
                raise InputError.at("<command line>", None, None, f"benchmark '{name}' draws no figures", "drop --plot")
            kwargs["plot"] = True
        if not args.json:
            _err(f"running benchmark {name} ...")
        with _jobs_backend(args) as backend:
            result = module.run(**kwargs)
            on = {} if backend.name == "serial" else {"backend": backend.name, "workers": backend.workers}
        print(dumps({"benchmark": name, **on, **result}, indent=None if args.json else 2))
    return EXIT_OK


def _jobs_backend(args):
    """The backend a benchmark's (or a learning loop's) repeats run on (``--backend``, ``--workers``, ``--address``), made current
    for :func:`tamp.sweep.distribute.map_jobs`. On a cluster every node needs this checkout, installed, at the
    same path: benchmarks name their domains and caches by absolute path, so nothing is shipped."""
    from .sweep.backends import make_backend
    from .sweep.distribute import using

    name = args.backend or ("ray" if args.address else "processes" if args.workers else "serial")
    if name == "serial" and (args.workers or args.address):
        raise InputError.at("<command line>", None, None, "--workers and --address are for the processes and ray backends",
                            "use --backend processes (or ray), or drop them")
    if args.address and name != "ray":
        raise InputError.at("<command line>", None, None, "--address is for the ray backend", "use --backend ray")
    try:
        backend = make_backend(name, args.workers, args.address)
    except RuntimeError as exc:  # ray is not installed
        raise InputError.at("<command line>", None, None, str(exc), "use --backend processes, or install the extra") from None
    return using(backend)
