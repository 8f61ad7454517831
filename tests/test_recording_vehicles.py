"""recording.vehicles: the two vehicle entities show what one entity per vehicle showed."""

from __future__ import annotations

import numpy as np
import pytest

from fleetpark_cosim.capture import VehicleRows
from fleetpark_cosim.frames import Mode
from fleetpark_cosim.recording import style
from fleetpark_cosim.recording.vehicles import LOOKS, PARKED_LOOK, BatchRows, ShownRows, VehicleTable

MODES = list(Mode)


def rows_of(records: list[tuple[float, str, float, Mode, bool]]) -> VehicleRows:
    """(t, vehicle id, x, mode, yielding) records; y and heading follow x."""
    t, vid, x, mode, yielding = zip(*records) if records else ((), (), (), (), ())
    obj = lambda v: np.array(list(v) + [None], dtype=object)[:-1]  # noqa: E731 (keeps str/Mode objects)
    x = np.asarray(x, dtype=float)
    return VehicleRows(np.asarray(t, dtype=float), obj(vid), x, 0.5 * x, 0.1 * x, obj(mode),
                       np.asarray(yielding, dtype=bool))


def latest(entity_rows: list[tuple[float, ShownRows, int]], t: float) -> tuple | None:
    """The entity's row shown at t: the latest at or before it, at equal times the one sent last."""
    best = None
    for when, rows, r in entity_rows:
        if when <= t and (best is None or when >= best[0]):
            best = (when, rows, r)
    return best


def shown_at(outs: list[BatchRows], ids: list[str], t: float) -> dict[str, tuple]:
    """vehicle id -> (x, y, heading, look) shown at t by the two entities."""
    out: dict[str, tuple] = {}
    for which in ("active", "parked"):
        entity_rows = []
        for o in outs:
            rows: ShownRows = getattr(o, which)
            entity_rows += [(float(rows.t_s[r]), rows, r) for r in range(len(rows.t_s))]
        best = latest(entity_rows, t)
        if best is None:
            continue
        _, rows, r = best
        start = int(rows.counts[:r].sum())
        for i in range(start, start + int(rows.counts[r])):
            vid = ids[rows.vehicle[i]]
            assert vid not in out, f"{vid} in both entities at t={t}"
            out[vid] = tuple(rows.state[i])
    return out


def per_vehicle(records: list[tuple], t: float) -> dict[str, tuple]:
    """What one entity per vehicle showed at t: each vehicle's latest row at or before t, but not a
    vehicle without a row at t whose latest row was outside the lot (it has left the road)."""
    out = {}
    last_t = max((rt for rt, *_ in records if rt <= t), default=None)
    now = {vid for rt, vid, *_ in records if rt == last_t}
    for rt, vid, x, mode, yielding in records:  # in log order: a later row at the same time wins
        if rt <= t:
            look = LOOKS.index(style.VehicleLook.of(mode, yielding))
            out[vid] = (x, 0.5 * x, 0.1 * x, float(look))
    outside = float(LOOKS.index(style.VehicleLook.OUTSIDE))
    return {vid: v for vid, v in out.items() if vid in now or v[3] != outside}


def random_run(rng: np.random.Generator, n_steps: int, n_vehicles: int) -> list[tuple]:
    records = []
    x = rng.integers(0, 3, n_vehicles).astype(float)
    for k in range(n_steps):
        t = round(0.1 * k, 9)
        for v in rng.permutation(n_vehicles):
            if rng.random() < 0.3 or k < 2 * v:  # vehicles come late and miss steps
                continue
            if rng.random() < 0.5:
                x[v] += 1.0  # else it stands still
            mode = MODES[rng.integers(len(MODES))] if rng.random() < 0.2 else Mode.QUEUING
            records.append((t, f"v{v}", float(x[v]), mode, bool(rng.random() < 0.1)))
            if rng.random() < 0.05:  # a second row at the same time replaces the first
                records.append((t, f"v{v}", float(x[v]) + 0.5, Mode.MANEUVERING, False))
    return records


@pytest.mark.parametrize("seed", range(6))
def test_two_entities_show_each_vehicles_latest_row_at_every_time(seed):
    rng = np.random.default_rng(seed)
    records = random_run(rng, 60, 5)
    # Batches cut anywhere, also between two rows of the same time (as a step after a parking is).
    cuts = sorted(set(rng.integers(0, len(records), 6).tolist()) | {0, len(records)})
    table = VehicleTable()
    outs = [table.add(rows_of(records[a:b])) for a, b in zip(cuts, cuts[1:])]
    for t in sorted({r[0] for r in records}) + [99.0]:
        assert shown_at(outs, table.ids, t) == per_vehicle(records, t), t
    # A plan ends where a vehicle's shown look turns parked.
    times = sorted({r[0] for r in records})
    turns = set()
    for vid in {r[1] for r in records}:
        looks = [per_vehicle(records, t).get(vid, (0, 0, 0, -1.0))[3] for t in times]
        turns |= {(t, vid) for t, a, b in zip(times, [-1.0] + looks, looks) if b == PARKED_LOOK != a}
    got = {(round(float(t), 9), table.ids[v]) for o in outs for t, v in zip(o.parked_t, o.parked_vehicle)}
    assert got == turns


def test_unchanged_times_are_not_sent_again():
    records = [(0.0, "a", 1.0, Mode.QUEUING, False), (0.0, "b", 2.0, Mode.QUEUING, False),
               (0.1, "a", 1.0, Mode.QUEUING, False), (0.1, "b", 2.0, Mode.QUEUING, False),  # nothing moved
               (0.2, "a", 1.0, Mode.QUEUING, True), (0.2, "b", 2.0, Mode.QUEUING, False),   # a yields
               (0.3, "b", 3.0, Mode.PARKED, False)]                                         # a has no row
    out = VehicleTable().add(rows_of(records))
    np.testing.assert_allclose(out.active.t_s, [0.0, 0.2, 0.3])
    np.testing.assert_array_equal(out.active.counts, [2, 2, 1])
    np.testing.assert_allclose(out.parked.t_s, [0.3])  # a, as it was at 0.2
    np.testing.assert_array_equal(out.parked.state[:, 3], [LOOKS.index(style.VehicleLook.YIELDING)])
    np.testing.assert_allclose(out.parked_t, [0.3])  # b's plan ends when it parks
    assert [int(v) for v in out.parked_vehicle] == [1]


def test_an_empty_batch_changes_nothing():
    table = VehicleTable()
    table.add(rows_of([(0.0, "a", 1.0, Mode.QUEUING, False)]))
    out = table.add(rows_of([]))
    assert len(out.active.t_s) == len(out.parked.t_s) == len(out.parked_t) == 0


def test_a_vehicle_without_a_row_after_a_batch_boundary_stays_shown():
    a0, a1 = (0.0, "a", 1.0, Mode.QUEUING, False), (0.1, "a", 2.0, Mode.PARKED, False)
    b = [(0.2, "b", 5.0, Mode.OUTSIDE, False), (0.3, "b", 6.0, Mode.OUTSIDE, False)]
    table = VehicleTable()
    outs = [table.add(rows_of([a0, a1])), table.add(rows_of(b))]
    for t in (0.1, 0.2, 0.3):
        assert shown_at(outs, table.ids, t) == per_vehicle([a0, a1, *b], t), t
    assert [table.ids[v] for v in outs[1].parked.vehicle] == ["a"]
