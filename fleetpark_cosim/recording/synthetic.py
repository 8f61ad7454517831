"""A small synthetic run, for the recorder's tests, its benchmark and the README picture.

Not the model: vehicles follow their lane centre line at v_ref, keep a gap to the vehicle
ahead on their lane (and are marked yielding while they wait), and then follow a smooth
curve from the lane into a spot of the near section. It produces exactly the data a run
leaves (frames, plans, and the run folder's files), so the recorder can be exercised
without SUMO.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..config import ScenarioConfig, to_dict
from ..controller import RESOLUTIONS
from ..frames import Event, EventKind, Mode, Rule, StepFrame, VehicleFrame
from ..layout import LaneId, Lot
from .from_run import GridSpec, PlanCall

GAP_M = 7.0             # centre-to-centre gap kept to the vehicle ahead on the same lane
MANEUVER_SAMPLES = 40   # samples of the curve from the lane into the spot
START_S_M = -12.0       # vehicles appear this far before the entrance gate (mode outside)


@dataclass(frozen=True)
class SyntheticRun:
    grid: GridSpec
    spots: pd.DataFrame
    frames: list[StepFrame]
    plans: list[PlanCall]
    vehicles: pd.DataFrame
    seed: int


def grid_spec(lot: Lot, cell_m: float) -> GridSpec:
    b = lot.bounds
    return GridSpec(b.x_min, b.y_min, cell_m, int(math.ceil((b.x_max - b.x_min) / cell_m)),
                    int(math.ceil((b.y_max - b.y_min) / cell_m)))


def _cells(g: GridSpec, corners_xy: list[tuple[float, float, float]], half_len: float,
           half_w: float) -> np.ndarray:
    """Cells whose centre lies under any of the bodies (body-centre poses)."""
    xs = g.origin_x + (np.arange(g.nx) + 0.5) * g.cell_m
    ys = g.origin_y + (np.arange(g.ny) + 0.5) * g.cell_m
    cx, cy = np.meshgrid(xs, ys)
    out = np.zeros((g.ny, g.nx), dtype=bool)
    for x, y, h in corners_xy:
        dx, dy = cx - x, cy - y
        u = dx * math.cos(h) + dy * math.sin(h)
        w = -dx * math.sin(h) + dy * math.cos(h)
        out |= (np.abs(u) <= half_len) & (np.abs(w) <= half_w)
    return out


def _maneuver(x0: float, y0: float, xc: float, yc: float, h_end: float) -> np.ndarray:
    """A quadratic Bezier from a lane pose (heading +x) to the spot centre; (n, 3) poses."""
    u = np.linspace(0.0, 1.0, MANEUVER_SAMPLES)[:, None]
    p0, p1, p2 = np.array([x0, y0]), np.array([xc, y0]), np.array([xc, yc])
    p = (1 - u) ** 2 * p0 + 2 * (1 - u) * u * p1 + u ** 2 * p2
    d = 2 * (1 - u) * (p1 - p0) + 2 * u * (p2 - p1)
    h = np.arctan2(d[:, 1], d[:, 0])
    h[-1] = h_end
    return np.column_stack([p, h])


def synthetic_run(cfg: ScenarioConfig, lot: Lot, n_vehicles: int, n_steps: int, seed: int,
                  headway_s: float = 2.0) -> SyntheticRun:
    """`n_vehicles` arriving every `headway_s` on alternating lanes, parking in the near section."""
    rng = np.random.default_rng(seed)
    dt, v_ref = cfg.timing.dt_s, cfg.timing.v_ref_mps
    g = grid_spec(lot, cfg.grid.cell_m)
    half_len, half_w = cfg.vehicle.length_m / 2, cfg.vehicle.width_m / 2
    near = [s for s in lot.spots if s.section == lot.aisles[0].section]
    free_pool = {Y: sorted((s for s in near if s.Y == Y), key=lambda s: -s.x_center) for Y in (0, 1)}
    spots_df = pd.DataFrame([{"spot_id": s.spot_id, "section": s.section, "X": s.X, "Y": s.Y,
                              "x_center": s.x_center, "y_center": s.y_center, "width": s.width,
                              "depth": s.depth, "initially_occupied": False, "assigned_to": ""}
                             for s in lot.spots])
    # Vehicle i: lane alternates; its spot is the next free one down its row (far end first),
    # every other spot kept free so that neighbours stay apart. The rest start occupied at random.
    plan = []
    for i in range(n_vehicles):
        Y = i % 2
        pool = free_pool[Y]
        spot = pool[(2 * (i // 2)) % len(pool)]
        plan.append((f"v{i}", LaneId.LEFT if Y == 0 else LaneId.RIGHT, spot, float(i * headway_s)))
    assigned = {p[2].spot_id for p in plan}
    others = [s.spot_id for s in lot.spots if s.spot_id not in assigned]
    occupied = set(rng.choice(others, size=min(len(others), 40), replace=False).tolist())
    spots_df["initially_occupied"] = spots_df["spot_id"].isin(occupied)
    for vid, _, spot, _ in plan:
        spots_df.loc[spots_df["spot_id"] == spot.spot_id, "assigned_to"] = vid

    state = {vid: {"s": START_S_M, "k": -1, "mode": Mode.OUTSIDE, "yield": False} for vid, *_ in plan}
    man = {}
    for vid, lane, spot, _ in plan:
        s_start = spot.x_center - cfg.maneuvers.start_offset_m - lot.config.x_start_m
        x0, y0, _ = lot.lane(lane).pose_at(s_start)
        h_end = math.pi / 2 if spot.y_center > y0[0] else -math.pi / 2
        man[vid] = (s_start, _maneuver(float(x0[0]), float(y0[0]), spot.x_center, spot.y_center, h_end))
    frames: list[StepFrame] = []
    plans: list[PlanCall] = []
    times: dict[str, dict[str, float]] = {vid: {} for vid, *_ in plan}
    for step in range(n_steps):
        t = round(step * dt, 9)
        events: list[Event] = []
        vehicles: list[VehicleFrame] = []
        bodies, reach, reserved = [], [], []
        ahead: dict[LaneId, tuple[str, float] | None] = {LaneId.LEFT: None, LaneId.RIGHT: None}
        for vid, lane, spot, t0 in plan:
            st = state[vid]
            if t + 1e-9 < t0:
                continue
            if "arrival_s" not in times[vid]:
                times[vid]["arrival_s"] = t
                events.append(Event(t, vid, EventKind.ARRIVED))
            s_start, traj = man[vid]
            if st["mode"] in (Mode.OUTSIDE, Mode.QUEUING):
                lead = ahead[lane]
                blocked = lead is not None and lead[1] - st["s"] < GAP_M
                if blocked != st["yield"] and st["mode"] is Mode.QUEUING:
                    events.append(Event(t, vid, EventKind.YIELD, other_vehicle_id=lead[0], rule=Rule.QUEUE_BODY.value)
                                  if blocked else Event(t, vid, EventKind.GO))
                st["yield"] = blocked and st["mode"] is Mode.QUEUING
                if not blocked:
                    st["s"] = min(st["s"] + v_ref * dt, s_start)
                if st["mode"] is Mode.OUTSIDE and st["s"] >= 0.0:
                    st["mode"] = Mode.QUEUING
                    times[vid]["enter_lot_s"] = t
                    events.append(Event(t, vid, EventKind.ASSIGNED,
                                        f"spot={spot.spot_id} lane={lot.lane_name(lane)} pose=forward"))
                    s_path = np.arange(st["s"], s_start, v_ref * dt)
                    lx, ly, _ = lot.lane(lane).pose_at(s_path)
                    plans.append(PlanCall(t, vid, np.vstack([np.column_stack([lx, ly]), traj[:, :2]])))
                if st["mode"] is Mode.QUEUING and st["s"] >= s_start - 1e-9 and not st["yield"]:
                    st["mode"], st["k"] = Mode.MANEUVERING, 0
                    times[vid]["maneuver_start_s"] = t
                    events.append(Event(t, vid, EventKind.MANEUVER_START))
            elif st["mode"] is Mode.MANEUVERING:
                st["k"] += 1
                if st["k"] >= len(traj) - 1:
                    st["mode"] = Mode.PARKED
                    times[vid]["parked_s"] = t
                    events.append(Event(t, vid, EventKind.PARKED, f"spot={spot.spot_id}"))
            elif st["mode"] is Mode.PARKED:
                continue  # its last row was the parked pose
            if st["mode"] is Mode.MANEUVERING or st["mode"] is Mode.PARKED:
                x, y, h = traj[st["k"]]
                reserved.extend(traj[st["k"]::4])
            else:
                lx, ly, lh = lot.lane(lane).pose_at(st["s"])
                x, y, h = float(lx[0]), float(ly[0]), float(lh[0])
                fx, fy, fh = lot.lane(lane).pose_at(min(st["s"] + v_ref * dt * cfg.grid.preview_steps, s_start))
                reach.append((float(fx[0]), float(fy[0]), float(fh[0])))
            ahead[lane] = (vid, st["s"]) if st["mode"] is not Mode.PARKED else ahead[lane]
            bodies.append((x, y, h))
            vehicles.append(VehicleFrame(vid, float(x), float(y), float(h), st["mode"], st["yield"]))
        n_out = sum(1 for v in vehicles if v.mode is Mode.OUTSIDE)
        n_park = sum(1 for tt in times.values() if "parked_s" in tt)
        n_in = sum(1 for tt in times.values() if "enter_lot_s" in tt) - n_park
        frames.append(StepFrame(t, vehicles, _cells(g, bodies, half_len, half_w),
                                _cells(g, reach, half_len, half_w), _cells(g, reserved, half_len, half_w),
                                events, outside_queue=n_out, in_lot=n_in, parked=n_park))
    vrows = []
    for vid, lane, spot, _ in plan:
        tt = times[vid]
        wait = (tt["enter_lot_s"] - tt["arrival_s"]) if "enter_lot_s" in tt else None
        vrows.append({"vehicle_id": vid, "arrival_s": tt.get("arrival_s"), "enter_lot_s": tt.get("enter_lot_s"),
                      "maneuver_start_s": tt.get("maneuver_start_s"), "parked_s": tt.get("parked_s"),
                      "lane": lot.lane_name(lane), "section": spot.section, "X": spot.X, "Y": spot.Y,
                      "spot_id": spot.spot_id, "pose": "forward", "wait_s": wait})
    return SyntheticRun(g, spots_df, frames, plans, pd.DataFrame(vrows), seed)


def write_run_folder(run: SyntheticRun, cfg: ScenarioConfig, out_dir: Path) -> Path:
    """Write the run folder files (SPEC 'The data a run leaves') of a synthetic run."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    traj = pd.DataFrame([{"t_s": f.t_s, "vehicle_id": v.vehicle_id, "x": v.x, "y": v.y, "heading": v.heading,
                          "mode": v.mode.value, "yielding": v.yielding} for f in run.frames for v in f.vehicles])
    traj.to_parquet(out_dir / "trajectories.parquet", index=False)
    ev = pd.DataFrame([{"t_s": e.t_s, "vehicle_id": e.vehicle_id, "kind": e.kind.value, "detail": e.detail,
                        "other_vehicle_id": e.other_vehicle_id, "rule": e.rule}
                       for f in run.frames for e in f.events],
                      columns=["t_s", "vehicle_id", "kind", "detail", "other_vehicle_id", "rule"])
    ev.to_csv(out_dir / "events.csv", index=False)
    run.spots.to_csv(out_dir / "spots.csv", index=False)
    run.vehicles.to_csv(out_dir / "vehicles.csv", index=False)
    g = run.grid
    pack = {name: np.stack([np.packbits(getattr(f, name).reshape(-1)) for f in run.frames])
            for name in ("bodies", "reach", "reserved")}
    np.savez_compressed(out_dir / "occupancy.npz", t_s=np.array([f.t_s for f in run.frames]),
                        origin_x=g.origin_x, origin_y=g.origin_y, cell_m=g.cell_m, nx=g.nx, ny=g.ny, **pack)
    parked = run.vehicles["parked_s"].notna()
    summary = {
        "settings": {"policy": "synthetic", "dp": cfg.policy.dp, "lanes": 2, "mean_headway_s": None,
                     "seed": run.seed, "n_vehicles": len(run.vehicles), "playback": cfg.timing.playback,
                     "layout_id": "", "maneuver_library_id": "synthetic", "config": to_dict(cfg)},
        "results": {"mtt_s": float((run.vehicles["parked_s"] - run.vehicles["arrival_s"])[parked].mean()),
                    "mql": None, "n_vehicles": len(run.vehicles), "n_parked": int(parked.sum()),
                    "deadlocks": 0, "deadlocks_unresolved": 0,
                    **{f"deadlocks_{how}": 0 for how in RESOLUTIONS},
                    "sim_time_s": run.frames[-1].t_s if run.frames else 0.0, "wall_time_s": 0.0,
                    "status": "completed" if parked.all() else "timeout", "stuck_vehicles": []},
    }
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2, default=str))
    return out_dir
