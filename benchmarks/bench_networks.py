"""The lot in the corpus of networks (sumo_net/corpus): every case run as a user would, classified.

Each case runs `fleetpark run` in a subprocess of its own (sumo_net/corpus/check.py: ok, refused,
crash, hang or wrong); the table gives the outcomes per group and a line per case whose outcome
the case does not allow, with its reasons, the command that reproduces it and the first lines it
printed. Then, for the corpus's largest network (rand_large: 400 junctions, 450 background
vehicles), the co-simulation's CPU time against SUMO alone on the same demand, measured by
benchmarks/bench_town.py's method (its own process; the same merged network, the same vehicles,
removed at the takeover line instead of taken over).

Run:  python benchmarks/bench_networks.py [--group G] [--case NAME] [--jobs 1|2] [--timeout S]
                                          [--cpu-repeats N | --no-cpu] [--json FILE]
The corpus is (re)built into build/corpus first (make_corpus.py, a few seconds per network).
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "sumo_net" / "corpus"))
from check import DEFAULT_TIMEOUT_S, DEFAULT_WORK, OUTCOMES, CaseResult, run_case  # noqa: E402
from make_corpus import DEFAULT_OUT, select, write_corpus  # noqa: E402

LARGEST = "rand_large"


def run_all(folders: list[Path], jobs: int, timeout_s: float, work: Path) -> list[CaseResult]:
    """Every case (each in its own subprocess), `jobs` at a time; results in corpus order."""
    def one(folder: Path) -> CaseResult:
        result = run_case(folder, work, timeout_s)
        print(f"  {'pass' if result.passed else 'FAIL'} {result.line()[:200]} [{result.wall_s:.0f} s]", flush=True)
        return result

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(one, folders))


def table(results: list[CaseResult]) -> list[str]:
    """Outcomes per group, the failing cases with their reasons, and how often each check failed."""
    groups = list(dict.fromkeys(r.group for r in results))
    head = f"{'group':14s}" + "".join(f"{o:>9s}" for o in OUTCOMES) + f"{'cases':>7s}{'failing':>9s}"
    lines = [head, "-" * len(head)]
    for g in [*groups, "all"]:
        rows = [r for r in results if g in ("all", r.group)]
        n = Counter(r.outcome for r in rows)
        if g == "all":
            lines.append("-" * len(head))
        lines.append(f"{g:14s}" + "".join(f"{n[o]:9d}" for o in OUTCOMES)
                     + f"{len(rows):7d}{sum(not r.passed for r in rows):9d}")
    failing = [r for r in results if not r.passed]
    if failing:
        lines += ["", f"failing cases ({len(failing)}):"]
        for r in failing:
            lines.append(f"- {r.line()}  [allowed: {', '.join(r.expect)}]")
            lines.append(f"    reproduce: {r.command}")
            lines += [f"    | {ln[:220]}" for ln in r.printed[:4]]
        kinds = Counter(k for r in failing for k in reason_kinds(r))
        lines += ["", "failing checks: " + ", ".join(f"{k} {v}" for k, v in kinds.most_common())]
    return lines


def reason_kinds(r: CaseResult) -> list[str]:
    """The kind of each reason (its words before a colon, parenthesis or number), or the outcome."""
    if not r.reasons:
        return [r.outcome]
    return [re.split(r"[:(\d]", reason, maxsplit=1)[0].strip() for reason in r.reasons]


def cpu_ratio(folder: Path, repeats: int) -> str:
    """benchmarks/bench_town.py on the case's config in a process of its own: its summary line."""
    cmd = [sys.executable, str(ROOT / "benchmarks" / "bench_town.py"), "--config", str(folder / "case.toml"),
           "--repeats", str(repeats)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        tail = [ln for ln in done.stderr.splitlines() if ln.strip()][-1:] or [f"exit {done.returncode}"]
        return f"{folder.name}: the benchmark failed: {tail[0][:300]}"
    return "\n".join(ln for ln in done.stdout.splitlines() if ln.strip())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--group", action="append", help="only this group (repeatable)")
    parser.add_argument("--case", action="append", help="only this case (repeatable)")
    parser.add_argument("--jobs", type=int, default=1, choices=(1, 2), help="cases at a time (the machine has 2 cores)")
    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT_S, help="wall-clock limit per case (s)")
    parser.add_argument("--corpus", type=Path, default=DEFAULT_OUT, help="where the corpus is built")
    parser.add_argument("--work", type=Path, default=DEFAULT_WORK, help="where the cases run")
    parser.add_argument("--cpu-repeats", type=int, default=3, help="repetitions of the CPU-time comparison")
    parser.add_argument("--no-cpu", action="store_true", help="skip the CPU-time comparison")
    parser.add_argument("--json", type=Path, help="also write every case's result here")
    parser.add_argument("--reuse", action="store_true", help="run the corpus as built (no rebuild)")
    args = parser.parse_args()
    try:
        select(args.group, args.case)
    except ValueError as exc:
        parser.error(str(exc))
    if args.reuse:
        folders = [args.corpus / c.name for c in select(args.group, args.case)]
        missing = [f.name for f in folders if not (f / "case.json").is_file()]
        if missing:
            parser.error(f"--reuse: {args.corpus} lacks {', '.join(missing[:5])}; build it first")
    else:
        print(f"building the corpus into {args.corpus} ...", flush=True)
        folders = write_corpus(args.corpus, args.group, args.case)
    print(f"running {len(folders)} cases, {args.jobs} at a time (each `fleetpark run` in its own process):",
          flush=True)
    results = run_all(folders, args.jobs, args.timeout, args.work)
    print()
    for line in table(results):
        print(line)
    if args.json is not None:
        args.json.write_text(json.dumps([asdict(r) | {"passed": r.passed} for r in results], indent=2) + "\n")
    if not args.no_cpu:
        largest = args.corpus / LARGEST
        if not largest.is_dir():
            write_corpus(args.corpus, names=[LARGEST])
        print(f"\nCPU time, co-simulation against SUMO alone on {LARGEST} (bench_town.py's method, "
              f"{args.cpu_repeats} repetitions; a shared machine):", flush=True)
        print(cpu_ratio(largest, args.cpu_repeats))


if __name__ == "__main__":
    main()
