"""What the SUMO adapter must know about the lot, built from the Lot: a small table.

- which SUMO lane is which aisle lane (`aisle_lanes`, both ways with `sumo_lane`);
- the entrance lanes where arrivals are inserted, with the gate's pose on each;
- the gate: where the lot begins on the route (takeover distances are driving distances to it);
- the straight pieces of lane (SUMO lane id, reference point, heading, range of front positions)
  along which a placed vehicle is moved with moveTo + setSpeed.

The pieces come from a list of straight stretches (`StraightStretch`: an edge along an aisle's
centre line: the approach, every aisle, the exit), one piece per lane of each, so a lot with any
number of aisles is that many more rows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config import ScenarioConfig
from ..layout import LaneId, Lot
from .adapter import Entrance, Gate, RoadSettings, StraightPiece
from .network import APPROACH_EDGE, EXIT_EDGE, ROUTE_ID, VehicleTypeId, aisle_edge, sumo_lane_index


@dataclass(frozen=True)
class StraightStretch:
    """A straight SUMO edge along an aisle's centre line (its direction and lane offsets)."""

    edge: str
    section: str         # the aisle whose frame it follows (direction, centre line, lane sides)
    ref_x_m: float       # world x of the reference point (on the aisle's axis)
    ref_pos_m: float     # SUMO lane position of the reference point
    start_m: float       # front positions [start_m, end_m] count as on the piece
    end_m: float


@dataclass(frozen=True)
class LotMapping:
    """The lot's side of the SUMO adapter (see the module docstring)."""

    entrances: dict[LaneId, Entrance]
    gate: Gate
    pieces: tuple[StraightPiece, ...]
    aisle_lanes: dict[str, tuple[str, LaneId]]   # SUMO lane id -> (aisle's section, lane)

    def sumo_lane(self, section: str, lane: LaneId) -> str:
        """The SUMO lane id of an aisle lane."""
        for lane_id, key in self.aisle_lanes.items():
            if key == (section, lane):
                return lane_id
        raise KeyError(f"no SUMO lane for aisle {section!r}, lane {lane.value}")


def straight_stretches(cfg: ScenarioConfig, lot: Lot) -> list[StraightStretch]:
    """The straight stretches in driving order: the approach into the first aisle, every aisle,
    the exit out of the last. Along one line the first stretch that holds a position wins; an
    aisle after a turn holds a body only once the whole body is on it (SUMO turns an on-lane body
    by the lanes under its front and its back)."""
    approach_m = cfg.lot.approach_length_m
    body_m = cfg.vehicle.shape.length_m
    aisles = lot.aisles
    first, last = aisles[0], aisles[-1]
    out = [StraightStretch(APPROACH_EDGE, first.section, first.x_start, approach_m, 0.0, approach_m)]
    for i, a in enumerate(aisles):
        # the aisle's length as its local x span (the arithmetic of the lane positions below)
        length = a.direction * a.x_end - a.direction * a.x_start
        out.append(StraightStretch(aisle_edge(a.section), a.section, a.x_start, 0.0, body_m if i > 0 else 0.0,
                                   length))
    out.append(StraightStretch(EXIT_EDGE, last.section, last.x_end, 0.0, 0.0, math.inf))
    return out


def build_lot_mapping(cfg: ScenarioConfig, lot: Lot, lefthand: bool = False) -> LotMapping:
    """The mapping of a lot onto its network (network.py); lefthand: inside a left-hand network,
    where SUMO numbers the lanes from the left."""
    pieces: list[StraightPiece] = []
    for st in straight_stretches(cfg, lot):
        aisle = lot.aisle(st.section)
        heading = 0.0 if aisle.direction > 0 else math.pi
        for lane in LaneId:
            y = float(aisle.to_world(0.0, aisle.lane_offset(lane), 0.0)[1])
            pieces.append(StraightPiece(f"{st.edge}_{sumo_lane_index(lane, lefthand)}", st.ref_x_m, y, heading,
                                        st.ref_pos_m, st.start_m, st.end_m))
    entrances = {}
    entry_pos = cfg.lot.approach_length_m - cfg.lot.takeover_before_gate_m   # the takeover line
    for lane in LaneId:
        gx, gy, gh = (float(v[0]) for v in lot.lane(lane).pose_at(0.0))
        index = sumo_lane_index(lane, lefthand)
        entrances[lane] = Entrance(f"{APPROACH_EDGE}_{index}", index,
                                   entry_pos, gx, gy, gh, cfg.lot.approach_length_m)
    aisle_lanes = {f"{aisle_edge(a.section)}_{sumo_lane_index(lane, lefthand)}": (a.section, lane)
                   for a in lot.aisles for lane in LaneId}
    # the gate: where the first aisle's edge begins
    return LotMapping(entrances, Gate(aisle_edge(lot.aisles[0].section), 0.0), tuple(pieces), aisle_lanes)


def road_settings(cfg: ScenarioConfig, mapping: LotMapping) -> RoadSettings:
    """The adapter's settings for a run on this lot's network."""
    shape = cfg.vehicle.shape
    return RoadSettings(shape=shape, dt_s=cfg.timing.dt_s, route_id=ROUTE_ID,
                        driven_type=VehicleTypeId.DRIVEN.value, placed_type=VehicleTypeId.PLACED.value,
                        depart_speed_mps=cfg.sumo.depart_speed_mps,
                        spacing_m=shape.length_m + cfg.sumo.min_gap_m, gate=mapping.gate, pieces=mapping.pieces)
