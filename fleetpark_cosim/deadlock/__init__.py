"""Deadlock resolutions beyond the controller's own (docs/model.md, "Deadlocks")."""

from .central import CentralOrder, LotView, next_move_clear, plan_order

__all__ = ["CentralOrder", "LotView", "next_move_clear", "plan_order"]
