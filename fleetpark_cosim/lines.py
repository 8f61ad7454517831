"""The one line `fleetpark run` prints about a run, from its summary.json: the lot's results, and
inside a wider scenario the streets' (or, with --no-fleet, the scenario's traffic alone)."""

from __future__ import annotations

from pathlib import Path


def run_line(summary: dict, out: Path | None) -> str:
    """The run's line: the lot's, then the streets' where the run had a [scenario]."""
    settings = summary["settings"]
    if settings.get("no_fleet"):
        return no_fleet_line(summary, out)
    line = summary_line(summary, out)
    return line + " | " + street_line(summary) if "scenario" in summary["results"] else line


def summary_line(summary: dict, out: Path | None) -> str:
    r = summary["results"]
    mtt = "n/a" if r["mtt_s"] is None else f"{r['mtt_s']:.2f} s"
    where = f" | {out}" if out is not None else ""
    left = ""
    if "n_left" in r:  # a scenario where vehicles leave
        ttl = "n/a" if r["mean_time_to_leave_s"] is None else f"{r['mean_time_to_leave_s']:.2f} s"
        left = f"left {r['n_left']}/{r['n_departure_requests']} (time to leave {ttl}) | "
    return (f"MTT {mtt} | MQL {r['mql']} | parked {r['n_parked']}/{r['n_vehicles']} | {left}"
            f"deadlocks {r['deadlocks']} ({_resolved_by(r)}{r['deadlocks_unresolved']} unresolved) | "
            f"status {r['status']} | "
            f"wall {r['wall_time_s']:.2f} s{where}")


def _resolved_by(results: dict) -> str:
    """'2 proceed, 1 re-plan, ' for the resolutions that cleared any deadlock (older summaries: '')."""
    names = (("proceed", "proceed"), ("alternative", "alternative"), ("replan", "re-plan"),
             ("central", "central order"))
    parts = [f"{results[f'deadlocks_{how}']} {word}" for how, word in names
             if results.get(f"deadlocks_{how}")]
    return "".join(p + ", " for p in parts)


def street_line(summary: dict) -> str:
    sc = summary["results"]["scenario"]
    bg = sc["background"]
    cost = sc.get("lot_cost", {}).get("extra_mean_time_loss_s")
    trip = "n/a" if sc["mean_trip_s"] is None else f"{sc['mean_trip_s']:.1f} s"
    if "n_handed_to_streets" in sc:  # vehicles that leave: their trips from the outlet to their destinations
        out = "n/a" if sc["mean_trip_out_s"] is None else f"{sc['mean_trip_out_s']:.1f} s"
        trip += f" | out {sc['n_reached_destination']}/{sc['n_handed_to_streets']} at destination (trip out {out})"
    line = (f"trip {trip} | queue {sc['max_queue_m']:.0f} m ({' '.join(sc['queue_edges']) or '-'}) | "
            f"background {bg['arrived']}/{bg['loaded']} arrived, time loss {bg['mean_time_loss_s']} s"
            + ("" if cost is None else f" ({cost:+.2f} s with the fleet)"))
    where = summary["settings"].get("scenario", {})
    if where.get("placement_auto"):  # scenario.placement = "auto": where the search put the lot
        line += f" | lot at [{', '.join(f'{v:g}' for v in where['placement'])}] (auto)"
    if "lots" in sc:  # several lots: the line above is the config's own lot's; each lot in brief
        line += " | lots: " + ", ".join(
            f"{name} at {r['junction']} {r['n_parked']}/{r['n_vehicles']} parked, MTT "
            f"{'n/a' if r['mtt_s'] is None else format(r['mtt_s'], '.1f') + ' s'}, queue {r['max_queue_m']:.0f} m"
            + (f", left {r['n_left']}/{r['n_departure_requests']}" if "n_left" in r else "")
            for name, r in sc["lots"].items())
    return line


def no_fleet_line(summary: dict, out: Path | None) -> str:
    bg = summary["results"]["scenario"]["background"]
    return (f"no fleet | background {bg['arrived']}/{bg['loaded']} arrived | mean travel time "
            f"{bg['mean_travel_time_s']} s | mean time loss {bg['mean_time_loss_s']} s | {out}")
