"""The maneuver library: values, building, the JSON file, loading with a geometry check.

File format (docs/maneuvers.md): one JSON object with the library's metadata and, per case,
the samples t_s, x, y, heading, v, steer, accel in the maneuver frame, the solver's report and the
check results. Sample k's steer and accel act from t_s[k] to t_s[k+1]; the last sample's steer is
the last one applied and its accel is 0 (the vehicle stands).
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
import re
import subprocess
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from ..config import ScenarioConfig
from ..geometry import Pose2D
from ..config.files import read_text
from ..layout import LaneId, ParkPose, RowSide, geometry_hash
from .cases import ALL_CASES, FrameGeometry, ManeuverCase
from .checks import CheckReport, run_checks

# CasADi and the optimization (problem, solve, warmstart) are imported by the functions that build
# or check a maneuver: a run only loads a library and places its maneuvers.

FORMAT = "fleetpark-maneuver-library"
FORMAT_VERSION = 1
_ARRAYS = ("t_s", "x", "y", "heading", "v", "steer", "accel")


class LibraryError(ValueError):
    """A missing, unreadable or mismatching library, or a build that failed; one-line message."""


@dataclass(frozen=True)
class ManeuverInfo:
    """How a maneuver was made: solver report, warm start, check results."""

    solver_status: str
    solver_success: bool
    iterations: int
    solve_time_s: float
    objective: float
    warm_start_time_s: float
    warm_start_expansions: int
    warm_start_gear_changes: int
    margin_tightening_m: float
    back_line_margin_m: float
    checks: CheckReport


@dataclass(frozen=True, eq=False)
class Maneuver:
    """One stored maneuver: samples in the maneuver frame (arrays (N,), SI units, t_s from 0).

    t_s (s), x, y (m), heading (rad, continuous), v (m/s), steer (rad), accel (m/s^2); the arrays are
    read-only. Compared by identity (arrays have no single truth value).
    """

    case: ManeuverCase
    t_s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    v: np.ndarray
    steer: np.ndarray
    accel: np.ndarray
    info: ManeuverInfo

    def __post_init__(self) -> None:
        for name in _ARRAYS:
            getattr(self, name).setflags(write=False)

    @property
    def n_samples(self) -> int:
        return len(self.t_s)

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1])

    @property
    def sample_time_s(self) -> float:
        return float(self.t_s[1] - self.t_s[0])

    @property
    def poses(self) -> np.ndarray:
        """(N, 3) rear-axle x, y, heading."""
        return np.stack([self.x, self.y, self.heading], axis=1)

    @property
    def states(self) -> np.ndarray:
        return np.stack([self.x, self.y, self.heading, self.v], axis=1)

    @property
    def controls(self) -> np.ndarray:
        """(N - 1, 2) steer, accel of each interval."""
        return np.stack([self.steer[:-1], self.accel[:-1]], axis=1)

    @property
    def path_length_m(self) -> float:
        return float(np.linalg.norm(np.diff(self.poses[:, :2], axis=0), axis=1).sum())

    @property
    def gear_changes(self) -> int:
        """Sign changes of the speed, ignoring samples slower than 1 mm/s."""
        s = np.sign(self.v[np.abs(self.v) > 1e-3])
        return int(np.count_nonzero(s[1:] != s[:-1]))


def library_geometry_hash(cfg: ScenarioConfig) -> str:
    """Hash of every setting a maneuver depends on (lot dimensions, vehicle, maneuver settings)."""
    return geometry_hash(_geometry_payload(cfg))


def _geometry_payload(cfg: ScenarioConfig) -> dict:
    man = cfg.maneuvers
    return {
        "lane_width_m": cfg.lot.lane_width_m, "spot_width_m": cfg.lot.spot_width_m,
        "spot_depth_m": cfg.lot.spot_depth_m, "vehicle": asdict(cfg.vehicle),
        "maneuvers": {k: getattr(man, k) for k in (
            "start_offset_m", "forward_inset_m", "safety_distance_m", "corridor_half_length_m",
            "min_samples", "max_samples", "warm_start_sample_s", "time_weight", "effort_weight")},
    }


def build_case(cfg: ScenarioConfig, case: ManeuverCase) -> Maneuver:
    """Solve one case from scratch (warm-start search, optimization, checks); raises LibraryError."""
    geo = FrameGeometry.from_config(cfg)
    return solve_case(cfg, geo, case, geo.start_pose(case), geo.end_pose_of_case(case), "maneuver")


def solve_case(cfg: ScenarioConfig, geo: FrameGeometry, case: ManeuverCase, start: Pose2D, goal: Pose2D,
               what: str) -> Maneuver:
    """The maneuver of `case` from start to goal (maneuver frame), solved and checked; `what` names
    it in the error (a parking or an exit maneuver). Raises LibraryError."""
    from .scene import optimization_scene
    from .solve import SearchFailed, solve_from

    try:
        sol = solve_from(cfg, geo, start, goal, case.row_sign, optimization_scene(geo, case.row_sign))
    except SearchFailed as exc:
        raise LibraryError(f"{what} {case.name}: the warm-start search failed ({exc})") from None
    ocp = sol.ocp
    n = len(ocp.controls)
    t = ocp.h * np.arange(n + 1)
    steer = np.concatenate([ocp.controls[:, 0], ocp.controls[-1:, 0]])
    accel = np.concatenate([ocp.controls[:, 1], [0.0]])
    s = ocp.states
    info = ManeuverInfo(ocp.status, ocp.success, ocp.iterations, ocp.solve_time_s, ocp.objective,
                        sol.warm_start_time_s, sol.warm.path.expansions, sol.warm.path.gear_changes,
                        sol.tightening_m, sol.boundary_m, sol.checks)
    return Maneuver(case, t, s[:, 0].copy(), s[:, 1].copy(), s[:, 2].copy(), s[:, 3].copy(), steer, accel, info)


def check_maneuver(cfg: ScenarioConfig, m: Maneuver) -> CheckReport:
    """Re-run every check on a maneuver's stored samples (nothing taken from its stored report)."""
    from .problem import Limits

    geo = FrameGeometry.from_config(cfg)
    return run_checks(m.states, m.controls, m.sample_time_s, geo.start_pose(m.case), geo.end_pose_of_case(m.case),
                      m.case.row_sign, geo, Limits.from_vehicle(cfg.vehicle), m.info.solver_success)


