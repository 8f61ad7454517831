"""CLI subcommands: `replay PATH` (open a run folder's or an .rrd's recording) and `record RUN_DIR`."""

from __future__ import annotations

import argparse
import subprocess
from pathlib import Path

from .target import has_display, rerun_executable

# Rerun is imported by the handlers only, so that the CLI starts without it (target.py imports none).


def register(subparsers: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Add `replay` and `record` to the CLI's subparsers; each sets `func(args) -> int`."""
    p = subparsers.add_parser("replay", help="open a run's recording in the Rerun viewer",
                              description="Open a run folder's recording.rrd (built if missing) or an .rrd "
                                          "file in the Rerun viewer; without a display, say how to open it.")
    p.add_argument("path", type=Path, metavar="PATH", help="a run folder or an .rrd file")
    p.set_defaults(func=_replay)
    r = subparsers.add_parser("record", help="build a run's recording from its run folder",
                              description="Build recording.rrd from a run folder's files (same picture as "
                                          "`fleetpark run --record`).")
    r.add_argument("run_dir", type=Path, metavar="RUN_DIR")
    r.add_argument("--out", type=Path, default=None, metavar="FILE", help="default: RUN_DIR/recording.rrd")
    r.set_defaults(func=_record)


# Every .rrd file starts with these bytes ("RRF2" since Rerun 0.21, earlier "RRF0" / "RRF1").
RRD_MAGIC = b"RRF"


def resolve_recording(path: Path) -> Path:
    """The .rrd to show for PATH: the file itself, or a run folder's recording (built if missing)."""
    from .from_run import RECORDING_FILE, record_run_dir
    from .target import RecordingError

    if path.is_dir():
        rrd = path / RECORDING_FILE
        if not rrd.is_file():
            return record_run_dir(path)
    elif path.suffix == ".rrd" and path.is_file():
        rrd = path
    else:
        raise RecordingError(f"replay: {path} is neither a run folder nor an .rrd file")
    with rrd.open("rb") as f:
        head = f.read(len(RRD_MAGIC) + 1)
    if not head.startswith(RRD_MAGIC):
        raise RecordingError(f"replay: {rrd} is not a Rerun recording (it does not start with an .rrd header)")
    return rrd


def _replay(args: argparse.Namespace) -> int:
    rrd = resolve_recording(args.path)
    exe = rerun_executable()
    if exe is None or not has_display():
        print(f"No display here. Open the recording where there is one:\n"
              f"  rerun {rrd}\n"
              f"or in a browser: rerun --web-viewer {rrd}  (then open the printed address)")
        return 0
    subprocess.Popen([exe, str(rrd)], start_new_session=True)  # the viewer outlives this command
    print(f"opened {rrd} in the Rerun viewer")
    return 0


def _record(args: argparse.Namespace) -> int:
    from .from_run import record_run_dir

    out = record_run_dir(args.run_dir, args.out)
    print(out)
    return 0
