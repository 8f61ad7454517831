"""What a run in a wider network measures besides MTT and MQL: the lot's queue in the streets
(spillback) and what the background traffic took (SUMO's tripinfo)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

HALTING_MPS = 0.1   # SUMO's own halting threshold (a vehicle slower than this is waiting)
SPILLBACK_COLUMNS = ["t_s", "queue_m", "vehicles", "edges"]
BACKGROUND_COLUMNS = ["vehicle_id", "depart_s", "arrival_s", "duration_s", "time_loss_s", "route_length_m"]


@dataclass
class SpillbackLog:
    """The queue of halting fleet vehicles back from the gate, sampled over time.

    The queue is the chain of halting fleet vehicles, nearest to the gate first, in which each
    front is at most `gap_m` behind the back of the one before (a background vehicle caught
    between two, or a junction, still fits); it starts within that reach of the takeover line. Its length
    is the driving distance from the gate to the back of its last vehicle."""

    gap_m: float
    body_m: float
    takeover_m: float
    rows: list[tuple[float, float, int, str]] = field(default_factory=list)
    edges: set[str] = field(default_factory=set)

    def sample(self, t_s: float, halting: list[tuple[float, str]]) -> None:
        """halting: (driving distance of the front to the gate, road id) of the halting fleet vehicles."""
        reach = self.gap_m + self.body_m
        last, n, roads = self.takeover_m, 0, []
        for to_gate, road in sorted(halting):
            if to_gate - last > reach:
                break
            last, n = to_gate, n + 1
            roads.append(road)
        length = last + self.body_m if n else 0.0
        reached = sorted({r for r in roads if not r.startswith(":")}, key=roads.index)  # no junction-internal
        self.edges.update(reached)
        self.rows.append((round(t_s, 9), round(length, 3), n, " ".join(reached)))

    def frame(self) -> pd.DataFrame:
        return pd.DataFrame(self.rows, columns=SPILLBACK_COLUMNS)

    def max_queue_m(self) -> float:
        return max((r[1] for r in self.rows), default=0.0)


def read_tripinfo(path: Path, exclude: set[str]) -> pd.DataFrame:
    """SUMO's tripinfo of the vehicles not in `exclude` (the background), in order of arrival."""
    rows = []
    if path.is_file() and path.stat().st_size > 0:
        for el in ET.parse(path).getroot().iter("tripinfo"):
            vid = el.attrib["id"]
            if vid in exclude:
                continue
            rows.append((vid, float(el.attrib["depart"]), float(el.attrib["arrival"]), float(el.attrib["duration"]),
                         float(el.attrib["timeLoss"]), float(el.attrib["routeLength"])))
    return pd.DataFrame(rows, columns=BACKGROUND_COLUMNS)


def read_exit_trips(path: Path, vehicles: set[str], exit_edge: str) -> dict[str, tuple[str, float]]:
    """SUMO's tripinfo of the trips out of the lot (those of `vehicles` that began on `exit_edge`):
    vehicle -> (the edge it arrived on, its time loss)."""
    out = {}
    if path.is_file() and path.stat().st_size > 0:
        for el in ET.parse(path).getroot().iter("tripinfo"):
            a = el.attrib
            if a["id"] in vehicles and a["departLane"].rsplit("_", 1)[0] == exit_edge and not a.get("vaporized"):
                out[a["id"]] = (a["arrivalLane"].rsplit("_", 1)[0], float(a["timeLoss"]))
    return out


def background_summary(trips: pd.DataFrame, loaded: int) -> dict:
    """Counts and means of the background's trips (s)."""
    n = len(trips)
    return {"loaded": loaded, "arrived": n,
            "mean_travel_time_s": round(float(trips.duration_s.mean()), 3) if n else None,
            "mean_time_loss_s": round(float(trips.time_loss_s.mean()), 3) if n else None,
            "total_time_loss_s": round(float(trips.time_loss_s.sum()), 3) if n else None}


def lot_cost(with_fleet: dict, without: dict) -> dict:
    """The lot's cost to the district: the background's extra time loss with the fleet (s)."""
    if with_fleet["mean_time_loss_s"] is None or without["mean_time_loss_s"] is None:
        return {"extra_mean_time_loss_s": None, "extra_total_time_loss_s": None}
    return {"extra_mean_time_loss_s": round(with_fleet["mean_time_loss_s"] - without["mean_time_loss_s"], 3),
            "extra_total_time_loss_s": round(with_fleet["total_time_loss_s"] - without["total_time_loss_s"], 3)}
