"""The picture of docs/img/town_heavy_gui.png: configs/town_heavy.toml co-simulated in sumo-gui
(under a virtual display: `xvfb-run -a python sumo_net/town/make_snapshot.py`), a screenshot of
the lot's corner of the town at T_S, when the fleet's queue has backed up into the streets.
"""

from __future__ import annotations

import sys

from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.paths import CONFIG_DIR, PROJECT_ROOT
from fleetpark_cosim.scenario.cosim import StreetCoSimulation
from fleetpark_cosim.scenario.prepare import prepare_scenario

T_S = 175.0
CENTRE = (250.0, 215.0)   # between junction B1 and the lot
ZOOM = 700.0              # sumo-gui's zoom, in percent
OUT = PROJECT_ROOT / "docs" / "img" / "town_heavy_gui.png"


def main() -> None:
    cfg = load_config(CONFIG_DIR / "town_heavy.toml")
    ctx = context_for(cfg)
    sim = StreetCoSimulation(cfg, ctx, prepare_scenario(cfg, ctx.lot), detailed=False, gui=True)
    sim.bridge = sim.open()
    gui = sim.bridge.api.gui
    view = gui.DEFAULT_VIEW
    gui.setSchema(view, "real world")
    gui.setOffset(view, *CENTRE)
    gui.setZoom(view, ZOOM)
    while sim.bridge.time_s < T_S:
        sim.step()
    gui.screenshot(view, str(OUT))
    sim.step()  # sumo-gui writes the screenshot during the next step
    sim.bridge.close()
    print(OUT)


if __name__ == "__main__":
    sys.exit(main())
