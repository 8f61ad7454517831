"""Runs one corpus case (make_corpus.py) as a user would and says what happened.

    python sumo_net/corpus/check.py CASE_DIR [--work DIR] [--timeout S]

The case's folder is copied into a work folder and `fleetpark run --config case.toml --out run`
runs there in a subprocess of its own (so a SUMO crash is an outcome, not the end of the checker),
under a wall-clock limit. The outcome is one of

- ok:      exit 0, status completed, every fleet vehicle parked, no two bodies overlap, no vehicle
           jumps, no background vehicle or person routed through the lot, the background counted right;
- refused: exit 2, one line on stderr (`fleetpark: error: ...`), nothing written into --out;
- crash:   killed by a signal, a traceback, or another exit code;
- hang:    still running at the time limit (its process group is killed);
- wrong:   exit 0 (or 2) but a check failed; the reasons say which.

The checks read only the run folder, SUMO's route output of the run (the case's .sumocfg asks for
vehroutes.xml) and the case's own files; the overlap check is tests/bodies.py's.
"""

from __future__ import annotations

import argparse
import gzip
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
from bodies import overlaps_in_run  # noqa: E402

OUTCOMES = ("ok", "refused", "crash", "hang", "wrong")
DEFAULT_WORK = ROOT / "build" / "corpus_runs"
DEFAULT_TIMEOUT_S = 300.0
JUMP_EPS_M = 1e-3            # on top of max speed x dt: rounding of the poses
LANE_CHANGE_M = 2.0          # a sideways move this long in one step is a change of lane (3 m lanes)
PAPER_STEP_S = 0.1           # SPEC "Playback": the authors played one stored sample per 0.1 s step
BODY_CENTRE_M = 1.35         # SPEC "Vehicle": the body centre is this far ahead of the rear axle
LOT_EDGES = ("lot_access", "approach", "exit", "lot_egress")   # and every lot_<...>: docs/scenarios.md


@dataclass
class CaseResult:
    name: str
    group: str
    outcome: str
    reasons: list[str] = field(default_factory=list)
    expect: list[str] = field(default_factory=lambda: ["ok"])
    command: str = ""              # how to reproduce it by hand
    printed: list[str] = field(default_factory=list)   # the first lines it printed (stderr, then stdout)
    wall_s: float = 0.0
    info: str = ""                 # what the run said (its summary), for the table

    @property
    def passed(self) -> bool:
        """The outcome is one the case allows (and a refusal says what the case expects)."""
        return self.outcome in self.expect and not (self.outcome == "refused" and self.reasons)

    def line(self) -> str:
        why = "; ".join(self.reasons) if self.reasons else self.info
        return f"{self.name}: {self.outcome}" + (f" ({why})" if why else "")


# ---------------------------------------------------------------------------------------------- running
def fleetpark_command(config: Path, out: Path) -> list[str]:
    """`fleetpark run` as a user types it, through this interpreter (the same installed package)."""
    return [sys.executable, "-m", "fleetpark_cosim.cli", "run", "--config", str(config), "--out", str(out)]


def reproduce_command(case_dir: Path) -> str:
    try:
        shown = case_dir.resolve().relative_to(Path.cwd())
    except ValueError:
        shown = case_dir.resolve()
    return f"fleetpark run --config {shown}/case.toml --out /tmp/{case_dir.name}-run"


def run_case(case_dir: Path, work: Path = DEFAULT_WORK, timeout_s: float = DEFAULT_TIMEOUT_S) -> CaseResult:
    """Run one case in a fresh copy under `work` and classify what happened."""
    case_dir = Path(case_dir)
    meta = json.loads((case_dir / "case.json").read_text())
    copy = Path(work) / case_dir.name
    if copy.exists():
        shutil.rmtree(copy)
    shutil.copytree(case_dir, copy)
    out = copy / "run"
    result = CaseResult(meta["name"], meta["group"], "", expect=list(meta["expect"]),
                        command=reproduce_command(case_dir))
    start = time.perf_counter()
    # faulthandler: a crash inside SUMO still says which Python line called it
    proc = subprocess.Popen(fleetpark_command(copy / "case.toml", out), cwd=copy, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            env={**os.environ, "PYTHONFAULTHANDLER": "1"})
    try:
        stdout, stderr = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)   # its own process group: the run and its SUMO reference run
        stdout, stderr = proc.communicate()
        result.wall_s = time.perf_counter() - start
        result.outcome, result.reasons = "hang", [f"still running after {timeout_s:g} s"]
        result.printed = _head(stderr, stdout)
        return result
    result.wall_s = time.perf_counter() - start
    result.printed = _head(stderr, stdout)
    classify(result, proc.returncode, stdout, stderr, copy, out, meta)
    return result