def _build_worker(args: tuple[ScenarioConfig, str]) -> Maneuver:
    cfg, name = args
    return build_case(cfg, ManeuverCase.from_name(name))


def build_all_cases(cfg: ScenarioConfig, worker: Callable[[tuple[ScenarioConfig, str]], Maneuver],
                    processes: int | None = None) -> list[Maneuver]:
    """`worker((cfg, case name))` for the 8 cases, in `processes` parallel processes
    (maneuvers.build_processes by default)."""
    n = processes if processes is not None else cfg.maneuvers.build_processes
    if n < 1:
        raise LibraryError(f"maneuvers.build_processes: must be at least 1, got {n}")
    jobs = [(cfg, c.name) for c in ALL_CASES]
    if n == 1:
        return [worker(j) for j in jobs]
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    # fork: the workers need no re-import and no __main__ guard in the caller's script
    with ProcessPoolExecutor(max_workers=n, mp_context=get_context("fork")) as pool:
        return list(pool.map(worker, jobs))


@dataclass(frozen=True)
class ManeuverLibrary:
    """All maneuvers of one lot geometry with their metadata."""

    maneuvers: dict[ManeuverCase, Maneuver]
    geometry_hash: str
    metadata: dict = field(default_factory=dict)

    @property
    def library_id(self) -> str:
        """Short id of the library's content (recorded in every run's summary.json)."""
        h = hashlib.sha256(self.geometry_hash.encode())
        for case in sorted(self.maneuvers):
            m = self.maneuvers[case]
            h.update(case.name.encode())
            for name in _ARRAYS:
                h.update(np.ascontiguousarray(getattr(m, name), dtype="<f8").tobytes())
        return h.hexdigest()[:12]

    def get(self, case: ManeuverCase) -> Maneuver:
        try:
            return self.maneuvers[case]
        except KeyError:
            raise LibraryError(f"the maneuver library has no case {case.name}") from None

    def __iter__(self):
        return iter(self.maneuvers[c] for c in sorted(self.maneuvers))

    # ------------------------------------------------------------------ building and files

    @classmethod
    def build(cls, cfg: ScenarioConfig, processes: int | None = None) -> "ManeuverLibrary":
        """Solve all 8 cases (in parallel processes); raises LibraryError if a search fails."""
        built = build_all_cases(cfg, _build_worker, processes)
        return cls({m.case: m for m in built}, library_geometry_hash(cfg), _metadata(cfg))

    def failed_cases(self) -> list[ManeuverCase]:
        return [m.case for m in self if not m.info.checks.passed]

    def to_json(self) -> dict:
        return {
            "format": FORMAT, "format_version": FORMAT_VERSION, "library_id": self.library_id,
            "geometry_hash": self.geometry_hash, **self.metadata,
            "maneuvers": [_maneuver_to_json(m) for m in self],
        }

    def save(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(json.dumps(self.to_json(), indent=1) + "\n")
        os.replace(tmp, path)

    @classmethod
    def read(cls, path: Path, command: str = "build", noun: str = "maneuver library") -> "ManeuverLibrary":
        """Read a library file without comparing it to a config; the errors name it as `noun` and the
        `fleetpark maneuvers` command that builds it."""
        rebuild = f"run `fleetpark maneuvers {command}` to create it"
        if not os.path.lexists(path):
            raise LibraryError(f"{noun} not found: {path}; {rebuild}")
        text = read_text(path, noun=noun)
        try:
            data = json.loads(text)
            if not isinstance(data, dict):
                raise LibraryError(f"{path}: holds {_excerpt(data)}, not a maneuver library; {rebuild}")
            if data.get("format") != FORMAT or data.get("format_version") != FORMAT_VERSION:
                raise LibraryError(f"{path}: not a maneuver library of format version {FORMAT_VERSION}; {rebuild}")
            mans = [_maneuver_from_json(d) for d in data["maneuvers"]]
            meta = {k: v for k, v in data.items()
                    if k not in ("format", "format_version", "library_id", "geometry_hash", "maneuvers")}
            lib = cls({m.case: m for m in mans}, str(data["geometry_hash"]), meta)
        except LibraryError:
            raise
        except (ValueError, KeyError, TypeError) as exc:
            raise LibraryError(f"{path}: unreadable maneuver library ({exc}); {rebuild}") from None
        if data.get("library_id") != lib.library_id:
            raise LibraryError(f"{path}: content does not match its library_id; {rebuild}")
        return lib

    @classmethod
    def load(cls, cfg: ScenarioConfig, build: bool = True) -> "ManeuverLibrary":
        """The library named by cfg.maneuvers.library, refused unless it was built for cfg's geometry.

        With library = "auto" it is the cache's library of this geometry, built and stored first if
        there is none yet (under a lock, so that concurrent runs build it once); build=False (a check,
        which writes nothing) refuses a missing one instead.
        """
        path = library_path(cfg)
        if cfg.maneuvers.library == AUTO and build:
            build_if_missing(path, lambda: cls.build(cfg), "the maneuver library", library_geometry_hash(cfg),
                             "maneuver")
        lib = cls.read(path)
        check_built(lib, path, library_geometry_hash(cfg), "build", "cases")
        return lib


AUTO = "auto"   # maneuvers.library: the cache's library of the config's geometry


def library_path(cfg: ScenarioConfig) -> Path:
    """The library file a config uses: maneuvers.library, or with "auto" the cache's file of its geometry."""
    if cfg.maneuvers.library == AUTO:
        return cfg.resolve_path(cfg.maneuvers.cache_dir) / f"{library_geometry_hash(cfg)}.json"
    return cfg.resolve_path(cfg.maneuvers.library)


def build_if_missing(path: Path, build: Callable[[], "ManeuverLibrary"], what: str, geometry: str,
                     kind: str) -> None:
    """Build a library of the cache ("auto") and store it at `path` unless it is there, under a lock so
    that concurrent runs build it once; a build that fails its checks is not written.

    what: the library as the message names it ("the maneuver library"); kind: the build's name in
    the error ("maneuver")."""
    if path.is_file():
        return
    with _build_lock(path):
        if not path.is_file():
            print(f"building {what} for geometry {geometry} into {path}", file=sys.stderr)
            built = build()
            failed = built.failed_cases()
            if failed:
                raise LibraryError(f"{kind} build failed its checks for "
                                   f"{', '.join(c.name for c in failed)}; library not written")
            built.save(path)


def check_built(lib: "ManeuverLibrary", path: Path, expected: str, command: str, cases: str) -> None:
    """Refuse a library read from `path` unless it was built for geometry `expected` and has every case.

    command: the `fleetpark maneuvers` command that rebuilds it; cases: how the error names them."""
    if lib.geometry_hash != expected:
        raise LibraryError(f"{path}: built for geometry {lib.geometry_hash}, the config has {expected}; "
                           f"run `fleetpark maneuvers {command}` to rebuild it")
    missing = [c.name for c in ALL_CASES if c not in lib.maneuvers]
    if missing:
        raise LibraryError(f"{path}: missing {cases} {', '.join(missing)}; run `fleetpark maneuvers {command}`")


@contextlib.contextmanager
def _build_lock(path: Path) -> Iterator[None]:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def ipopt_version() -> str:
    """The IPOPT version bundled with CasADi (from its banner, in a child process)."""
    code = ("import casadi as ca\n"
            "x = ca.SX.sym('x'); s = ca.nlpsol('s', 'ipopt', {'x': x, 'f': x * x}, "
            "{'ipopt.print_level': 5, 'ipopt.max_iter': 1})\n"
            "s(x0=1)\n")
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    m = re.search(r"Ipopt version ([0-9.]+)", out)
    return m.group(1) if m else "unknown"


def _metadata(cfg: ScenarioConfig) -> dict:
    import casadi as ca

    from .problem import SolverOptions
    from .warmstart import SearchSettings

    return {
        "geometry": _geometry_payload(cfg),
        "frame": "maneuver frame: origin at the target spot centre projected onto the aisle centre line, "
                 "x along the driving direction, y to its left (docs/maneuvers.md)",
        "solver": {"casadi": ca.__version__, "ipopt": ipopt_version(),
                   "options": asdict(SolverOptions()), "warm_start_search": asdict(SearchSettings())},
    }


def _finite(values: np.ndarray) -> list[float]:
    return [float(v) for v in values]


def _maneuver_to_json(m: Maneuver) -> dict:
    info = asdict(m.info)
    info["checks"] = m.info.checks.to_dict()
    return {"case": {"lane": m.case.lane.value, "row": m.case.row.value, "pose": m.case.pose.value},
            "name": m.case.name, "samples": m.n_samples, "duration_s": m.duration_s,
            "path_length_m": m.path_length_m, "gear_changes": m.gear_changes,
            **{k: _finite(getattr(m, k)) for k in _ARRAYS}, "info": info}


def _maneuver_from_json(d: dict) -> Maneuver:
    c = d["case"]
    case = ManeuverCase(LaneId(c["lane"]), RowSide(c["row"]), ParkPose(c["pose"]))
    arrays = {k: np.asarray(d[k], dtype=float) for k in _ARRAYS}
    n = len(arrays["t_s"])
    if n < 2 or any(len(a) != n for a in arrays.values()) or not all(np.isfinite(a).all() for a in arrays.values()):
        raise ValueError(f"case {case.name}: arrays of unequal length or not finite")
    info = dict(d["info"])
    info["checks"] = CheckReport.from_dict(info["checks"])
    return Maneuver(case, **arrays, info=ManeuverInfo(**info))


def _excerpt(value: object) -> str:
    """A short JSON form of a value, for messages."""
    text = json.dumps(value)
    return text if len(text) <= 40 else text[:37] + "..."
