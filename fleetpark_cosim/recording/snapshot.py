"""A PNG of the lot view at one moment of a run, drawn with matplotlib from the run folder.

The same scene as the recording's lot view: spots (free / initially occupied / assigned by
then), parked cars, lanes, walls, gates, the occupancy grid, vehicles coloured by mode with
their heading, and each moving vehicle's remaining path.

    python -m fleetpark_cosim.recording.snapshot RUN_DIR OUT.png [--t SECONDS]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

from ..frames import Mode  # noqa: E402
from ..geometry import body_corners  # noqa: E402
from . import scene, style  # noqa: E402
from .from_run import TIME_TOL_S, RunFolder, load_run_folder  # noqa: E402
from .target import RecordingError  # noqa: E402


def busiest_time(run: RunFolder) -> float:
    """The first time with the most vehicles in the lot (queuing or maneuvering)."""
    active = run.trajectories[run.trajectories["mode"].isin([Mode.QUEUING.value, Mode.MANEUVERING.value,
                                                             Mode.EXITING.value, Mode.LEAVING.value])]
    if active.empty:
        raise RecordingError(f"{run.path}: no vehicle was ever in the lot")
    counts = active.groupby("t_s").size()
    return float(counts.idxmax())


def _rgb(c: tuple[int, ...]) -> tuple[float, ...]:
    return tuple(v / 255 for v in c)


def draw_snapshot(run_dir: Path, t_s: float | None, out_png: Path) -> Path:
    """Draw the lot at time t_s (None: the busiest moment) into out_png; returns its path."""
    run = load_run_folder(Path(run_dir))
    t = busiest_time(run) if t_s is None else float(t_s)
    traj = run.trajectories
    if not traj["t_s"].min() - TIME_TOL_S <= t <= traj["t_s"].max() + TIME_TOL_S:
        raise RecordingError(f"snapshot time {t} s is outside the run [{traj['t_s'].min()}, {traj['t_s'].max()}] s")
    lot, spots = run.lot, run.spots
    fig, ax = plt.subplots(figsize=(12, 5.4), dpi=110)
    ax.set_facecolor((0.1, 0.1, 0.12))
    # Occupancy grid at t.
    g = run.grid
    if len(run.occupancy_t):
        k = int(np.clip(np.searchsorted(run.occupancy_t, t - TIME_TOL_S), 0, len(run.occupancy_t) - 1))
        code = np.zeros((g.ny, g.nx), dtype=np.uint8)
        for bit, name in ((1, "bodies"), (2, "reach"), (4, "reserved")):
            code |= bit * np.unpackbits(run.layers[name][k], count=g.nx * g.ny).reshape(g.ny, g.nx)
        rgba = np.array([style.GRID_RGBA[i] for i in range(8)], dtype=float) / 255
        rgba[1:, 3] = style.GRID_OPACITY
        ax.imshow(rgba[code], origin="lower", interpolation="nearest", zorder=0,
                  extent=(g.origin_x, g.origin_x + g.nx * g.cell_m, g.origin_y, g.origin_y + g.ny * g.cell_m))
    # Spots: assigned if their vehicle arrived in the lot by t.
    states = scene.spot_states(spots)
    entered = run.vehicles.set_index("vehicle_id")["enter_lot_s"]
    for i, vid in enumerate(spots.get("assigned_to", [""] * len(spots)).fillna("")):
        if vid and vid in entered.index and entered[vid] <= t + TIME_TOL_S:
            states[i] = style.SpotState.ASSIGNED
    rects = [np.array(scene.spot_corners(r)) for r in spots.itertuples()]
    ax.add_collection(PolyCollection(rects, facecolors="none", linewidths=0.8,
                                     edgecolors=[_rgb(style.SPOT_RGB[s]) for s in states], zorder=1))
    occ = spots[[s is style.SpotState.INITIALLY_OCCUPIED for s in scene.spot_states(spots)]]
    if "parked_at_start" in run.vehicles.columns:  # vehicles parked at the start that may leave: drawn by their rows
        start = run.vehicles[run.vehicles["parked_at_start"].astype(bool)]
        occ = occ[~occ["spot_id"].isin(start["spot_id"].astype(int))]
    shape = scene.center_shape(run.cfg.vehicle)
    cars = body_corners(occ["x_center"].to_numpy(float), occ["y_center"].to_numpy(float),
                        np.full(len(occ), np.pi / 2), shape)
    ax.add_collection(PolyCollection(list(cars), facecolors=_rgb(style.PARKED_CAR_RGB), alpha=0.6, zorder=1))
    for path in lot.lanes:
        x, y, _ = path.pose_at(np.linspace(0, path.length, 400))
        ax.plot(x, y, color=_rgb(style.LANE_RGB), lw=1, ls="--", zorder=1)
    ax.add_collection(LineCollection([np.array(w) for w in lot.walls], colors=_rgb(style.WALL_RGB), lw=2.5))
    for gate, color, name in ((lot.entrance, style.ENTRANCE_RGB, "entrance"), (lot.outlet, style.OUTLET_RGB, "outlet")):
        (x0, y0), (x1, y1) = gate
        ax.plot([x0, x1], [y0, y1], color=_rgb(color), lw=4, zorder=2)
        ax.text(x0 - 0.8, (y0 + y1) / 2, name, color=_rgb(color), ha="right", va="center", fontsize=8)
    # Vehicles at t: the latest row of each vehicle at or before t (parked ones stay in their spot).
    upto = traj[traj["t_s"] <= t + TIME_TOL_S].sort_values("t_s").groupby("vehicle_id").tail(1)
    # a vehicle whose rows ended before t without parking has left the road (past the outlet)
    upto = upto[(upto["mode"] == Mode.PARKED.value) | (upto["t_s"] >= t - 2 * run.cfg.timing.dt_s)]
    for row in upto.itertuples():
        look = style.VehicleLook.of(Mode(row.mode), bool(row.yielding))
        future = traj[(traj["vehicle_id"] == row.vehicle_id) & (traj["t_s"] >= t - TIME_TOL_S)
                      & (traj["mode"] != Mode.OUTSIDE.value)]
        if look is not style.VehicleLook.PARKED and len(future) > 1:
            ax.plot(future["x"], future["y"], color=_rgb(style.VEHICLE_RGB[style.VehicleLook.QUEUING]),
                    lw=0.8, alpha=0.7, zorder=3)
        body = body_corners(row.x, row.y, row.heading, shape)
        color = _rgb(style.VEHICLE_RGB[look])
        ax.add_patch(plt.Polygon(body, closed=True, fc=color, ec="white", lw=0.6, alpha=0.9, zorder=4))
        ax.arrow(row.x, row.y, 1.6 * np.cos(row.heading), 1.6 * np.sin(row.heading), width=0.12,
                 color="black", length_includes_head=True, zorder=5)
        # clipped: labels of queued vehicles beyond the drawn area must not stretch the figure
        ax.text(row.x, row.y, row.vehicle_id, color="black", fontsize=6, ha="center", va="center", zorder=6,
                clip_on=True)
    handles = [plt.Line2D([], [], marker="s", ls="", color=_rgb(style.VEHICLE_RGB[k]), label=k.value)
               for k in style.VehicleLook]
    handles += [plt.Line2D([], [], marker="s", ls="", color=_rgb(style.SPOT_RGB[s]), mfc="none",
                           label=f"spot: {s.value.replace('_', ' ')}") for s in style.SpotState]
    handles += [plt.Line2D([], [], marker="s", ls="", alpha=0.6, color=np.array(style.GRID_RGBA[b][:3]) / 255,
                           label=f"grid {n}") for n, b in style.GRID_BITS.items()]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7, frameon=False,
              labelcolor="black")
    b = lot.bounds
    ax.set_xlim(b.x_min - 1, b.x_max + 1)
    ax.set_ylim(b.y_min - 1, b.y_max + 1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{run.run_name}: t = {t:.1f} s", fontsize=10)
    fig.tight_layout()
    out_png = Path(out_png)
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png)
    plt.close(fig)
    return out_png


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Draw a run's lot view at one moment into a PNG.")
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("out_png", type=Path)
    ap.add_argument("--t", type=float, default=None, help="simulation time in s (default: the busiest moment)")
    args = ap.parse_args(argv)
    try:
        print(draw_snapshot(args.run_dir, args.t, args.out_png))
    except ValueError as exc:
        ap.exit(2, f"error: {exc}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
