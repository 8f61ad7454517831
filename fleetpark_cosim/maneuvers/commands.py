"""`fleetpark maneuvers build | check | build-exits | check-exits | export`: the libraries' command line."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Callable

from ..config import load_config
from ..outdir import ensure_writable_dir
from ..paths import DEFAULT_CONFIG
from .checks import CheckReport
from .library import LibraryError, Maneuver, ManeuverLibrary, check_maneuver, library_path

_HEADER = f"{'case':<24}{'samples':>8}{'duration_s':>11}{'path_m':>8}{'gears':>6}{'clearance_m':>12}  status"


def _row(m, report) -> str:
    status = "ok" if report.passed else "FAIL: " + "; ".join(report.failures)
    return (f"{m.case.name:<24}{m.n_samples:>8d}{m.duration_s:>11.2f}{m.path_length_m:>8.2f}"
            f"{m.gear_changes:>6d}{report.min_clearance_m:>12.3f}  {status}")


def _write_checked(lib: ManeuverLibrary, path: Path, what: str, label: str, t0: float) -> int:
    """Print a built library's check table; write it only if every check passed (`what` names its
    maneuvers in the error, `label` the library in the last line)."""
    print(_HEADER)
    for m in lib:
        print(_row(m, m.info.checks))
    failed = lib.failed_cases()
    if failed:
        raise LibraryError(f"{what} build failed its checks for {', '.join(c.name for c in failed)}; "
                           f"library not written")
    lib.save(path)
    print(f"wrote {path} ({label} {lib.library_id}, {time.perf_counter() - t0:.1f} s)")
    return 0


def _recheck(lib: ManeuverLibrary, check: Callable[[Maneuver], CheckReport], what: str) -> int:
    """Re-run every check on a stored library and print its table; 1 if any fails."""
    print(_HEADER)
    ok = True
    for m in lib:
        report = check(m)
        ok &= report.passed
        print(_row(m, report))
    print(f"{what} {lib.library_id}: {'all checks passed' if ok else 'CHECKS FAILED'}")
    return 0 if ok else 1


def build_handler(args: argparse.Namespace) -> int:
    """Solve every case, print the check table, write the library only if every check passes."""
    cfg = load_config(args.config)
    t0 = time.perf_counter()
    return _write_checked(ManeuverLibrary.build(cfg), library_path(cfg), "maneuver", "library", t0)


def check_handler(args: argparse.Namespace) -> int:
    """Re-run every check on the stored library; exit 1 if any fails."""
    cfg = load_config(args.config)
    return _recheck(ManeuverLibrary.load(cfg, build=False), lambda m: check_maneuver(cfg, m), "library")


def build_exits_handler(args: argparse.Namespace) -> int:
    """Solve every exit case, print the check table, write the exit library only if every check passes."""
    from .exits import build_exits, exit_library_path

    cfg = load_config(args.config)
    t0 = time.perf_counter()
    return _write_checked(build_exits(cfg), exit_library_path(cfg), "exit maneuver", "exit library", t0)


def check_exits_handler(args: argparse.Namespace) -> int:
    """Re-run every check on the stored exit library; exit 1 if any fails."""
    from .exits import check_exit, load_exits

    cfg = load_config(args.config)
    return _recheck(load_exits(cfg, build=False), lambda m: check_exit(cfg, m), "exit library")


def export_handler(args: argparse.Namespace) -> int:
    """Write one CSV per maneuver (maneuver frame) into OUT_DIR."""
    from .export import export_csv  # pandas: only when a library is exported

    out_dir = ensure_writable_dir(Path(args.out_dir).expanduser().resolve(), "OUT_DIR")
    cfg = load_config(args.config)
    lib = ManeuverLibrary.load(cfg)
    paths = export_csv(lib, out_dir)
    print(f"wrote {len(paths)} maneuvers to {paths[0].parent}", file=sys.stdout)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add `maneuvers` with its sub-commands build, check, export."""
    p = subparsers.add_parser("maneuvers", help="build, check or export the parking maneuver library")
    sub = p.add_subparsers(dest="maneuvers_command", required=True)
    for name, handler, text in (("build", build_handler, "solve every maneuver and write the library"),
                                ("check", check_handler, "re-run every check on the stored library"),
                                ("build-exits", build_exits_handler,
                                 "solve every exit maneuver (spot to lane) and write the exit library"),
                                ("check-exits", check_exits_handler, "re-run every check on the exit library"),
                                ("export", export_handler, "write one CSV per maneuver")):
        q = sub.add_parser(name, help=text)
        if name == "export":
            q.add_argument("out_dir", metavar="OUT_DIR", help="folder for the CSV files")
        q.add_argument("--config", default=str(DEFAULT_CONFIG), help="scenario TOML (default: the paper's)")
        q.set_defaults(func=handler)
