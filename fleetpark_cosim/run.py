"""Where a run begins: the lot alone, the lot inside a SUMO scenario (one lot or several, or the
scenario's traffic alone), or SUMO's own parking (the baseline). Every kind of run goes through
`run_scenario`, with one recorder set-up and one run-folder writer; the loops are the
simulations' own (cosim.py, scenario/cosim.py).

    summary = run_scenario(cfg, out_dir, record=target)

returns the summary.json dict and, with out_dir, writes the run folder (SPEC "The data a run
leaves"; inside a scenario also trips.csv, spillback.csv and background.csv, and with several lots
each further lot's files in lots/<name>/).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from .config import ScenarioConfig, to_dict
from .context import LotContext, context_for
from .cosim import CoSimulation
from .outputs import FLOAT_FORMAT, _atomic, events_table, spots_table, vehicles_table, write_run_folder
from .sumo.frame import LotFrame
from .sumo.network import ensure_network


def run_scenario(cfg: ScenarioConfig, out_dir: Path | None = None, record=None, no_fleet: bool = False,
                 gui: bool = False) -> dict:
    """One run of cfg; its folder written to out_dir if given; the summary.json dict.

    record: a recording.RecordingTarget (a file, a spawned or a connected viewer); no_fleet: a
    [scenario]'s own traffic alone on the merged network; gui: the run watched in sumo-gui."""
    start = time.perf_counter()
    if cfg.policy.name == "sumo":
        from .baseline_run import run_baseline

        return run_baseline(cfg, out_dir)
    ctx = context_for(cfg)
    if cfg.scenario is None:
        net = ensure_network(cfg, ctx.lot)
        with _recorder(cfg, ctx, record, out_dir) as recorders:
            sim = CoSimulation(cfg, ctx, detailed=out_dir is not None, recorder=recorders[0])
            sim.run(net)
        summary = sim.summary(time.perf_counter() - start)
        if out_dir is not None:
            write_lot_folder(Path(out_dir), sim, summary)
        return summary
    from .scenario.prepare import prepare_scenario

    prepared = prepare_scenario(cfg, ctx.lot)
    if no_fleet:
        return _no_fleet(cfg, ctx, prepared, out_dir, start)
    return _streets(cfg, prepared, out_dir, record, gui, start)


class _recorder:
    """The run's recorder (none without a target), closed when the run ends whatever happens.

    With further lots (`more`: each lot's config, context and placement in the first lot's frame,
    and its name), one recorder per lot on the one stream, the lot view framing them all. Entering
    gives the list of recorders (one a lot, the first lot's first; None each without a target)."""

    def __init__(self, cfg: ScenarioConfig, ctx: LotContext, record, out_dir: Path | None,
                 more: list[tuple[ScenarioConfig, LotContext, tuple[float, float, float], str]] | None = None) -> None:
        self.recorders: list = [None] * (1 + len(more or ()))
        if record is not None:
            from .recording import RunRecorder

            if record.path is not None:
                Path(record.path).parent.mkdir(parents=True, exist_ok=True)
            g = ctx.grid
            name = record.name or (Path(out_dir).name if out_dir is not None else f"seed{cfg.run.seed}")
            extent = _extent(ctx, more) if more else None
            first = RunRecorder(cfg, ctx.lot, g.origin_x, g.origin_y, g.cell_m, g.nx, g.ny, record, name, extent=extent)
            self.recorders = [first] + [
                first.for_lot(c, k.lot, k.grid.origin_x, k.grid.origin_y, k.grid.cell_m, k.grid.nx, k.grid.ny,
                                      lot_name, placement) for c, k, placement, lot_name in more or ()]

    def __enter__(self) -> list:
        return self.recorders

    def __exit__(self, *exc: object) -> None:
        for recorder in reversed(self.recorders):  # the first lot's last: it closes the stream
            if recorder is not None:
                recorder.close()


def _extent(ctx: LotContext, more) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max) in the first lot's frame covering every lot's bounds."""
    b = ctx.lot.bounds
    xs, ys = [b.x_min, b.x_max], [b.y_min, b.y_max]
    for _, k, placement, _ in more:
        frame, kb = LotFrame(*placement), k.lot.bounds  # lot k's frame within the first lot's
        for px, py in ((kb.x_min, kb.y_min), (kb.x_max, kb.y_min), (kb.x_max, kb.y_max), (kb.x_min, kb.y_max)):
            x, y = frame.point_to_net(px, py)
            xs.append(x)
            ys.append(y)
    return min(xs), max(xs), min(ys), max(ys)


def _lot_placements(prepared, n: int) -> list[tuple[float, float, float]]:
    """Where each of the n lots of a merged network lies in the first lot's frame: (x, y, rotation)."""
    first = prepared.merged.site(0)[1]
    out = []
    for k in range(n):
        frame = prepared.merged.site(k)[1]
        x, y = first.point_to_lot(frame.x_m, frame.y_m)
        out.append((x, y, frame.rotation_deg - first.rotation_deg))
    return out


