"""The report of one run where vehicles leave: occupancy and time to leave over the day.

`fleetpark report RUN_DIR` on a run folder of such a scenario writes RUN_DIR/report/day.png (two
panels: the spots held over time; each leaving vehicle's time to leave at its request time, with the
mean per 15 minutes), the CSVs behind them, and day.md with the run's numbers.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..outdir import ensure_writable_dir  # noqa: E402

BIN_S = 900.0   # the time-to-leave curve's bins


class DayReportError(ValueError):
    """A folder that is not the run folder of a scenario where vehicles leave."""


def is_day_run(path: Path) -> bool:
    """Whether `path` is a run folder whose summary has the departure results."""
    summary = path / "summary.json"
    if not summary.is_file():
        return False
    try:
        return "occupancy" in json.loads(summary.read_text()).get("results", {})
    except ValueError:
        return False


def make_day_report(run_dir: Path, out_dir: Path | None = None) -> Path:
    """Write day.png, occupancy.csv, time_to_leave.csv and day.md; returns day.md's path."""
    run_dir = Path(run_dir)
    if not is_day_run(run_dir):
        raise DayReportError(f"{run_dir}: not the run folder of a scenario where vehicles leave "
                             f"(no departure results in summary.json)")
    out = ensure_writable_dir(Path(out_dir) if out_dir is not None else run_dir / "report", "--out")
    r = json.loads((run_dir / "summary.json").read_text())["results"]
    occ = pd.DataFrame({"t_s": r["occupancy"]["t_s"], "spots_held": r["occupancy"]["spots_held"]})
    v = pd.read_csv(run_dir / "vehicles.csv")
    leave = v[v["time_to_leave_s"].notna()][["vehicle_id", "request_s", "time_to_leave_s"]].sort_values("request_s")
    occ.to_csv(out / "occupancy.csv", index=False)
    leave.to_csv(out / "time_to_leave.csv", index=False)
    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, dpi=110)
    hours = occ["t_s"] / 3600.0
    a.step(hours, occ["spots_held"], where="post", color="tab:orange")
    a.set_ylabel("spots held")
    a.set_title("occupancy (spots parked in, assigned or being left)", fontsize=9)
    if len(leave):
        b.scatter(leave["request_s"] / 3600.0, leave["time_to_leave_s"], s=6, alpha=0.5, color="tab:purple",
                  label="a vehicle (at its request)")
        bins = np.floor(leave["request_s"] / BIN_S)
        mean = leave.groupby(bins)["time_to_leave_s"].mean()
        b.plot((mean.index + 0.5) * BIN_S / 3600.0, mean.to_numpy(), color="black", marker="o", ms=3,
               label=f"mean per {BIN_S / 60:.0f} min")
        b.legend(fontsize=8)
    b.set_ylabel("time to leave [s]")
    b.set_xlabel("time of day [h]")
    b.set_title("time to leave: request to outlet", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "day.png")
    plt.close(fig)
    lines = [f"# A day in the lot: {run_dir.name}", "",
             f"- status {r['status']}, simulated {r['sim_time_s'] / 3600.0:.2f} h",
             f"- arrivals {r['n_vehicles']}, parked {r['n_parked']}, MTT {r['mtt_s']} s, MQL {r['mql']}",
             f"- asked to leave {r['n_departure_requests']}, left {r['n_left']}; time to leave mean "
             f"{r['mean_time_to_leave_s']} s, p95 {r['p95_time_to_leave_s']} s, max {r['max_time_to_leave_s']} s",
             f"- throughput in per hour {r['throughput_in_per_h']}, out per hour {r['throughput_out_per_h']}",
             f"- deadlocks {r['deadlocks']} ({r['deadlocks_unresolved']} unresolved)", "",
             "![occupancy and time to leave](day.png)", ""]
    md = out / "day.md"
    md.write_text("\n".join(lines))
    return md