def _head(stderr: str, stdout: str, n: int = 6) -> list[str]:
    lines = [ln for ln in stderr.splitlines() if ln.strip()][:n]
    return lines + [ln for ln in stdout.splitlines() if ln.strip()][:2]


def merged_network_loads(case: Path) -> str:
    """'; sumo -n merged.net.xml alone: ...' for the merged network the run built (if any): whether
    SUMO itself fails on it, without the run's demand and additionals."""
    import sumo

    nets = sorted(case.glob("merged/*/merged.net.xml"))
    if not nets:
        return ""
    cmd = [str(Path(sumo.SUMO_HOME) / "bin" / "sumo"), "-n", str(nets[0]), "--end", "1", "--no-step-log", "true"]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return "; sumo -n merged.net.xml alone: still loading after 120 s"
    if done.returncode < 0:
        return f"; sumo -n merged.net.xml alone: killed by {signal.Signals(-done.returncode).name} too"
    return f"; sumo -n merged.net.xml alone: exit {done.returncode}"


def _crash_site(stderr: str) -> str:
    """The innermost frame of the package ('sumo/adapter.py:278 open_sumo') in faulthandler's dump
    (innermost first) or a traceback (innermost last)."""
    frames = [(m.group(1).replace("\\", "/"), m.group(2), m.group(3))
              for m in re.finditer(r'File "([^"]+)", line (\d+),? in (\S+)', stderr)]
    if "Traceback (most recent call last)" in stderr:
        frames.reverse()
    for path, line, func in frames:
        if "/fleetpark_cosim/" in path:
            return f"{path.split('/fleetpark_cosim/', 1)[1]}:{line} {func}"
    return ""


def classify(result: CaseResult, code: int, stdout: str, stderr: str, case: Path, out: Path, meta: dict) -> None:
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    if code < 0 or code in (134, 139):
        sig = -code if code < 0 else code - 128
        where = _crash_site(stderr)
        result.outcome, result.reasons = "crash", [f"killed by {signal.Signals(sig).name}" + (f" in {where}" if where else "")
                                                   + merged_network_loads(case)]
        return
    if "Traceback (most recent call last)" in stderr:
        last = next((ln for ln in reversed(lines) if not ln.startswith(" ")), lines[-1])
        where = _crash_site(stderr)
        result.outcome, result.reasons = "crash", [f"traceback{' in ' + where if where else ''}: {last.strip()[:300]}"]
        return
    if code == 2:
        written = out.exists() and any(out.iterdir())
        if len(lines) == 1 and lines[0].startswith("fleetpark: error: ") and not written:
            result.outcome = "refused"
            result.info = lines[0][len("fleetpark: error: "):][:300]
            if meta.get("refusal") and not re.search(meta["refusal"], lines[0]):
                result.reasons = [f"refusal does not say what the case expects ({meta['refusal']!r}): {result.info}"]
            return
        result.outcome = "wrong"
        what = f"exit 2 with {len(lines)} lines on stderr" + (" and files in --out" if written else "")
        if len(lines) > 1:
            what += f" (first: {lines[0][:160]})"
        result.reasons = [what + (f"; last: {lines[-1][:200]}" if lines else "")]
        return
    if code != 0:
        result.outcome, result.reasons = "crash", [f"exit code {code}" + (f": {lines[-1][:200]}" if lines else "")]
        return
    try:
        result.reasons = check_run(out)
    except Exception as exc:  # a run folder the checks cannot read is a finding, not the end of the corpus run
        result.reasons = [f"checker error: {type(exc).__name__}: {exc}"[:300]]
    result.outcome = "wrong" if result.reasons else "ok"
    try:
        result.info = run_info(out)
    except (OSError, KeyError, ValueError):
        pass


