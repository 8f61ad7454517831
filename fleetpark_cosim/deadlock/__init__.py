"""Deadlock resolutions beyond the controller's own (docs/model.md, "Deadlocks")."""

from .central import CentralOrder, plan_order, step_order

__all__ = ["CentralOrder", "plan_order", "step_order"]
