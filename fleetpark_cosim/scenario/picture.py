"""A picture of the merged scenario from its files: the user's streets and junctions, the lot's
roads, its spots (the network's coordinates), and optionally where the queue reached."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from ..config import ScenarioConfig
from ..layout import Lot
from .driveway import driveway_edges
from .merge import MergedFiles

STREET, JUNCTION, LOT_ROAD, SPOT, QUEUE = "#9a9a9a", "#6f6f6f", "#3b78c4", "#f2a23a", "#d62728"


def _lane_polygon(points: list[tuple[float, float]], width: float) -> list[tuple[float, float]]:
    """A lane's outline: its centre line offset by half its width to both sides (per segment normal)."""
    left, right = [], []
    for i, (x, y) in enumerate(points):
        a = points[max(i - 1, 0)]
        b = points[min(i + 1, len(points) - 1)]
        dx, dy = b[0] - a[0], b[1] - a[1]
        n = math.hypot(dx, dy) or 1.0
        nx, ny = -dy / n * width / 2, dx / n * width / 2
        left.append((x + nx, y + ny))
        right.append((x - nx, y - ny))
    return left + right[::-1]


def draw_scenario(cfg: ScenarioConfig, lot: Lot, merged: MergedFiles, out: Path,
                  queue_edges: set[str] = frozenset(), title: str = "", more_lots: list[Lot] = ()) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    root = ET.parse(merged.net).getroot()
    sites = [(lot, merged.frame, ""), *((other, frame, prefix) for other, (prefix, frame, _) in
                                       zip(more_lots, merged.more))]
    ours = {e for one, _, prefix in sites for e in driveway_edges(one, prefix)}
    fig, ax = plt.subplots(figsize=(8, 8), dpi=120)
    for j in root.iter("junction"):
        if j.attrib.get("type") != "internal" and j.attrib.get("shape"):
            pts = [tuple(map(float, p.split(","))) for p in j.attrib["shape"].split()]
            if len(pts) >= 3:
                ax.add_patch(Polygon(pts, closed=True, fc=JUNCTION, ec="none"))
    for e in root.iter("edge"):
        internal = e.attrib.get("function") == "internal"
        eid = e.attrib["id"]
        color = LOT_ROAD if eid in ours else QUEUE if eid in queue_edges else STREET
        for ln in e.iter("lane"):
            pts = [tuple(map(float, p.split(","))) for p in ln.attrib["shape"].split()]
            if len(pts) >= 2:
                ax.add_patch(Polygon(_lane_polygon(pts, float(ln.attrib.get("width", 3.2))), closed=True,
                                     fc=JUNCTION if internal else color, ec="none"))
    for one, frame, _ in sites:
        for spot in one.spots:
            r = spot.rect
            corners = [(r.x_min, r.y_min), (r.x_max, r.y_min), (r.x_max, r.y_max), (r.x_min, r.y_max)]
            ax.add_patch(Polygon([frame.point_to_net(x, y) for x, y in corners], closed=True, fc="none",
                                 ec=SPOT, lw=0.6))
        for (a, b) in one.walls:
            (x0, y0), (x1, y1) = frame.point_to_net(*a), frame.point_to_net(*b)
            ax.plot([x0, x1], [y0, y1], color="black", lw=0.8)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or f"lot at junction {cfg.scenario.junction}")
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return out
