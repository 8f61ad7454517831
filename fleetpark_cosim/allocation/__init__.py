"""Spot allocation (paper Sec. IV-A): lane opening, Algorithm 1 "SpotSearch", and the RS / IS / FS policies.

The coordinator gives each arriving vehicle a lane (`choose_lane`) and a spot (a `SpotPolicy`),
and records the assignment in a `LotState`. Spots are addressed as (section, X, Y): X = 0 is the
column farthest along the driving path, Y = 0 the row next to the inner lane; sections are
searched in `lot.search_order` (the far section first). See docs/allocation.md.

Example: IS with dp = 4 on an empty lot, three vehicles on the inner lane (Y_0 = 0), then one
on the outer lane (Y_0 = 1):

>>> import numpy as np
>>> from fleetpark_cosim.config import LotConfig, PolicyConfig
>>> from fleetpark_cosim.layout import LaneId, build_lot
>>> lot = build_lot(LotConfig())
>>> rng = np.random.default_rng(0)
>>> policy = make_policy(PolicyConfig(name="is", dp=4), lot, rng)
>>> state = LotState(lot, frozenset())
>>> lanes = [LaneId.LEFT, LaneId.LEFT, LaneId.LEFT, LaneId.RIGHT]
>>> for i, lane in enumerate(lanes):
...     spot = policy.assign(AssignmentRequest(f"v{i}", i, lane), state)
...     state.assign(f"v{i}", spot)
...     print(spot.section, spot.X, spot.Y)
far 0 0
far 5 0
far 10 0
far 15 1

The search itself works on (X, Y) addresses of one section:

>>> spot_search(dp=3, x0=0, y0=0, n_x=22, taken=lambda X, Y: X in (0, 4))
(8, 0)
"""

from .errors import AllocationError
from .lanes import choose_lane, preferred_row
from .policies import (AssignmentRequest, FarthestSearch, IntervalSearch, RandomSearch, SpotPolicy,
                       make_policy, search_sections)
from .search import spot_search
from .state import LotState, LotView, initial_occupancy

__all__ = [
    "AllocationError", "AssignmentRequest", "FarthestSearch", "IntervalSearch", "LotState", "LotView",
    "RandomSearch", "SpotPolicy", "choose_lane", "initial_occupancy", "make_policy", "preferred_row",
    "search_sections", "spot_search",
]
