"""Events as one line of text each, with a log level the viewer can filter on."""

from __future__ import annotations

from ..frames import Event, EventKind, Rule

RULE_TEXT: dict[str, str] = {
    Rule.QUEUE_BODY.value: "D meets a body",
    Rule.QUEUE_MANEUVER.value: "D meets an earlier vehicle's maneuver",
    Rule.MANEUVER_BODY.value: "D_M meets a body",
    Rule.MANEUVER_MANEUVER.value: "D_M meets an earlier vehicle's maneuver",
}

_LEVEL = {EventKind.DEADLOCK: "WARN", EventKind.UNRESOLVED: "ERROR", EventKind.YIELD: "DEBUG",
          EventKind.GO: "DEBUG"}


def event_text(ev: Event) -> tuple[str, str]:
    """(text, level) of an event, e.g. ('v7 yields to v3 (rule 6a: D_M meets a body)', 'DEBUG')."""
    v, kind = ev.vehicle_id, ev.kind
    detail = f": {ev.detail}" if ev.detail else ""
    if kind is EventKind.YIELD:
        other = f" to {ev.other_vehicle_id}" if ev.other_vehicle_id else ""
        rule = f" (rule {ev.rule}: {RULE_TEXT.get(ev.rule, 'unknown rule')})" if ev.rule else ""
        text = f"{v} yields{other}{rule}{detail}"
    elif kind is EventKind.GO:
        text = f"{v} stops yielding{detail}"
    elif kind is EventKind.ASSIGNED:
        text = f"{v} assigned{detail}"
    elif kind is EventKind.MANEUVER_START:
        text = f"{v} starts its maneuver{detail}"
    elif kind is EventKind.DEADLOCK:
        text = f"deadlock{detail}" + (f" (seen by {v})" if v else "")
    elif kind is EventKind.RESOLVED:
        text = f"deadlock resolved by a new maneuver for {v}{detail}"
    elif kind is EventKind.UNRESOLVED:
        text = f"deadlock not resolved{detail}; the run stalls"
    else:
        text = f"{v} {kind.value}{detail}"
    return text, _LEVEL.get(kind, "INFO")
