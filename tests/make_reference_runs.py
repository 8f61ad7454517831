"""Make the references of tests/test_reference_runs.py: `python tests/make_reference_runs.py [--decisions]`.

Runs every run of tests/data/reference_runs.json and writes its poses (tests/data/reference_runs/
trajectories.parquet), the part of a run that differs between processors in its last bits. The
decisions (the CSVs and the grid layers) must not depend on the processor: they are checked against the
sha256 the JSON records and left as they are; a run whose decisions differ is named and nothing is
written. --decisions writes the decisions as well and records their new sha256 (after a change of the
model that changes results).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from run_compare import DECISION_CSVS, REFERENCE_DIR, read_run, save_references  # noqa: E402

from fleetpark_cosim.config import load_config  # noqa: E402
from fleetpark_cosim.run import run_scenario  # noqa: E402
from fleetpark_cosim.paths import DEFAULT_CONFIG  # noqa: E402

RUNS_JSON = Path(__file__).parent / "data" / "reference_runs.json"
DECISION_FILES = DECISION_CSVS + ("occupancy.npz",)


def reference_config(ref: dict):
    """The run a reference records: configs/paper.toml with its policy, arrivals and seed."""
    return load_config(DEFAULT_CONFIG).with_overrides(
        policy={"name": ref["policy"], "dp": ref["dp"], "lanes": ref["lanes"]},
        arrivals={"mean_headway_s": ref["mean_headway_s"]}, run={"seed": ref["seed"]})


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--decisions", action="store_true", help="write the decisions too and record their sha256")
    args = parser.parse_args()
    spec = json.loads(RUNS_JSON.read_text())
    runs, changed = {}, []
    with tempfile.TemporaryDirectory() as tmp:
        for name, ref in sorted(spec["runs"].items()):
            folder = Path(tmp) / name
            run_scenario(reference_config(ref), folder)
            sha = {f: hashlib.sha256((folder / f).read_bytes()).hexdigest() for f in DECISION_FILES}
            changed += [f"{name}/{f}" for f in DECISION_FILES if sha[f] != ref["sha256"].get(f)]
            ref["sha256"] = sha
            runs[name] = read_run(folder)
    if changed and not args.decisions:
        print(f"decisions differ from the recorded ones: {', '.join(changed)}; nothing written "
              f"(--decisions writes them)", file=sys.stderr)
        return 1
    save_references(runs, ("decisions", "poses") if args.decisions else ("poses",))
    if args.decisions:
        RUNS_JSON.write_text(json.dumps(spec, indent=1) + "\n")
    print(f"wrote {REFERENCE_DIR} ({', '.join(sorted(runs))})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
