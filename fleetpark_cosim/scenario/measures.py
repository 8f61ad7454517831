"""What a run in a wider network measures besides MTT and MQL: the lot's queue in the streets
(spillback) and what the background traffic took (SUMO's tripinfo)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

HALTING_MPS = 0.1   # SUMO's own halting threshold (a vehicle slower than this is waiting)
SPILLBACK_COLUMNS = ["t_s", "queue_m", "vehicles", "edges"]
BACKGROUND_COLUMNS = ["vehicle_id", "vtype", "depart_s", "arrival_s", "duration_s", "time_loss_s", "route_length_m"]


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
            rows.append((vid, el.attrib.get("vType", ""), float(el.attrib["depart"]), float(el.attrib["arrival"]),
                         float(el.attrib["duration"]), float(el.attrib["timeLoss"]), float(el.attrib["routeLength"])))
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


@dataclass
class LoadedVehicles:
    """The vehicles SUMO loaded during a run (its own count: flows as their vehicles are made), with
    the vehicle class of each; read every step (simulation.getLoadedIDList)."""

    classes: dict[str, str] = field(default_factory=dict)   # vehicle -> its vehicle class

    def note(self, loaded: tuple[str, ...], class_of) -> None:
        for vid in loaded:
            cls = class_of(vid)
            if cls is not None:
                self.classes[vid] = cls

    def background(self, fleet: set[str]) -> dict[str, str]:
        return {vid: cls for vid, cls in self.classes.items() if vid not in fleet}


def read_statistics(path: Path) -> dict:
    """SUMO's statistic output (its own counts at the end of the run): persons loaded and walking."""
    out = {"persons_loaded": 0, "persons_running": 0, "persons_jammed": 0, "walks": 0,
           "mean_walk_time_loss_s": None}
    if not (path.is_file() and path.stat().st_size > 0):
        return out
    root = ET.parse(path).getroot()
    persons = root.find("persons")
    if persons is not None:
        out.update(persons_loaded=int(persons.attrib.get("loaded", 0)),
                   persons_running=int(persons.attrib.get("running", 0)),
                   persons_jammed=int(persons.attrib.get("jammed", 0)))
    walks = root.find("pedestrianStatistics")
    if walks is not None and int(walks.attrib.get("number", 0)):
        out.update(walks=int(walks.attrib["number"]), mean_walk_time_loss_s=round(float(walks.attrib["timeLoss"]), 3))
    return out


def background_summary(trips: pd.DataFrame, loaded: dict[str, str], persons: dict | None = None) -> dict:
    """Counts and means of the background's trips (s): in all and by vehicle class. `loaded`:
    background vehicle -> class (LoadedVehicles); `persons`: read_statistics."""
    n = len(trips)
    out = {"loaded": len(loaded), "arrived": n,
           "mean_travel_time_s": round(float(trips.duration_s.mean()), 3) if n else None,
           "mean_time_loss_s": round(float(trips.time_loss_s.mean()), 3) if n else None,
           "total_time_loss_s": round(float(trips.time_loss_s.sum()), 3) if n else None}
    cls = trips.vehicle_id.map(lambda v: loaded.get(v, "")) if n else pd.Series(dtype=str)
    by_class = {}
    for name in sorted(set(loaded.values())):
        mine = trips[cls == name] if n else trips
        by_class[name] = {"loaded": sum(c == name for c in loaded.values()), "arrived": len(mine),
                          "mean_time_loss_s": round(float(mine.time_loss_s.mean()), 3) if len(mine) else None}
    out["by_class"] = by_class
    if persons is not None:
        out["persons"] = persons
    return out


def lot_cost(with_fleet: dict, without: dict) -> dict:
    """The lot's cost to the district: the background's extra time loss with the fleet (s)."""
    if with_fleet["mean_time_loss_s"] is None or without["mean_time_loss_s"] is None:
        return {"extra_mean_time_loss_s": None, "extra_total_time_loss_s": None}
    return {"extra_mean_time_loss_s": round(with_fleet["mean_time_loss_s"] - without["mean_time_loss_s"], 3),
            "extra_total_time_loss_s": round(with_fleet["total_time_loss_s"] - without["total_time_loss_s"], 3)}
