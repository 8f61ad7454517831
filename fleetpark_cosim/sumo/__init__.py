"""The SUMO side: the lot's network (network.py), conventions (convert.py), the libsumo bridge
(bridge.py, the only module that imports libsumo), SUMO alone (alone.py) and SUMO's own parking
as a baseline (baseline.py). Importing this package starts nothing."""