# ---------------------------------------------------------------------------------------------- the checks
def check_run(out: Path) -> list[str]:
    """Every failed check of a finished run (its folder `out`), one short reason each (empty: ok).
    The user's files are found from the config the run recorded (summary.json)."""
    summary_path = out / "summary.json"
    if not summary_path.is_file():
        return ["exit 0 but no summary.json in --out"]
    summary = json.loads(summary_path.read_text())
    cfg = summary["settings"]["config"]
    r = summary["results"]
    reasons = []
    if r.get("status") != "completed":
        reasons.append(f"status {r.get('status')}")
    if r.get("n_parked") != r.get("n_vehicles"):
        reasons.append(f"parked {r.get('n_parked')}/{r.get('n_vehicles')}")
    if r.get("n_vehicles") != cfg["arrivals"]["vehicles"]:
        reasons.append(f"count: {r.get('n_vehicles')} fleet vehicles, arrivals.vehicles is {cfg['arrivals']['vehicles']}")
    if (out / "trajectories.parquet").is_file() and (out / "spots.csv").is_file():
        pairs, _ = overlaps_in_run(out)
        if pairs:
            reasons.append(f"overlap: {len(pairs)} (first: {pairs[0]})")
        jumps = find_jumps(pd.read_parquet(out / "trajectories.parquet"), max_speed_mps(cfg))
        for kind in ("lane-change jump", "jump"):
            these = [j for k, j in jumps if k == kind]
            if these:
                reasons.append(f"{kind}: {len(these)} (worst: {these[0]})")
    else:
        reasons.append("no trajectories.parquet or spots.csv in --out")
    fleet = fleet_ids(out)
    sumocfg = config_path(cfg, cfg["scenario"]["sumocfg"]) if cfg["scenario"].get("sumocfg") else None
    if sumocfg is not None:
        reasons += through_the_lot(sumocfg, fleet)
        reasons += background_counts(sumocfg, r.get("scenario", {}).get("background", {}))
        reasons += departures_in_time(sumocfg, out)
    return reasons


def departures_in_time(sumocfg: Path, out: Path) -> list[str]:
    """Fleet vehicles depart (trips.csv depart_s) no earlier than the .sumocfg's begin: SUMO inserts
    nothing before it, so a trip measured from an earlier time is measured wrong."""
    begin = float(sumocfg_values(sumocfg).get("begin", 0.0))
    if not (out / "trips.csv").is_file():
        return []
    trips = pd.read_csv(out / "trips.csv").dropna(subset=["depart_s"])
    early = trips[trips.depart_s < begin - 1e-9]
    if early.empty:
        return []
    first = early.iloc[0]
    return [f"time: {len(early)} fleet vehicles depart before the .sumocfg's begin {begin:g} s (first: "
            f"{first.vehicle_id} at {first.depart_s:g} s, its trip_s {first.trip_s:g} s)"]


def run_info(out: Path) -> str:
    r = json.loads((out / "summary.json").read_text())["results"]
    bg = r.get("scenario", {}).get("background", {})
    return (f"parked {r['n_parked']}/{r['n_vehicles']}, status {r['status']}, sim {r['sim_time_s']:g} s, "
            f"background {bg.get('arrived')}/{bg.get('loaded')}, teleports {r.get('sumo_teleports')}, "
            f"collisions {r.get('sumo_collisions')}")


def fleet_ids(out: Path) -> set[str]:
    ids: set[str] = set()
    for name in ("trips.csv", "vehicles.csv"):
        if (out / name).is_file():
            ids |= set(pd.read_csv(out / name).vehicle_id.astype(str))
    return ids


def config_path(cfg: dict, value: str) -> Path:
    """A path of a recorded config made absolute as the package makes it: relative to the config's
    folder, or, starting with "@project/" (the defaults), to the project's folder."""
    if value.startswith("@project/"):
        return ROOT / value[len("@project/"):]
    return Path(cfg["base_dir"]) / value


