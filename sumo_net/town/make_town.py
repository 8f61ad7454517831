"""Builds the bundled town: a 4 x 4 grid of signalised junctions (200 m blocks, one lane each way)
made with SUMO's netgenerate, and its background demand made with SUMO's randomTrips.py, both
from fixed seeds. Run it again to regenerate the committed files:

    python sumo_net/town/make_town.py [--grid N] [--out DIR]

The benchmark of the controller's cost per step (benchmarks/bench_town_size.py) builds a 12 x 12
town with it into a temporary folder.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import sumo

SUMO_HOME = Path(sumo.SUMO_HOME)
HERE = Path(__file__).resolve().parent
SEED = 13                 # randomTrips.py's seed (the network itself has no random part)
BLOCK_M = 200.0           # junction spacing
SPEED_MPS = 13.89         # 50 km/h
TRIP_PERIOD_S = 4.0       # one background trip every 4 s ...
TRIP_END_S = 900.0        # ... for the first 15 minutes
MIN_TRIP_M = 300.0        # background trips cross at least one and a half blocks


def make_town(out: Path, grid: int = 4) -> tuple[Path, Path]:
    """Write town.net.xml and town.rou.xml into `out`; return their paths."""
    out.mkdir(parents=True, exist_ok=True)
    net, routes = out / "town.net.xml", out / "town.rou.xml"
    subprocess.run([str(SUMO_HOME / "bin" / "netgenerate"), "--grid", "--grid.number", str(grid),
                    "--grid.length", str(BLOCK_M), "--default.lanenumber", "1",
                    "--default.speed", str(SPEED_MPS), "--default-junction-type", "traffic_light",
                    "--no-turnarounds", "true", "--output-file", net.name, "--no-warnings", "true"],
                   check=True, cwd=out)
    subprocess.run([sys.executable, str(SUMO_HOME / "tools" / "randomTrips.py"), "-n", net.name,
                    "-r", routes.name, "-o", "town.trips.xml", "--seed", str(SEED),
                    "--begin", "0", "--end", str(TRIP_END_S), "--period", str(TRIP_PERIOD_S),
                    "--min-distance", str(MIN_TRIP_M), "--fringe-factor", "1",
                    "--prefix", "bg", "--validate"],
                   check=True, cwd=out, capture_output=True)
    (out / "town.trips.xml").unlink(missing_ok=True)
    for extra in out.glob("town.rou.alt.xml"):
        extra.unlink()
    return net, routes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=4, help="junctions per side")
    parser.add_argument("--out", type=Path, default=HERE)
    args = parser.parse_args()
    for path in make_town(args.out, args.grid):
        print(path)


if __name__ == "__main__":
    main()
