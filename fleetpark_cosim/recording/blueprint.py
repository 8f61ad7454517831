"""The default viewer layout: the top-down lot beside the time series and the event log."""

from __future__ import annotations

import rerun.blueprint as rrb

from ..layout import Lot
from . import style

VIEW_MARGIN_M = 2.0  # space shown around the lot's bounds


def build_blueprint(lot: Lot, extent: tuple[float, float, float, float] | None = None) -> rrb.Blueprint:
    """Lot view (y up, framed on the lot, or on `extent` = (x_min, x_max, y_min, y_max) of the lot's
    frame: every lot of a network) on the left; counts, running MTT and events on the right."""
    b = lot.bounds
    x_min, x_max, y_min, y_max = extent if extent is not None else (b.x_min, b.x_max, b.y_min, b.y_max)
    # The lot view shows LOT through its y-flip, so its visual y range is the negated world range.
    bounds = rrb.VisualBounds2D(x_range=[x_min - VIEW_MARGIN_M, x_max + VIEW_MARGIN_M],
                                y_range=[-y_max - VIEW_MARGIN_M, -y_min + VIEW_MARGIN_M])
    lot_view = rrb.Spatial2DView(name="Lot", origin="/", contents=[f"/{style.LOT}/**"],
                                 visual_bounds=bounds)
    counts = rrb.TimeSeriesView(name="Vehicles", origin=f"/{style.STATS}/counts")
    mtt = rrb.TimeSeriesView(name="Running MTT [s]", origin=f"/{style.STATS}/mtt")
    events = rrb.TextLogView(name="Events", origin=f"/{style.EVENTS}")
    return rrb.Blueprint(
        rrb.Horizontal(lot_view, rrb.Vertical(counts, mtt, events, row_shares=[1, 1, 1.2]),
                       column_shares=[3, 1]),
        rrb.TimePanel(state="expanded"),
        collapse_panels=False,
    )