def max_speed_mps(cfg: dict) -> float:
    """The fastest a fleet vehicle may move in the lot's frame: SUMO drives it in from the access road
    (scenario.access_speed_mps), it queues at v_ref, and a maneuver plays back at the speed of its
    stored samples (per_step: one sample per the paper's 0.1 s step; physical: its own time grid)."""
    library = config_path(cfg, cfg["maneuvers"]["library"])
    maneuver = 0.0
    for m in json.loads(library.read_text())["maneuvers"]:
        x, y, h, t = (np.asarray(m[k], dtype=float) for k in ("x", "y", "heading", "t_s"))
        step = np.hypot(np.diff(x + BODY_CENTRE_M * np.cos(h)), np.diff(y + BODY_CENTRE_M * np.sin(h)))
        per = PAPER_STEP_S if cfg["timing"]["playback"] == "per_step" else np.maximum(np.diff(t), 1e-9)
        maneuver = max(maneuver, float(np.max(step / per)))
    return max(cfg["timing"]["v_ref_mps"], cfg["scenario"]["access_speed_mps"], maneuver)


def find_jumps(traj: pd.DataFrame, v_max: float) -> list[tuple[str, str]]:
    """Consecutive rows of one vehicle farther apart than v_max times their time apart (plus
    JUMP_EPS_M), the largest first, as (kind, description): a "lane-change jump" is one SUMO drives
    (outside -> outside) that is mostly sideways (more than LANE_CHANGE_M across its heading), as
    SUMO's own lane changes are (instantaneous); any other is a "jump"."""
    if traj.empty:
        return []
    t = traj.sort_values(["vehicle_id", "t_s"], kind="stable")
    same = t.vehicle_id.to_numpy()[1:] == t.vehicle_id.to_numpy()[:-1]
    x, y, h, ts = (t[k].to_numpy(dtype=float) for k in ("x", "y", "heading", "t_s"))
    mode = t["mode"].to_numpy()
    dx, dy, dt = np.diff(x), np.diff(y), np.diff(ts)
    d = np.hypot(dx, dy)
    sideways = np.abs(-np.sin(h[:-1]) * dx + np.cos(h[:-1]) * dy)
    limit = v_max * dt + JUMP_EPS_M
    bad = np.flatnonzero(same & (d > limit))
    bad = bad[np.argsort(-(d[bad] - limit[bad]), kind="stable")]
    ids = t.vehicle_id.to_numpy()
    out = []
    for i in bad:
        driven = mode[i] == mode[i + 1] == "outside"
        kind = "lane-change jump" if driven and sideways[i] > LANE_CHANGE_M else "jump"
        out.append((kind, f"{ids[i + 1]} moved {d[i]:.2f} m ({sideways[i]:.2f} m sideways) in {dt[i]:.3g} s at "
                          f"t={ts[i + 1]:g} ({mode[i]} -> {mode[i + 1]}, limit {limit[i]:.2f} m)"))
    return out


def _open(path: Path):
    return gzip.open(path) if path.name.endswith(".gz") else open(path, "rb")


def sumocfg_values(sumocfg: Path) -> dict[str, str]:
    return {el.tag: el.attrib["value"] for el in ET.parse(sumocfg).getroot().iter() if "value" in el.attrib}


def lot_edge(edge: str) -> bool:
    return edge in LOT_EDGES or edge.startswith("lot_")


def through_the_lot(sumocfg: Path, fleet: set[str]) -> list[str]:
    """Background vehicles and persons whose route (as SUMO drove it, vehroutes.xml) uses a lot edge."""
    values = sumocfg_values(sumocfg)
    if "vehroute-output" not in values:
        return []
    path = sumocfg.parent / values["vehroute-output"]
    if not path.is_file():
        return ["no vehroutes.xml: SUMO wrote no route output"]
    root = ET.parse(path).getroot()
    seen_fleet = False
    bad: list[str] = []
    for el in root:
        vid = el.attrib.get("id", "")
        if vid in fleet:
            seen_fleet = True
            continue
        if el.tag == "vehicle":
            routes = el.findall("route") or el.findall("routeDistribution/route")
            edges = routes[-1].attrib.get("edges", "").split() if routes else []
        elif el.tag == "person":
            edges = [e for stage in el for e in stage.attrib.get("edges", "").split()]
        else:
            continue
        hits = [e for e in edges if lot_edge(e)]
        if hits:
            bad.append(f"{el.tag} {vid} via {' '.join(dict.fromkeys(hits))}")
    if not bad:
        return []
    which = "" if seen_fleet else " (run without the fleet)"
    return [f"through the lot{which}: {len(bad)} background (first: {bad[0]})"]


