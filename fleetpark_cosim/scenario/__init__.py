"""The lot inside a wider SUMO scenario: the user's network and demand, the lot merged in (docs/scenarios.md)."""
