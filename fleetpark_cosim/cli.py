"""The `fleetpark` command line.

    fleetpark run [--config FILE] [--policy rs|is|fs] [--dp N] [--lanes 1|2] [--headway S] ...
    fleetpark bench [--repeats N]
    fleetpark maneuvers build|check|export ...
    fleetpark sweep ... / fleetpark report DIR
    fleetpark replay PATH / fleetpark record RUN_DIR

A user mistake (a bad flag value, a bad config, a missing library) prints one line on stderr
and exits with code 2; nothing else is caught. A run that did not complete exits with its own
code (RUN_EXIT_CODES), its run folder written; a run whose simulation crashed (guard.py) exits
with EXIT_CRASHED and one line naming it.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path
from typing import Sequence

from .config import ConfigError, ScenarioConfig, load_config
from .errors import UsageError
from .guard import run_guarded
from .outdir import RunFolder, output_path
from .paths import DEFAULT_CONFIG

EXIT_USAGE = 2
EXIT_TIMEOUT = 4   # `fleetpark run`: timing.max_sim_time_s came with vehicles still to park (status timeout)
EXIT_STALLED = 5   # `fleetpark run`: the run could not go on (status stalled: an unresolved deadlock)
RUN_EXIT_CODES = {"completed": 0, "timeout": EXIT_TIMEOUT, "stalled": EXIT_STALLED}

# Subcommands that live with their subsystem: command -> the module whose register(subparsers) adds it.
SUBSYSTEM_COMMANDS = {
    "maneuvers": "fleetpark_cosim.maneuvers.commands",
    "sweep": "fleetpark_cosim.sweep.commands",
    "report": "fleetpark_cosim.report.commands",
    "replay": "fleetpark_cosim.recording.commands",
    "record": "fleetpark_cosim.recording.commands",
    "scenario": "fleetpark_cosim.scenario.commands",
}
OWN_COMMANDS = ("run", "bench")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of every command; given the command about to run, only the subsystem module that
    adds it is imported (`fleetpark run` imports none; help and a mistyped command list them all)."""
    parser = argparse.ArgumentParser(prog="fleetpark", description="Fleet parking co-simulation with SUMO.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    _add_run(sub)
    _add_bench(sub)
    if command in OWN_COMMANDS:
        modules: tuple[str, ...] = ()
    elif command in SUBSYSTEM_COMMANDS:
        modules = (SUBSYSTEM_COMMANDS[command],)
    else:
        modules = tuple(dict.fromkeys(SUBSYSTEM_COMMANDS.values()))
    for module in modules:
        importlib.import_module(module).register(sub)
    return parser


def add_scenario_flags(p: argparse.ArgumentParser) -> None:
    """The flags that override a scenario config (shared by run and bench)."""
    p.add_argument("--config", type=Path, default=DEFAULT_CONFIG, help="scenario TOML (default: the paper's)")
    p.add_argument("--policy", help="rs | is | fs, or module:attribute of your own policy")
    p.add_argument("--dp", type=int, help="search interval Delta p of IS and FS")
    p.add_argument("--lanes", type=int, help="lanes open: 1 or 2")
    p.add_argument("--headway", type=float, help="mean inter-arrival time 1/lambda in seconds")
    p.add_argument("--vehicles", type=int, help="number of arriving vehicles")
    p.add_argument("--seed", type=int, help="root seed of every random choice")
    p.add_argument("--playback", help="per_step (the paper's) or physical")


# command-line flag -> (config section, field) it overrides
FLAG_FIELDS = {
    "policy": ("policy", "name"), "dp": ("policy", "dp"), "lanes": ("policy", "lanes"),
    "headway": ("arrivals", "mean_headway_s"), "vehicles": ("arrivals", "vehicles"),
    "seed": ("run", "seed"), "playback": ("timing", "playback"),
}


def scenario_from_args(args: argparse.Namespace) -> ScenarioConfig:
    """The config file with the command-line overrides applied, validated."""
    cfg = load_config(args.config)
    overrides: dict[str, dict] = {}
    for flag, (section, key) in FLAG_FIELDS.items():
        value = getattr(args, flag)
        if value is not None:
            overrides.setdefault(section, {})[key] = value
    return cfg.with_overrides(**overrides)


def default_run_dir(cfg: ScenarioConfig) -> Path:
    p = cfg.policy
    dp = f"-dp{p.dp}" if p.name in ("is", "fs") else ""
    # a rate profile has neither one headway nor a fixed number of vehicles
    demand = ("day" if cfg.demand.profile == "piecewise" else
              f"h{cfg.arrivals.mean_headway_s:g}_n{cfg.arrivals.vehicles}")
    name = f"{p.name.replace(':', '_').replace('.', '_')}{dp}_{p.lanes}L_{demand}_seed{cfg.run.seed}"
    return cfg.resolve_path(cfg.run.out_dir) / name


def _add_run(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="co-simulate one run of a scenario (headless) and write its run folder")
    add_scenario_flags(p)
    p.add_argument("--out", help="run folder (default: below run.out_dir of the config)")
    p.add_argument("--record", action="store_true", help="also write recording.rrd (Rerun) into the run folder")
    p.add_argument("--spawn", action="store_true", help="stream to a new Rerun viewer while running")
    p.add_argument("--connect", metavar="ADDRESS", help="stream to a running Rerun viewer (e.g. rerun+http://...)")
    p.add_argument("--no-fleet", action="store_true",
                   help="[scenario] configs: run the scenario's own traffic alone (the lot built, no fleet)")
    p.add_argument("--gui", action="store_true",
                   help="[scenario] configs: watch the run live in sumo-gui (through traci)")
    p.set_defaults(func=_cmd_run)


def _cmd_run(args: argparse.Namespace) -> int:
    """One run into its run folder: every input checked first (nothing written before), the folder
    written whole under its lock (outdir.RunFolder), the exit code saying how the run ended."""
    from .preflight import check_runnable

    cfg = scenario_from_args(args)
    if cfg.policy.name == "sumo" and (args.record or args.spawn or args.connect):
        raise UsageError("--record / --spawn / --connect: policy sumo (SUMO's own parking) has no recording; "
                         "its run folder holds SUMO's trajectories")
    if cfg.scenario is None and args.no_fleet:
        raise UsageError("--no-fleet: the config has no [scenario] (a lot alone has no other traffic)")
    if cfg.scenario is None and args.gui:
        raise UsageError("--gui: the config has no [scenario]; a lot alone opens in sumo-gui with "
                         "sumo_net/lot.sumocfg, and a run is watched in Rerun (--spawn)")
    out = output_path(args.out) if args.out is not None else default_run_dir(cfg)
    folder = RunFolder(out)
    folder.check()
    target = None
    if args.record or args.spawn or args.connect:
        from .recording.target import RecordingTarget, check_target

        target = RecordingTarget(path=(folder.partial / "recording.rrd") if args.record else None,
                                 spawn=args.spawn, connect=args.connect, name=folder.path.name)
        check_target(target)
    check_runnable(cfg)  # a config the run would refuse is refused before its folder exists
    return run_guarded(lambda: _with_user_errors(lambda: _run_into(folder, cfg, args, target, out)),
                       f"the run of {args.config} (seed {cfg.run.seed})", on_crash=folder.clear)


def _run_into(folder: RunFolder, cfg: ScenarioConfig, args: argparse.Namespace, target, out: Path) -> int:
    """The run itself (in the guarded child process): its folder written whole, its line printed."""
    from .lines import run_line
    from .run import run_scenario

    with folder as run_dir:
        summary = run_scenario(cfg, run_dir, record=target, no_fleet=args.no_fleet, gui=args.gui)
        replaced = folder.commit()
    print(run_line(summary, out))
    if replaced:
        print(f"fleetpark: replaced the earlier run in {out}", file=sys.stderr)
    return run_exit_code(summary["results"])


def run_exit_code(results: dict) -> int:
    """0 for a completed run; else the code of its status, the worst of every lot's (scenario.more_lots)."""
    lots = results.get("scenario", {}).get("lots", {})
    return max(RUN_EXIT_CODES[s] for s in (results["status"], *(r["status"] for r in lots.values())))


def _add_bench(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="time the paper run co-simulated against SUMO alone")
    p.add_argument("--config", type=Path, default=DEFAULT_CONFIG)
    p.add_argument("--repeats", type=int, default=5, help="repetitions of each measurement (median reported)")
    p.add_argument("--record", action="store_true", help="also time the run with a Rerun recording")
    p.set_defaults(func=_cmd_bench)


def _cmd_bench(args: argparse.Namespace) -> int:
    from .bench import run_benchmark

    if args.repeats < 1:
        raise UsageError(f"--repeats: must be at least 1, got {args.repeats}")
    cfg = load_config(args.config)
    if cfg.has_departures or cfg.demand.profile != "constant":
        raise UsageError(f"--config: {args.config} is a day (a rate profile or vehicles that leave); fleetpark bench "
                         f"times the paper run against SUMO alone: time a day with benchmarks/bench_day.py")
    for line in run_benchmark(cfg, args.repeats, with_recording=args.record):
        print(line, flush=True)
    return 0


def _with_user_errors(work) -> int:
    """work()'s exit code; a user mistake (ConfigError, UsageError, a subsystem's ValueError subclass)
    printed as one line, exit code 2."""
    try:
        return int(work() or 0)
    except (ConfigError, UsageError) as exc:
        print(f"fleetpark: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except ValueError as exc:
        # Subsystems raise ValueError subclasses for user mistakes (bad library, bad sweep range, ...).
        if type(exc) is ValueError:
            raise
        print(f"fleetpark: error: {exc}", file=sys.stderr)
        return EXIT_USAGE


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(argv[0] if argv and not argv[0].startswith("-") else None)
    args = parser.parse_args(argv)
    return _with_user_errors(lambda: args.func(args))


if __name__ == "__main__":
    sys.exit(main())
