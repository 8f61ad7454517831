"""The run without the fleet, in a process of its own: libsumo keeps state between the runs of one
process, so the reference is the same whether a fresh process or a sweep worker asks for it.

    python -m fleetpark_cosim.scenario.reference CONFIG_JSON OUT_JSON
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

from ..config import ScenarioConfig, from_dict, to_dict
from .errors import ScenarioError


def background_reference(cfg: ScenarioConfig) -> dict:
    """The background's summary (measures.background_summary, and teleports) of the run without the fleet."""
    with tempfile.TemporaryDirectory(prefix="fleetpark-reference-") as tmp:
        cfg_path, out_path = Path(tmp) / "config.json", Path(tmp) / "background.json"
        cfg_path.write_text(json.dumps({"base_dir": cfg.base_dir, "config": to_dict(cfg)}))
        result = subprocess.run([sys.executable, "-m", __name__, str(cfg_path), str(out_path)],
                                capture_output=True, text=True)
        if result.returncode != 0:
            raise ScenarioError(f"scenario: the run without the fleet failed: {result.stderr.strip()[-300:]}")
        return json.loads(out_path.read_text())


def main(argv: list[str]) -> int:
    from ..context import context_for
    from .cosim import run_background_only
    from .prepare import prepare_scenario

    data = json.loads(Path(argv[0]).read_text())
    config = data["config"]
    config.pop("base_dir", None)
    cfg = from_dict(config, base_dir=data["base_dir"])
    ctx = context_for(cfg)
    summary, _, _ = run_background_only(cfg, ctx, prepare_scenario(cfg, ctx.lot))
    Path(argv[1]).write_text(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