def write_lot_folder(folder: Path, sim: CoSimulation, summary: dict, streets: bool = False) -> None:
    """A lot's run folder: the lot's files, and with `streets` (sim a scenario.cosim.StreetCoSimulation)
    the streets' too."""
    folder.mkdir(parents=True, exist_ok=True)
    log, day, vehicles = sim.log, sim.day, sim.vehicles
    records = [vehicles[a.vehicle_id].row for a in sim.arrivals]
    if day is not None:
        records += [vehicles[p.vehicle_id].row for p in day.parked_at_start]
    if streets:
        frames = {"trips.csv": sim.trips_frame(), "spillback.csv": sim.spillback.frame(),
                  "background.csv": sim.background}
        for name, frame in frames.items():
            _atomic(folder / name, lambda p, f=frame: f.to_csv(p, index=False, float_format=FLOAT_FORMAT))
    write_run_folder(folder, summary, vehicles_table(records, departures=day is not None),
                     spots_table(sim.ctx.lot, sim.occupied, sim.lot_state.assigned_to),
                     log.trajectories.to_table(),
                     events_table(log.events, day.event_leaving if day is not None else None), log.occupancy)


def _streets(cfg: ScenarioConfig, prepared, out_dir: Path | None, record, gui: bool, start: float) -> dict:
    """The lot (or every lot) in the user's scenario: one SUMO, each lot's loop stepped in turn; the
    config's own lot's folder, each further lot's in lots/<name>/, and every lot's results in its
    summary.json."""
    from .scenario.cosim import StreetCoSimulation, run_together
    from .scenario.lots import lot_names
    from .scenario.measures import lot_cost
    from .scenario.reference import no_fleet_reference

    names = lot_names(cfg)
    detailed = out_dir is not None
    contexts = [context_for(c) for c in prepared.configs]
    placements = _lot_placements(prepared, len(contexts))
    more = [(c, k, pl, name) for c, k, pl, name in zip(prepared.configs[1:], contexts[1:], placements[1:], names[1:])]
    with _recorder(cfg, contexts[0], record, out_dir, more) as recorders:
        sims = [StreetCoSimulation(c, contexts[k], prepared, detailed, recorders[k], gui and k == 0, site=k)
                for k, c in enumerate(prepared.configs)]
        run_together(sims)
    reference = no_fleet_reference(cfg, prepared) if cfg.scenario.compare_no_fleet else None
    wall = time.perf_counter() - start
    summaries = [s.summary(wall) for s in sims]
    for k, summ in enumerate(summaries):
        if len(sims) > 1:
            summ["settings"]["scenario"]["lot"] = names[k]
        if reference is not None:
            res = summ["results"]["scenario"]
            res["background_no_fleet"] = reference
            res["lot_cost"] = lot_cost(res["background"], reference)
    top = summaries[0]
    if len(sims) > 1:
        top["results"]["scenario"]["lots"] = {
            names[k]: {key: summ["results"][key] for key in ("mtt_s", "mql", "n_vehicles", "n_parked", "deadlocks",
                                                                "status")}
            | {key: summ["results"]["scenario"][key] for key in ("mean_trip_s", "max_queue_m", "queue_edges")}
            | {"seed": summ["settings"]["seed"], "junction": summ["settings"]["scenario"]["junction"]}
            | _departures_in_brief(summ["results"])
            for k, summ in enumerate(summaries)}
    if out_dir is not None:
        for k, (sim, summ) in enumerate(zip(sims, summaries)):
            write_lot_folder(Path(out_dir) if k == 0 else Path(out_dir) / "lots" / names[k], sim, summ,
                             streets=True)
    return top


def _departures_in_brief(results: dict) -> dict:
    """A lot's departures for the scenario's table of lots (empty where its vehicles do not leave)."""
    if "n_left" not in results:
        return {}
    return {"n_departure_requests": results["n_departure_requests"], "n_left": results["n_left"],
            "mean_time_to_leave_s": results["mean_time_to_leave_s"],
            "n_reached_destination": results["scenario"]["n_reached_destination"]}


def _no_fleet(cfg: ScenarioConfig, ctx: LotContext, prepared, out_dir: Path | None, start: float) -> dict:
    """The scenario's own traffic alone on the merged network: its background and its summary."""
    from .scenario.reference import run_background_only
    from .sumo.seed import sumo_seed

    bg, trips, end = run_background_only(cfg, ctx, prepared)
    frame = prepared.merged.frame
    summary = {"settings": {"seed": cfg.run.seed, "no_fleet": True, "config": to_dict(cfg),
                            "scenario": {"junction": cfg.scenario.junction,
                                         "placement": [frame.x_m, frame.y_m, frame.rotation_deg],
                                         "merged_network": prepared.merged.input_hash,
                                         "sumo_seed": sumo_seed(cfg.run.seed)}},
               "results": {"status": "completed", "sim_time_s": round(end - prepared.user.begin_s, 9),
                           "wall_time_s": round(time.perf_counter() - start, 4), "scenario": {"background": bg}}}
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        _atomic(out_dir / "background.csv", lambda p: trips.to_csv(p, index=False, float_format=FLOAT_FORMAT))
        _atomic(out_dir / "summary.json", lambda p: p.write_text(json.dumps(summary, indent=2)))
    return summary