def demand_count(sumocfg: Path) -> int | None:
    """Background vehicles SUMO loads from the case's route and additional files between the .sumocfg's
    begin and end (persons are not vehicles); None where that is not fixed (flows by probability)."""
    values = sumocfg_values(sumocfg)
    begin = float(values.get("begin", 0.0))
    end = float(values.get("end", math.inf))
    files = [n for key in ("route-files", "additional-files") for n in values.get(key, "").split(",") if n.strip()]
    n = 0
    for name in files:
        with _open(sumocfg.parent / name.strip()) as f:
            root = ET.parse(f).getroot()
        for el in root:
            a = el.attrib
            if el.tag in ("vehicle", "trip"):
                try:
                    depart = float(a.get("depart", "0"))
                except ValueError:
                    return None
                n += begin <= depart < end
            elif el.tag == "flow":
                lo, own_end = float(a.get("begin", 0.0)), float(a.get("end", math.inf))
                if "number" in a:  # spread over the flow's own interval: exact if the window holds all of it
                    if lo < begin or own_end > end:
                        return None
                    n += int(a["number"])
                    continue
                hi = min(own_end, end)
                period = float(a["period"]) if "period" in a else (
                    3600.0 / float(a["vehsPerHour"]) if "vehsPerHour" in a else None)
                if period is None or hi == math.inf:
                    return None
                first = max(0, math.ceil((begin - lo) / period - 1e-9))
                n += max(0, math.ceil((hi - lo) / period - 1e-9) - first)
    return n


def background_counts(sumocfg: Path, bg: dict) -> list[str]:
    """The summary's background counts against the demand: loaded as the demand has, and all arrived
    (where the .sumocfg has no end that cuts the demand short)."""
    expected = demand_count(sumocfg)
    reasons = []
    if expected is not None and bg.get("loaded") != expected:
        reasons.append(f"count: background loaded {bg.get('loaded')}, the demand has {expected}")
    total = expected if expected is not None else bg.get("loaded")
    if "end" not in sumocfg_values(sumocfg) and bg.get("arrived") != total:
        alone = sumo_alone_arrivals(sumocfg)
        reasons.append(f"background: {bg.get('arrived')} of {total} arrived "
                       f"(SUMO alone on the case without the lot: {alone})")
    return reasons


def sumo_alone_arrivals(sumocfg: Path, timeout_s: float = 300.0) -> str:
    """'A of B arrived, T teleports' of SUMO alone on the user's scenario (no lot, no fleet): whether a
    background that does not arrive is the lot's doing."""
    import sumo

    tripinfo = sumocfg.with_name("sumo_alone.tripinfo.xml")
    cmd = [str(Path(sumo.SUMO_HOME) / "bin" / "sumo"), "-c", str(sumocfg), "--tripinfo-output", str(tripinfo),
           "--vehroute-output", str(sumocfg.with_name("sumo_alone.vehroutes.xml")), "--no-step-log", "true",
           "--no-warnings", "true", "--duration-log.statistics", "true"]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s, cwd=sumocfg.parent)
    except subprocess.TimeoutExpired:
        return f"still running after {timeout_s:g} s"
    if done.returncode != 0 or not tripinfo.is_file():
        return f"exit {done.returncode}"
    arrived = sum(1 for _ in ET.parse(tripinfo).getroot().iter("tripinfo"))
    teleports = re.search(r"Teleports: (\d+)", done.stdout)
    inserted = re.search(r"Inserted: (\d+)", done.stdout)
    return (f"{arrived} of {inserted.group(1) if inserted else '?'} arrived, "
            f"{teleports.group(1) if teleports else 0} teleports")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", type=Path, help="a case folder of the corpus")
    parser.add_argument("--work", type=Path, default=DEFAULT_WORK)
    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT_S, help="wall-clock limit (s)")
    args = parser.parse_args()
    result = run_case(args.case, args.work, args.timeout)
    print(result.line())
    print(f"  {'passes' if result.passed else 'FAILS'} (allowed: {', '.join(result.expect)}); "
          f"{result.wall_s:.1f} s; reproduce: {result.command}")
    for ln in result.printed:
        print(f"  | {ln}")
    sys.exit(0 if result.passed else 1)


if __name__ == "__main__":
    main()
