"""fleetpark-cosim: autonomous fleet parking co-simulated with SUMO."""

__version__ = "0.1.0"
